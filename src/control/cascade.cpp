#include "cascade.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace dbm::control::detail {

namespace {
constexpr QPChange kNewMatrices = QPChange::All;  // every QP of a tick has a new H (and C, per tick)
// Proximal steps of a level: at most this many, ending once a step moves the level's rows by
// less than kProximalTolerance relative to their size.
constexpr int kMaxProximalSteps = 24;
// The smallest level regularisation proximal steps go down to (relative, as
// ControllerSettings::level_regularization): the QP solver still sees the Hessian as definite.
constexpr double kMinRegularization = 1e-10;
// A row joins a QP when it is within this of a bound at the current answer (N or Nm: the rows of
// torque limits and DBMs have norm <= 1 on u), or was active at the same QP's last answer.
constexpr double kWorkingMargin = 1.0;
// Rounds of appending violated rows before a QP gets all of them.
constexpr int kMaxRounds = 8;
constexpr double kProximalTolerance = 1e-10;
}  // namespace

void Cascade::allocate(const ReducedProblem& p, const CascadeSettings& settings) {
  settings_ = settings;
  d_ = p.dimension();
  nineq_ = p.inequalityRows();
  main_ = d_ > 0 ? std::make_unique<QpAdapter>(d_, d_, nineq_, settings.qp) : nullptr;
  Q_.setZero(d_, d_);
  c_.setZero(d_);
  fixed_ = 0;
  for (Eigen::VectorXd* v : {&heldLower_, &heldUpper_, &trialLower_, &trialUpper_}) v->setZero(nineq_);
  const std::size_t levels = p.levels().size();
  pending_.clear();
  pending_.reserve(levels);
  H_.setZero(d_, d_);
  g_.setZero(d_);
  u_.setZero(d_);
  Gtr_.setZero(d_);
  previous_.setZero(d_);
  const Slot fresh{Eigen::VectorXi::Zero(nineq_ + d_), false, std::vector<int>(static_cast<std::size_t>(nineq_), 0), 0};
  levelSlots_.assign(levels, fresh);
  checkSlots_.assign(levels, fresh);
  tieBreakSlot_ = fresh;
  slack_.clear();
  slack_.resize(levels);
  projected_.clear();
  int maxRows = 1;
  for (const ReducedLevel& level : p.levels()) {
    const int rows = level.equality ? level.rows : 0;
    projected_.emplace_back(Eigen::MatrixXd::Zero(d_, rows));
    maxRows = std::max(maxRows, rows);
  }
  basis_.setZero(d_, maxRows);
  int maxSlackRows = 1;
  for (const ReducedLevel& level : p.levels()) maxSlackRows = std::max(maxSlackRows, level.rows);
  rowScratch_.setZero(std::max(maxRows, maxSlackRows));
  working_.allocate(nineq_, d_);
  scratch_.setZero(d_, maxRows);
  work_.setZero(std::max(d_, maxRows) + 1);
  empty_.resize(0);
}

void Cascade::solve(const ReducedProblem& p, Clock::time_point deadline, const Eigen::VectorXd* start) {
  stats_ = {};
  fixed_ = 0;
  pending_.clear();
  heldLower_.setConstant(-kInf);
  heldUpper_.setConstant(kInf);
  trialLower_.setConstant(-kInf);
  trialUpper_.setConstant(kInf);
  const int levels = static_cast<int>(p.levels().size());
  solvedLevels_ = levels;
  if (d_ == 0) return;  // level 0 alone decides x
  working_.newMatrix(p);
  // The first level's proximal centre (any point would do): the start given, else x0.
  if (start != nullptr)
    u_ = *start;
  else
    u_.setZero();
  const bool timed = deadline != Clock::time_point::max();
  int solved = 0;  // levels the answer so far holds
  for (int k = 0; k < levels; ++k) {
    if (!p.levels()[static_cast<std::size_t>(k)].equality) {
      pending_.push_back(k);
      enableRows(p, k, trialLower_, trialUpper_);
      continue;
    }
    if (timed && stats_.qp_solves > 0 && Clock::now() > deadline) {
      solvedLevels_ = solved;
      return;
    }
    solveEqualityLevel(p, k);
    solved = k + 1;
  }
  if (timed && stats_.qp_solves > 0 && Clock::now() > deadline) {
    solvedLevels_ = solved;
    return;
  }
  solveTieBreak(p);
}

