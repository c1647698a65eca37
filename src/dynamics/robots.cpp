// Locating and loading the robot descriptions shipped with dbm.
#include <dbm/config.hpp>
#include <dbm/dynamics/model.hpp>
#include <dbm/dynamics/robots.hpp>

#include <cstdlib>
#include <fstream>

#include "../common/validate.hpp"

namespace dbm {

namespace {
bool readable(const std::string& path) { return static_cast<bool>(std::ifstream(path)); }
}  // namespace

std::string humanoidUrdfPath() {
  const std::string relative = "/robots/humanoid.urdf";
  std::string tried;
  if (const char* explicit_path = std::getenv("DBM_HUMANOID_URDF")) {
    if (readable(explicit_path)) return explicit_path;
    detail::fail(std::string("DBM_HUMANOID_URDF is set to '") + explicit_path + "', which cannot be read");
  }
  std::string candidates[3];
  int count = 0;
  if (const char* data_dir = std::getenv("DBM_DATA_DIR")) candidates[count++] = std::string(data_dir) + relative;
  candidates[count++] = std::string(DBM_INSTALL_DATA_DIR) + relative;
  candidates[count++] = std::string(DBM_SOURCE_DATA_DIR) + relative;
  for (int i = 0; i < count; ++i) {
    if (readable(candidates[i])) return candidates[i];
    tried += (tried.empty() ? "" : ", ") + candidates[i];
  }
  detail::fail("cannot find the built-in humanoid URDF; tried " + tried +
               " (set DBM_HUMANOID_URDF or DBM_DATA_DIR to point at it)");
}

Model Model::humanoid() { return fromUrdf(humanoidUrdfPath()); }

}  // namespace dbm
