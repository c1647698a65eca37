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
    : solver_(n, n_eq, n_ineq, withoutLeastViolation(settings)) {}

QPStatus QpAdapter::solve(const QpProblem& p, unsigned /*changes*/, const Eigen::VectorXi* warm) {
  // Today's solver finds out for itself what changed (it compares the matrices bit for bit).
  if (warm != nullptr) solver_.setActiveSet(*warm);
  return solver_.solve(p.H, p.g, p.A, p.b, p.C, p.lower, p.upper, p.lb, p.ub,
                       warm != nullptr ? QPStart::Warm : QPStart::Cold)
      .status;
}

QPStatus QpAdapter::resolve(const QpProblem& p, unsigned /*changes*/) {
  return solver_.solve(p.H, p.g, p.A, p.b, p.C, p.lower, p.upper, p.lb, p.ub, QPStart::Warm).status;
}

}  // namespace dbm::control::detail