void Cascade::enableRows(const ReducedProblem& p, int k, Eigen::VectorXd& lower, Eigen::VectorXd& upper) const {
  const ReducedLevel& level = p.levels()[static_cast<std::size_t>(k)];
  lower.segment(level.offset, level.rows) = p.lower().segment(level.offset, level.rows);
  upper.segment(level.offset, level.rows) = p.upper().segment(level.offset, level.rows);
}

bool Cascade::solveMain(const ReducedProblem& p, const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                        const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, Slot& slot, bool continuing,
                        double hMin) {
  if (!continuing) {
    working_.select(p, lower, upper, u_, slot.valid ? &slot.active : nullptr, kWorkingMargin, &slot.rows, slot.count);
  }
  for (int round = 0;; ++round) {
    QPProblemView problem(H, g, Q_.topRows(fixed_), c_.head(fixed_), working_.C(), working_.lower(), working_.upper(),
                          empty_, empty_);
    problem.h_min_eigenvalue = hMin;
    // The solver can misjudge a degenerate problem (many rows tight at once) infeasible from one
    // start and solve it from another: an infeasible verdict is retried warm, then cold.
    QPStatus status = QPStatus::Infeasible;
    for (int attempt = continuing ? 0 : 1; attempt < 3; ++attempt) {
      if (attempt == 0)
        status = main_->resolve(problem, QPChange::G);
      else if (attempt == 1)
        status = main_->solve(problem, kNewMatrices, &working_.warm());
      else
        status = main_->solve(problem, kNewMatrices, nullptr);
      ++stats_.qp_solves;
      stats_.iterations += main_->iterations();
      stats_.qp_time += main_->solveTime();
      stats_.rows += working_.count();
      if (status != QPStatus::Infeasible) break;
    }
    if (status != QPStatus::Optimal) return false;
    // Optimal on the selected rows: done when no other row is violated.
    int added = 0;  // after kMaxRounds, the QP gets every row at once
    if (round < kMaxRounds)
      added = working_.addViolated(p, lower, upper, main_->x(), settings_.qp.feasibility_tolerance);
    else if (round == kMaxRounds)
      added = working_.selectAll(p, lower, upper);
    if (added == 0) break;
    ++stats_.rounds;
    working_.warm() = main_->activeSet();  // the appended rows start inactive
    continuing = false;
  }
  u_ = main_->x();
  working_.toAll(main_->activeSet(), slot.active, slot.rows, slot.count);
  slot.valid = true;
  return true;
}

