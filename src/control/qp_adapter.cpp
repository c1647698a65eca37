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

QPProblem& QpAdapter::problemFor(const QpProblem& p) {
  // Keyed by the equality count only (it changes with the number of fixed directions, a few
  // values); the inequalities are padded up to the solver's room with inert rows (x_0 within
  // +-inf), since the cascade hands over a different number of working rows at most ticks.
  const Eigen::Index n = solver_.variables(), nEq = p.A.rows();
  for (const auto& kept : problems_)
    if (kept->A.rows() == nEq) return *kept;
  problems_.push_back(
      std::make_unique<QPProblem>(static_cast<int>(n), static_cast<int>(nEq), solver_.maxInequalities()));
  return *problems_.back();
}

QPChange QpAdapter::solverChanges(unsigned changes, bool sameShape) const {
  if (!sameShape) return QPChange::All;  // the solver's copies are of another problem
  QPChange out = QPChange::None;
  if (changes & kQpObjectiveMatrix) out |= QPChange::H;
  if (changes & kQpObjectiveVector) out |= QPChange::G;
  if (changes & kQpEqualities) out |= QPChange::A | QPChange::B;
  if (changes & kQpInequalityMatrix) out |= QPChange::C;
  if (changes & kQpBounds) out |= QPChange::Bounds | QPChange::B;
  return out;
}

namespace {
// Copies the caller's views into the solver's problem (no allocation: the shapes match).
void copyInto(const QpProblem& p, QPProblem& out) {
  out.H = p.H;
  out.g = p.g;
  out.A = p.A;
  out.b = p.b;
  const Eigen::Index rows = p.C.rows(), pad = out.C.rows() - rows;
  out.C.topRows(rows) = p.C;
  out.lower.head(rows) = p.lower;
  out.upper.head(rows) = p.upper;
  out.C.bottomRows(pad).setZero();  // unit rows (a zero row has no direction to measure by)
  out.C.bottomRows(pad).col(0).setOnes();
  out.lower.tail(pad).setConstant(-kInf);
  out.upper.tail(pad).setConstant(kInf);
  if (p.lb.size() != 0) {
    out.lb = p.lb;
  } else {
    out.lb.setConstant(-kInf);
  }
  if (p.ub.size() != 0) {
    out.ub = p.ub;
  } else {
    out.ub.setConstant(kInf);
  }
}
}  // namespace

QPStatus QpAdapter::solve(const QpProblem& p, unsigned changes, const Eigen::VectorXi* warm) {
  QPProblem& problem = problemFor(p);
  const bool sameShape = &problem == last_ && p.C.rows() == lastInequalities_;
  lastInequalities_ = p.C.rows();
  copyInto(p, problem);
  last_ = &problem;
  if (warm != nullptr) solver_.setActiveSet(*warm);
  return solver_.solve(problem, solverChanges(changes, sameShape), warm != nullptr ? QPStart::Warm : QPStart::Cold)
      .status;
}

QPStatus QpAdapter::resolve(const QpProblem& p, unsigned changes) {
  QPProblem& problem = problemFor(p);
  const bool sameShape = &problem == last_ && p.C.rows() == lastInequalities_;
  lastInequalities_ = p.C.rows();
  copyInto(p, problem);
  last_ = &problem;
  return solver_.solve(problem, solverChanges(changes, sameShape), QPStart::Warm).status;
}

}  // namespace dbm::control::detail
