#include "bindings.hpp"

PYBIND11_MODULE(_dynbal, m) {
  m.doc() = "Dynamic Balance Matrices, motion feasibility and whole-body control (C++ core of dynbal).";
  dynbal_bindings::bindGeometry(m);
  dynbal_bindings::bindDynamics(m);
  dynbal_bindings::bindQp(m);
  dynbal_bindings::bindFeasibility(m);
  dynbal_bindings::bindControl(m);
  dynbal_bindings::bindPlanning(m);
}
