#pragma once
// Umbrella header: everything a user of dbm needs.
#include <dbm/balance_matrix.hpp>
#include <dbm/contact.hpp>
#include <dbm/dynamics.hpp>
#include <dbm/feasibility.hpp>
#include <dbm/friction_cone.hpp>
#include <dbm/qp/solver.hpp>
#include <dbm/stance.hpp>
#include <dbm/types.hpp>
#include <dbm/yaw_torque.hpp>