void Cascade::solveEqualityLevel(const ReducedProblem& p, int k) {
  if (fixed_ == d_) return;  // the levels above leave no freedom
  const int count = newDirections(p, k);
  if (count == 0) return;  // the levels above already decide this level's rows
  const ReducedLevel& level = p.levels()[static_cast<std::size_t>(k)];
  Slot& slot = levelSlots_[static_cast<std::size_t>(k)];
  // |G u - r|^2 + eps |u - u_c|^2: G'G + eps I and -G'r - eps u_c, eps scaled to G.
  // G'G by a symmetric rank update of its lower triangle, mirrored (the QP solver reads both).
  H_.triangularView<Eigen::Lower>().setZero();
  H_.selfadjointView<Eigen::Lower>().rankUpdate(level.G.transpose());
  H_.triangularView<Eigen::StrictlyUpper>() = H_.transpose();
  const double eps = settings_.level_regularization * H_.trace() / d_;
  H_.diagonal().array() += eps;
  Gtr_.noalias() = level.G.transpose() * level.r;
  previous_ = u_;
  g_ = -Gtr_ - eps * u_;
  // H = G'G + eps I: lambda_min(H) >= eps (less G'G's rounding, far below eps / 2), which
  // spares the QP solver its own definiteness test.
  bool ok = solveMain(p, H_, g_, trialLower_, trialUpper_, slot, false, 0.5 * eps);
  if (!ok && !pending_.empty()) {
    resolvePending(p);
    previous_ = u_;
    g_ = -Gtr_ - eps * u_;
    ok = solveMain(p, H_, g_, trialLower_, trialUpper_, slot, false, 0.5 * eps);
  }
  if (!ok) {
    ++stats_.failures;  // keep the last answer; this level then adds no constraint
    return;
  }
  auto rows = rowScratch_.head(level.rows);
  // Proximal steps. Directions along which |G u - r|^2 curves less than eps move by a fraction of
  // their way per step: when a step moves G u almost as far as the one before, eps falls a
  // hundredfold (a new factorisation), down to kMinRegularization, where such a step means that
  // only rounding moves G u any more.
  double lastMove = kInf, epsNow = eps;
  refactor_ = false;
  const double epsFloor = kMinRegularization * (H_.trace() - d_ * eps) / d_;
  for (int step = 0; step < kMaxProximalSteps; ++step) {
    // u_ is feasible for the next step's QP, so that step cannot raise |G u - r|: it moves G u by
    // at most 2 |G u_ - r|. A level met to within half the tolerance (every level that can hold
    // exactly, after its first QP) needs no step.
    rows.noalias() = level.G * u_;
    const double reach = rows.norm() + level.r.norm();
    rows -= level.r;
    if (2.0 * rows.norm() <= kProximalTolerance * reach) break;
    previous_ = u_;
    g_ = -Gtr_ - epsNow * u_;
    if (!solveMain(p, H_, g_, trialLower_, trialUpper_, slot, !refactor_, 0.5 * epsNow))
      break;  // u_ keeps the last answer
    refactor_ = false;
    previous_ -= u_;
    rows.noalias() = level.G * previous_;
    const double moved = rows.norm();
    rows.noalias() = level.G * u_;
    const double scale = rows.norm() + level.r.norm();
    if (moved <= kProximalTolerance * scale) break;
    if (moved > 0.3 * lastMove) {
      if (epsNow <= epsFloor) break;  // stalled at the smallest eps: rounding is all that moves
      const double next = std::max(0.01 * epsNow, epsFloor);
      H_.diagonal().array() -= epsNow - next;
      epsNow = next;
      refactor_ = true;
    }
    lastMove = moved;
  }
  if (!pending_.empty()) {  // the QPs held them all: each one holds as it is
    heldLower_ = trialLower_;
    heldUpper_ = trialUpper_;
    pending_.clear();
  }
  addDirections(count);
}

void Cascade::solveTieBreak(const ReducedProblem& p) {
  if (fixed_ == d_) {
    u_.noalias() = Q_.transpose() * c_;
    return;
  }
  const Eigen::MatrixXd& H = p.tieBreakHessian();
  const Eigen::VectorXd& g = p.tieBreakGradient();
  bool ok = solveMain(p, H, g, trialLower_, trialUpper_, tieBreakSlot_, false, p.tieBreakMinEigenvalue());
  if (!ok && !pending_.empty()) {
    resolvePending(p);
    ok = solveMain(p, H, g, trialLower_, trialUpper_, tieBreakSlot_, false, p.tieBreakMinEigenvalue());
  }
  if (!ok) ++stats_.failures;
}

void Cascade::resolvePending(const ReducedProblem& p) {
  for (const int k : pending_) {
    trialLower_ = heldLower_;
    trialUpper_ = heldUpper_;
    enableRows(p, k, trialLower_, trialUpper_);
    if (solveMain(p, p.tieBreakHessian(), p.tieBreakGradient(), trialLower_, trialUpper_,
                  checkSlots_[static_cast<std::size_t>(k)], false, p.tieBreakMinEigenvalue())) {
      heldLower_ = trialLower_;
      heldUpper_ = trialUpper_;
    } else {
      holdWithSlack(p, k);
    }
  }
  trialLower_ = heldLower_;
  trialUpper_ = heldUpper_;
  pending_.clear();
}

