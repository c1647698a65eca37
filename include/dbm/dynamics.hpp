#pragma once
// Everything of the robot model and its rigid-body algorithms.
#include <dbm/data.hpp>
#include <dbm/dynamics/all_terms.hpp>
#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/inertia_matrix.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/dynamics/kinematics.hpp>
#include <dbm/dynamics/robots.hpp>
#include <dbm/dynamics/transform.hpp>
#include <dbm/model.hpp>
