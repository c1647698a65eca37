#include "bindings.hpp"

namespace dynbal_bindings {
void bindQp(pybind11::module_& /*m*/) {}
}  // namespace dynbal_bindings
