#include "bindings.hpp"

namespace dynbal_bindings {
void bindDynamics(pybind11::module_& /*m*/) {}
}  // namespace dynbal_bindings
