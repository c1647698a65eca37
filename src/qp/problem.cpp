#include <dbm/qp/problem.hpp>

#include "../common/validate.hpp"

#include <dbm/spatial/types.hpp>

namespace dbm {

QPProblem::QPProblem(int n, int n_eq, int n_ineq) {
  if (n < 1) detail::fail("n (number of variables) must be >= 1, got " + detail::show(n));
  if (n_eq < 0) detail::fail("n_eq must be >= 0, got " + detail::show(n_eq));
  if (n_ineq < 0) detail::fail("n_ineq must be >= 0, got " + detail::show(n_ineq));
  H.setZero(n, n);
  g.setZero(n);
  A.setZero(n_eq, n);
  b.setZero(n_eq);
  C.setZero(n_ineq, n);
  lower.setConstant(n_ineq, -kInf);
  upper.setConstant(n_ineq, kInf);
  lb.setConstant(n, -kInf);
  ub.setConstant(n, kInf);
}

}  // namespace dbm
