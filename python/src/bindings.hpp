#pragma once
// Each library module binds itself in its own file; module.cpp only calls them in order.
#include <pybind11/pybind11.h>

namespace dynbal_bindings {
void bindGeometry(pybind11::module_& m);     // friction cones, contacts, DBM, stances (bind_geometry.cpp)
void bindDynamics(pybind11::module_& m);     // robot model and rigid-body algorithms (bind_dynamics.cpp)
void bindQp(pybind11::module_& m);           // the active-set QP solver (bind_qp.cpp)
void bindFeasibility(pybind11::module_& m);  // motion feasibility on stances (bind_feasibility.cpp)
void bindControl(pybind11::module_& m);      // the whole-body controller and its tasks (bind_control.cpp)
void bindPlanning(pybind11::module_& m);     // postures and contact sequences (bind_planning.cpp)
}  // namespace dynbal_bindings
