#include "bindings.hpp"

namespace dynbal_bindings {
void bindFeasibility(pybind11::module_& /*m*/) {}
}  // namespace dynbal_bindings
