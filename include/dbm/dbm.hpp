#pragma once
// Everything of dbm, one umbrella header per module.
#include <dbm/control.hpp>
#include <dbm/dynamics.hpp>
#include <dbm/feasibility.hpp>
#include <dbm/geometry.hpp>
#include <dbm/planning.hpp>
#include <dbm/qp.hpp>
#include <dbm/spatial.hpp>
