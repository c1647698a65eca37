#include "qp_adapter.hpp"

namespace dbm::control::detail {

namespace {
QPSettings withoutLeastViolation(QPSettings settings) {
  // Infeasibility is an answer the cascade acts on (it then solves the level's slack problem
  // itself, with the higher levels kept hard), so the solver's own fallback would be wasted work.
  settings.least_violation = false;
  return settings;
}
}  // namespace

QpAdapter::QpAdapter(int n, int n_eq, int n_ineq, QPSettings settings)
    : solver_(n, n_eq, n_ineq, withoutLeastViolation(settings)),
      noLower_(Eigen::VectorXd::Constant(n, -kInf)),
      noUpper_(Eigen::VectorXd::Constant(n, kInf)) {}

QPStatus QpAdapter::run(const QPProblemView& p, QPChange changes, QPStart start) {
  const bool sameShape = p.A.rows() == lastEqualities_ && p.C.rows() == lastInequalities_;
  lastEqualities_ = p.A.rows();
  lastInequalities_ = p.C.rows();
  if (!sameShape) changes = QPChange::All;  // another number of rows: every part is new to the solver
  if (p.lb.size() != 0 && p.ub.size() != 0) return solver_.solve(p, changes, start).status;
  QPProblemView view(p.H, p.g, p.A, p.b, p.C, p.lower, p.upper,
                     p.lb.size() != 0 ? p.lb : QPProblemView::VectorRef(noLower_),
                     p.ub.size() != 0 ? p.ub : QPProblemView::VectorRef(noUpper_));
  view.h_min_eigenvalue = p.h_min_eigenvalue;
  return solver_.solve(view, changes, start).status;
}

QPStatus QpAdapter::solve(const QPProblemView& p, QPChange changes, const Eigen::VectorXi* warm) {
  if (warm != nullptr) solver_.setActiveSet(*warm);
  return run(p, changes, warm != nullptr ? QPStart::Warm : QPStart::Cold);
}

QPStatus QpAdapter::resolve(const QPProblemView& p, QPChange changes) { return run(p, changes, QPStart::Warm); }

}  // namespace dbm::control::detail
