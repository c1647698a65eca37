#pragma once
// The sizes a QPProblem and a QPSolver are built with, checked alike.
#include "../common/validate.hpp"

namespace dbm::detail {

inline void requireDimensions(int n, int n_eq, int n_ineq) {
  if (n < 1) detail::fail("n (number of variables) must be >= 1, got " + detail::show(n));
  if (n_eq < 0) detail::fail("n_eq must be >= 0, got " + detail::show(n_eq));
  if (n_ineq < 0) detail::fail("n_ineq must be >= 0, got " + detail::show(n_ineq));
}

}  // namespace dbm::detail