void Cascade::holdWithSlack(const ReducedProblem& p, int k) {
  const ReducedLevel& level = p.levels()[static_cast<std::size_t>(k)];
  const int rows = level.rows, offset = level.offset, n = d_ + rows, m = offset + 2 * rows;
  SlackWorkspace& s = slack_[static_cast<std::size_t>(k)];
  if (!s.qp) {
    // Variables [u; w]; rows: the held rows of the levels above, then C_k u - w <= upper_k and
    // C_k u + w >= lower_k. The slack columns never change.
    s.qp = std::make_unique<QpAdapter>(n, d_, m, settings_.qp);
    s.H.setZero(n, n);
    s.H.bottomRightCorner(rows, rows).setIdentity();
    s.g.setZero(n);
    s.A.setZero(d_, n);
    s.C.setZero(m, n);
    s.C.block(offset, d_, rows, rows) = -Eigen::MatrixXd::Identity(rows, rows);
    s.C.block(offset + rows, d_, rows, rows).setIdentity();
    s.lower.setConstant(m, -kInf);
    s.upper.setConstant(m, kInf);
    s.lb.setConstant(n, -kInf);
    s.lb.tail(rows).setZero();
    s.ub.setConstant(n, kInf);
    s.slot.active.setZero(m + n);
  }
  const auto Ck = p.C().middleRows(offset, rows);
  const double eps = settings_.level_regularization * Ck.squaredNorm() / d_;
  s.H.topLeftCorner(d_, d_).setIdentity();
  s.H.topLeftCorner(d_, d_) *= eps;
  s.g.head(d_) = -eps * u_;
  s.A.topLeftCorner(fixed_, d_) = Q_.topRows(fixed_);
  s.C.topLeftCorner(offset, d_) = p.C().topRows(offset);
  s.lower.head(offset) = heldLower_.head(offset);
  s.upper.head(offset) = heldUpper_.head(offset);
  s.C.block(offset, 0, rows, d_) = Ck;
  s.upper.segment(offset, rows) = p.upper().segment(offset, rows);
  s.C.block(offset + rows, 0, rows, d_) = Ck;
  s.lower.segment(offset + rows, rows) = p.lower().segment(offset, rows);
  const QPProblemView problem(s.H, s.g, s.A.topRows(fixed_), c_.head(fixed_), s.C, s.lower, s.upper, s.lb, s.ub);
  QPStatus status = s.qp->solve(problem, kNewMatrices, s.slot.valid ? &s.slot.active : nullptr);
  ++stats_.qp_solves;
  ++stats_.slack_solves;
  stats_.iterations += s.qp->iterations();
  if (status != QPStatus::Optimal) {
    ++stats_.failures;  // the level is left out (its rows stay unheld)
    return;
  }
  s.slot.active = s.qp->activeSet();
  s.slot.valid = true;
  u_ = s.qp->x().head(d_);
  auto slack = rowScratch_.head(rows);  // the slack of the answer kept in u_
  slack = s.qp->x().tail(rows);
  for (int step = 0; step < kMaxProximalSteps; ++step) {  // proximal steps, as for equality levels
    s.g.head(d_) = -eps * u_;
    status = s.qp->resolve(problem, QPChange::G);
    ++stats_.qp_solves;
    stats_.iterations += s.qp->iterations();
    if (status != QPStatus::Optimal) break;
    u_ = s.qp->x().head(d_);
    slack -= s.qp->x().tail(rows);
    const double moved = slack.norm();
    slack = s.qp->x().tail(rows);
    if (moved <= kProximalTolerance * slack.norm()) break;
  }
  // Held from now on widened by the optimal slack (and by a rounding margin, so that the later
  // QPs, which see these rows as hard, stay feasible).
  const double tol = settings_.qp.feasibility_tolerance;
  for (int i = 0; i < rows; ++i) {
    const int row = offset + i;
    const double w = slack[i];
    const double margin = 2.0 * tol * std::max(1.0, Ck.row(i).norm());
    const double widen = w > tol ? w + margin : 0.0;
    heldLower_[row] = p.lower()[row] - widen;
    heldUpper_[row] = p.upper()[row] + widen;
  }
}

