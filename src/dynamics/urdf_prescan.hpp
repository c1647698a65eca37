#pragma once
// Checks on the raw URDF text for mistakes urdfdom either accepts silently (an <inertial>
// without <mass>) or reports without naming the culprit (loops, links with two parents).
#include <string>

namespace dbm::detail {

/// Throws std::invalid_argument naming the link or joint at fault; otherwise does nothing.
void prescanUrdf(const std::string& xml, const std::string& source);

}  // namespace dbm::detail
