#include <dbm/qp/problem.hpp>
#include <dbm/spatial/types.hpp>

#include "dimensions.hpp"

namespace dbm {

QPProblem::QPProblem(int n, int n_eq, int n_ineq) {
  detail::requireDimensions(n, n_eq, n_ineq);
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