int Cascade::newDirections(const ReducedProblem& p, int k) {
  const Eigen::MatrixXd& G = p.levels()[static_cast<std::size_t>(k)].G;
  Eigen::MatrixXd& P = projected_[static_cast<std::size_t>(k)];
  const int rows = static_cast<int>(G.rows());
  P = G.transpose();
  if (fixed_ > 0) {
    auto coefficients = scratch_.topLeftCorner(fixed_, rows);
    coefficients.noalias() = Q_.topRows(fixed_) * P;
    P.noalias() -= Q_.topRows(fixed_).transpose() * coefficients;
  }
  // Directions whose pivot is below rank_tolerance times G's scale are already (nearly) fixed.
  const double threshold = settings_.rank_tolerance * p.levels()[static_cast<std::size_t>(k)].scale;
  if (!(threshold > 0.0)) return 0;
  // Gram-Schmidt with column pivoting: the column of P with the largest norm left joins the
  // basis, and the others lose their component along it, until the largest left is below the
  // threshold. The pivots are those of a column-pivoted QR of P (|R_ii|), at a cost that follows
  // the directions found (a level of 27 rows adding 12 directions pays 12 sweeps, not 27).
  const int size = std::min(d_ - fixed_, std::min(d_, rows));
  auto norms = rowScratch_.head(rows);
  norms = P.colwise().squaredNorm().transpose();
  // Each column's squared norm is downdated by the component it loses (|P_c|^2 - (q'P_c)^2)
  // and computed again once it has fallen below kRecompute of its last computed value, where
  // the difference would lose digits (LAPACK's xGEQP3 does the same): a norm near the rank
  // threshold is then always a computed one.
  constexpr double kRecompute = 1e-4;
  auto exact = work_.head(rows);
  exact = norms;
  int count = 0;
  while (count < size) {
    Eigen::Index pivot = 0;
    const double largest = norms.maxCoeff(&pivot);
    if (!(std::sqrt(largest) > threshold)) break;
    auto q = basis_.col(count);
    q = P.col(pivot);
    // Once more off the basis so far: P's columns lost it once already, this removes what
    // rounding left ("twice is enough").
    for (int j = 0; j < count; ++j) q -= basis_.col(j).dot(q) * basis_.col(j);
    q /= q.norm();
    norms[pivot] = 0.0;
    P.col(pivot).setZero();
    for (int c = 0; c < rows; ++c) {
      if (norms[c] == 0.0) continue;
      const double along = q.dot(P.col(c));
      P.col(c) -= along * q;
      norms[c] -= along * along;
      if (!(norms[c] > kRecompute * exact[c])) {
        norms[c] = P.col(c).squaredNorm();
        exact[c] = norms[c];
      }
    }
    ++count;
  }
  return count;
}

void Cascade::addDirections(int count) {
  auto basis = basis_.leftCols(count);  // newDirections' orthonormal directions
  if (fixed_ > 0) {                     // once more off the fixed directions, against rounding
    auto coefficients = scratch_.topLeftCorner(fixed_, count);
    coefficients.noalias() = Q_.topRows(fixed_) * basis;
    basis.noalias() -= Q_.topRows(fixed_).transpose() * coefficients;
  }
  for (int j = 0; j < count; ++j) {
    for (int i = 0; i < j; ++i) basis.col(j) -= basis.col(i).dot(basis.col(j)) * basis.col(i);
    basis.col(j).normalize();
    Q_.row(fixed_ + j) = basis.col(j).transpose();
    c_[fixed_ + j] = basis.col(j).dot(u_);
  }
  fixed_ += count;
}

}  // namespace dbm::control::detail
