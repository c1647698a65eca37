#pragma once
// The robot model and its rigid-body algorithms (Model/Data split, as in Pinocchio).
//
// Naming rule (Pinocchio's), the same in C++ and in Python (snake_case there):
// - A function that takes q (and v) runs a forward pass and writes Data: forwardKinematics, crba,
//   rnea, nonlinearEffects, gravityTorques, computeAllTerms and every compute*(model, data, q, ...).
// - compute*(model, data) without q starts from the last forwardKinematics (or computeAllTerms)
//   and computes more from it, writing Data, without running the kinematics again.
// - get*(model, data, ...) only reads what the last pass left in Data and writes nothing.
// So a control tick is one pass (computeAllTerms, or forwardKinematics and the compute* it
// needs) followed by get* reads; functions that need a pass they did not get throw
// std::invalid_argument naming the pass to run.
#include <dbm/dynamics/all_terms.hpp>
#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/inertia_matrix.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/dynamics/kinematics.hpp>
#include <dbm/dynamics/model.hpp>
#include <dbm/dynamics/robots.hpp>
