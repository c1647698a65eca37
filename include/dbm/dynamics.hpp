#pragma once
// The robot model and its rigid-body algorithms (Model/Data split, as in Pinocchio).
#include <dbm/dynamics/all_terms.hpp>
#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/inertia_matrix.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/dynamics/kinematics.hpp>
#include <dbm/dynamics/model.hpp>
#include <dbm/dynamics/robots.hpp>
