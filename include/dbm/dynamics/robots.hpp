#pragma once
// Where the robot descriptions shipped with dbm are found.
#include <string>

namespace dbm {

/// Path of the built-in humanoid's URDF. Looks at $DBM_HUMANOID_URDF, then
/// $DBM_DATA_DIR/robots/humanoid.urdf, then the installed share/dbm, then the source tree.
/// Throws std::invalid_argument listing the places tried if none exists.
std::string humanoidUrdfPath();

}  // namespace dbm
