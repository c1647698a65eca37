#pragma once
// Contact sites declared inside a URDF with <dbm_contact> elements (internal).
#include <string>
#include <vector>

#include <dbm/dynamics/model.hpp>

namespace dbm::detail {

/// Reads every `<dbm_contact name="..." frame="..." vertices="x y; x y; ..."/>` element of the
/// URDF text. urdfdom ignores unknown elements, so these ride along in the robot description.
/// Throws std::invalid_argument naming the site on malformed entries.
std::vector<ContactSite> parseContactSites(const std::string& xml, const std::string& source);

}  // namespace dbm::detail
