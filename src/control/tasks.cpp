// Names of tasks and masks.
#include <dbm/control/tasks.hpp>

#include "../common/validate.hpp"

namespace dbm::control {

const char* toString(FrameMask mask) {
  switch (mask) {
    case FrameMask::Full: return "full";
    case FrameMask::Linear: return "linear";
    case FrameMask::Angular: return "angular";
  }
  return "full";
}

FrameMask parseFrameMask(const std::string& text) {
  if (text == "full") return FrameMask::Full;
  if (text == "linear") return FrameMask::Linear;
  if (text == "angular") return FrameMask::Angular;
  detail::fail("frame mask must be 'full', 'linear' or 'angular', got '" + text + "'");
}

const std::string& taskName(const Task& task) {
  return std::visit(
      [](const auto& t) -> const std::string& {
        using T = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<T, FrameTask> || std::is_same_v<T, OrientationTask>) {
          return t.name.empty() ? t.frame : t.name;
        } else {
          return t.name;
        }
      },
      task);
}

}  // namespace dbm::control
