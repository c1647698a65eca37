#pragma once
// The dense active-set QP/LP solver.
#include <dbm/qp/problem.hpp>
#include <dbm/qp/result.hpp>
#include <dbm/qp/settings.hpp>
#include <dbm/qp/solver.hpp>
