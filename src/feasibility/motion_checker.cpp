// The feasibility programs of paper section 3 on the dense active-set solver (the margin LP in
// the reduced form described in motion_checker.hpp).
#include <dbm/feasibility/motion_checker.hpp>
#include <dbm/spatial/transform.hpp>

#include "../common/validate.hpp"
#include "motion_programs.hpp"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <vector>

namespace dbm::detail {

namespace {

QPSettings checkerSettings() {
  QPSettings s;
  s.least_violation = false;  // a failed check needs the verdict, not a least-violation point
  return s;
}

// The force scale of a demand, which sets the margin cap and the tolerance on t.
double forceScale(const Vector6d& wrench) { return std::max(1.0, wrench.head<3>().norm()); }

// A demand out of the range of rank-deficient equalities by more than this (relative to
// max(1, |b|_inf)) cannot be produced by the contacts (the QP solver's feasibility tolerance).
constexpr double kEqualityTolerance = 1e-9;
// com_offset answers this small (m) are checked against the CoM itself (see comOffset).
constexpr double kSnapShift = 1e-4;
}  // namespace

MotionPrograms::MotionPrograms(const Stance& stance, double tolerance)
    : stance_(stance),
      tolerance_(tolerance),
      w_(stance.wrenchSize()),
      nZ_(stance.inequalityCount()),
      nE_(stance.equalityCount()) {
  if (!(tolerance > 0) || !std::isfinite(tolerance))
    detail::fail("tolerance must be finite and > 0, got " + detail::show(tolerance));
  if (stance.contactCount() == 0) detail::fail("the stance has no contacts");
  stance_.compositeMatrix(Z_, E_);
  G_.setZero(6, w_);
  margin_.resize(static_cast<std::size_t>(stance.contactCount()) + 1);
  check_.wrenches.setZero(w_);
  offsetResult_.wrenches.setZero(w_);
}

void MotionPrograms::buildAll() {
  for (int broken = -1; broken < stance_.contactCount(); ++broken) marginVariant(broken);
  offsetProgram();
}

void MotionPrograms::resetWarmStart() {
  for (auto& v : margin_)
    if (v) v->warm = false;
  if (offset_) offset_->warm = false;
}

MarginVariant::MarginVariant(int k, int m, const QPSettings& settings)
    : k(k), m(m), solver(k + 1, 0, m, settings), lp(k + 1, 0, m) {}

MarginVariant& MotionPrograms::marginVariant(int broken) {
  std::unique_ptr<MarginVariant>& slot = margin_[static_cast<std::size_t>(broken + 1)];
  if (slot) return *slot;
  // The contacts in use: their columns of F_ext and their rows of Zbar.
  const int ne = 6 + nE_;
  const Eigen::MatrixXd G0 = stance_.contactMatrix(Eigen::Vector3d::Zero());
  int ws = 0, m = 0;
  for (int c = 0; c < stance_.contactCount(); ++c)
    if (c != broken) {
      const StanceRows rows = stance_.rowRange(c);
      ws += rows.wrench_size;
      m += rows.inequality_count;
    }
  // The equalities on those columns, with moments about the world origin (A F_s = [b; 0]), and
  // the rows of Zbar on them.
  Eigen::MatrixXd A(ne, ws), Zs = Eigen::MatrixXd::Zero(m, ws);
  for (int c = 0, col = 0, row = 0; c < stance_.contactCount(); ++c) {
    if (c == broken) continue;
    const StanceRows rows = stance_.rowRange(c);
    const int size = rows.wrench_size;
    A.block(0, col, 6, size) = G0.middleCols(rows.wrench_offset, size);
    if (nE_ > 0) A.block(6, col, nE_, size) = E_.middleCols(rows.wrench_offset, size);
    Zs.block(row, col, rows.inequality_count, size) =
        Z_.block(rows.inequality_offset, rows.wrench_offset, rows.inequality_count, size);
    col += size;
    row += rows.inequality_count;
  }
  // A' Pi = Q R (rank r): Q's first r columns span A's rows, the others its null space, and
  // F_s = Q_1 R_11^-T (Pi' [b; 0])_{1..r} is the smallest solution when [b; 0] is in range.
  int r = 0;
  Eigen::MatrixXd Ps = Eigen::MatrixXd::Zero(ws, 6), Ns(ws, 0);
  if (ws > 0) {
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A.transpose());
    qr.setThreshold(1e-10);
    r = static_cast<int>(qr.rank());
    const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(ws, ws);
    Ns = Q.rightCols(ws - r);
    if (r > 0) {
      const Eigen::MatrixXd pick =
          (qr.colsPermutation().transpose() * Eigen::MatrixXd::Identity(ne, ne)).topLeftCorner(r, 6);
      Ps = Q.leftCols(r) * qr.matrixR().topLeftCorner(r, r).transpose().triangularView<Eigen::Lower>().solve(pick);
    }
  }
  const int k = ws - r;
  slot = std::make_unique<MarginVariant>(k, m, checkerSettings());
  MarginVariant& v = *slot;
  v.P.setZero(w_, 6);
  v.N.setZero(w_, k);
  for (int c = 0, col = 0; c < stance_.contactCount(); ++c) {
    if (c == broken) continue;
    const StanceRows rows = stance_.rowRange(c);
    v.P.middleRows(rows.wrench_offset, rows.wrench_size) = Ps.middleRows(col, rows.wrench_size);
    v.N.middleRows(rows.wrench_offset, rows.wrench_size) = Ns.middleRows(col, rows.wrench_size);
    col += rows.wrench_size;
  }
  v.residual = A * Ps;
  v.residual.topRows<6>() -= Eigen::Matrix<double, 6, 6>::Identity();
  v.check_residual = r < ne;
  v.ZP = Zs * Ps;
  QPProblem& lp = v.lp;  // H = 0; no upper side on C, no lower bounds on y
  lp.C.leftCols(k) = Zs * Ns;
  lp.C.col(k).setConstant(-1.0);  // Zbar (F0 + N z) - t >= 0
  lp.g(k) = -1.0;
  lp.lower.setZero();
  v.b.setZero(6);
  v.res.setZero(ne);
  v.active.setZero(k + 1);
  v.Q.setZero(k + 1, k + 1);
  v.R.setZero(k + 1, k + 1);
  v.y.setZero(k + 1);
  v.step.setZero(k + 1);
  v.next.setZero(k + 1);
  v.row_norm = lp.C.rowwise().norm();
  v.cy.setZero(m);
  v.c_next.setZero(m);
  return v;
}

void MarginVariant::keepActiveSet(const QPResult& r) {
  q = -1;
  if (r.status != QPStatus::Optimal) return;
  const Eigen::MatrixXd& C = lp.C;
  y = r.x;
  cy.noalias() = C * y;
  // Gram-Schmidt (twice) on the active rows: C_A' = Q R.
  int count = 0;
  for (int i = 0; i <= m; ++i) {
    const bool at = i < m ? r.active_set(i) == toInt(ActiveBound::AtLower)
                          : r.active_set(m + k) == toInt(ActiveBound::AtUpper);
    if (!at) continue;
    if (count == k + 1) return;  // more than n active rows: not from an independent set
    Eigen::Ref<Eigen::VectorXd> v = Q.col(count);
    if (i < m) {
      v = C.row(i).transpose();
    } else {
      v.setZero();
      v(k) = 1.0;
    }
    const double norm = v.norm();
    R.col(count).setZero();
    for (int pass = 0; pass < 2; ++pass)
      for (int l = 0; l < count; ++l) {
        const double d = Q.col(l).dot(v);
        R(l, count) += d;
        v -= d * Q.col(l);
      }
    const double rest = v.norm();
    if (!(rest > 1e-9 * norm)) return;  // dependent rows: no shortcut
    R(count, count) = rest;
    v /= rest;
    active(count++) = i;
  }
  q = count;
}

bool MarginVariant::resolveOnActiveSet(double cap) {
  if (q < 0) return false;
  const Eigen::VectorXd& lower = lp.lower;
  // step = R^-T (rhs_A - C_A y) by forward substitution on R'; the new point is y + Q step.
  for (int j = 0; j < q; ++j) {
    const int i = active(j);
    double residual = i < m ? lower(i) - cy(i) : cap - y(k);
    for (int l = 0; l < j; ++l) residual -= R(l, j) * step(l);
    step(j) = residual / R(j, j);
  }
  next = y;
  next.noalias() += Q.leftCols(q) * step.head(q);
  // Every constraint must hold as the solver would require it (see QPSettings).
  const double tol = solver.settings().feasibility_tolerance;
  if (next(k) > cap + tol * (1.0 + cap)) return false;
  c_next.noalias() = lp.C * next;
  if (((c_next - lower).array() < -tol * (row_norm + lower.cwiseAbs()).array()).any()) return false;
  y.swap(next);
  cy.swap(c_next);
  return true;
}

OffsetProgram& MotionPrograms::offsetProgram() {
  if (offset_) return *offset_;
  const int no = w_ + 3;
  offset_ = std::make_unique<OffsetProgram>(no, 6 + nE_, nZ_, checkerSettings());
  QPProblem& qp = offset_->qp;  // lb, ub: free but for the box on Delta, set per call
  qp.H.bottomRightCorner<3, 3>().setIdentity();
  if (nE_ > 0) qp.A.block(6, 0, nE_, w_) = E_;
  qp.C.leftCols(w_) = Z_;  // Zbar F >= 0
  qp.lower.setZero();
  return *offset_;
}

const MotionCheck& MotionPrograms::check(const MotionDemand& demand, int broken) {
  demand.validate();
  const Vector6d wrench = demand.requiredWrench();
  const double scale = forceScale(wrench);
  MarginVariant& v = marginVariant(broken);
  // The demand with moments about the world origin: b = T(c)^-1 w = [f; m + c x f].
  const Eigen::Vector3d f = wrench.head<3>();
  v.b.head<3>() = f;
  v.b.tail<3>() = wrench.tail<3>() + demand.com.cross(f);
  check_.wrenches.noalias() = v.P * v.b;
  if (v.check_residual) {
    v.res.noalias() = v.residual * v.b;
    if (v.res.lpNorm<Eigen::Infinity>() > kEqualityTolerance * std::max(1.0, v.b.lpNorm<Eigen::Infinity>())) {
      // The contacts cannot produce this wrench at all.
      check_.status = QPStatus::Infeasible;
      check_.margin = -kInf;
      check_.feasible = false;
      return check_;
    }
  }
  check_.status = QPStatus::Optimal;
  Eigen::VectorXd& lower = v.lp.lower;
  lower.noalias() = v.ZP * v.b;  // Zbar F0
  if (v.k == 0) {
    // F_ext is fixed by the equalities: t* is its smallest row value (capped).
    check_.margin = v.m > 0 ? std::min(scale, lower.minCoeff()) : scale;
  } else {
    lower = -lower;
    v.lp.ub(v.k) = scale;  // t <= t_cap
    if (!(v.warm && v.resolveOnActiveSet(scale))) {
      // The previous active set no longer fits this demand. After a small change of the demand
      // (as between control ticks) a warm solve from that set is the faster; after a jump a
      // cold one is (fewer proximal restarts: 5.3 against 7.4 us for 2 feet and 15 against
      // 24 us for 2 feet + 2 hands on random demands, bench_feasibility's Jumps cases).
      const bool small = (v.b - v.last_b).lpNorm<Eigen::Infinity>() <=
                         0.05 * std::max(1.0, v.b.lpNorm<Eigen::Infinity>());
      const QPResult& r = v.solver.solve(v.lp, QPChange::Bounds, v.warm && small ? QPStart::Warm : QPStart::Cold);
      v.last_b = v.b;
      v.warm = true;
      v.keepActiveSet(r);
      check_.status = r.status;
      v.y = r.x;
    }
    check_.wrenches.noalias() += v.N * v.y.head(v.k);
    check_.margin = check_.status == QPStatus::Optimal ? v.y(v.k) : -kInf;
  }
  check_.feasible = check_.status == QPStatus::Optimal && check_.margin >= -tolerance_ * scale;
  return check_;
}

const ComOffset& MotionPrograms::comOffset(const MotionDemand& demand, const Eigen::Vector3d& box) {
  demand.validate();
  for (int i = 0; i < 3; ++i)
    if (std::isnan(box(i)) || box(i) < 0)
      detail::fail("bound on the CoM offset must be >= 0 (or inf), got " + detail::show(box(i)) + " on axis " +
                   detail::show(i));
  OffsetProgram& o = offsetProgram();
  QPProblem& qp = o.qp;
  const Vector6d wrench = demand.requiredWrench();
  // Only what the demand changed is rebuilt and named (a repeated demand keeps the solver's
  // factorisations, its previous active set's included).
  QPChange changed = QPChange::None;
  if (demand.com != o.com || wrench.head<3>() != o.wrench.head<3>()) {
    stance_.contactMatrix(demand.com, G_);
    qp.A.topLeftCorner(6, w_) = G_;
    // Eq. 21: moving the CoM by Delta adds W x Delta to the moment the contacts must supply.
    qp.A.block<3, 3>(3, w_) = spatial::skew(wrench.head<3>());
    o.com = demand.com;
    changed |= QPChange::A;
  }
  if (wrench != o.wrench) {
    qp.b.head<6>() = wrench;
    o.wrench = wrench;
    changed |= QPChange::B;
  }
  if (box != o.box) {
    qp.lb.tail<3>() = -box;
    qp.ub.tail<3>() = box;
    o.box = box;
    changed |= QPChange::Bounds;
  }
  const QPResult& r = o.solver.solve(qp, changed, o.warm ? QPStart::Warm : QPStart::Cold);
  o.warm = true;
  ComOffset& out = offsetResult_;
  out.status = r.status;
  out.feasible = r.status == QPStatus::Optimal;
  out.wrenches = r.x.head(w_);
  if (out.feasible) {
    out.delta = r.x.tail<3>();
    // The QP stops on a KKT residual e, which leaves Delta up to ~sqrt(e) from the nearest shift
    // (the program is linear in F). When that can be all of Delta, the margin LP settles it: a
    // margin >= 0 at the CoM itself means no shift is needed at all.
    if (out.delta.lpNorm<Eigen::Infinity>() <= kSnapShift) {
      const MotionCheck& here = check(demand, -1);
      if (here.status == QPStatus::Optimal && here.margin >= 0.0) {
        out.delta.setZero();
        out.wrenches = here.wrenches;
      }
    }
  } else {
    out.delta.setZero();
  }
  return out;
}

}  // namespace dbm::detail

namespace dbm {

MotionChecker::MotionChecker(const Stance& stance, double tolerance)
    : programs_(std::make_unique<detail::MotionPrograms>(stance, tolerance)) {
  programs_->buildAll();
}

MotionChecker::~MotionChecker() = default;
MotionChecker::MotionChecker(MotionChecker&&) noexcept = default;
MotionChecker& MotionChecker::operator=(MotionChecker&&) noexcept = default;

const Stance& MotionChecker::stance() const { return programs_->stance(); }

void MotionChecker::resetWarmStart() { programs_->resetWarmStart(); }

const MotionCheck& MotionChecker::check(const MotionDemand& demand) { return programs_->check(demand, -1); }

const MotionCheck& MotionChecker::checkWithout(int index, const MotionDemand& demand) {
  programs_->stance().contact(index);  // throws for an index out of range
  return programs_->check(demand, index);
}

bool MotionChecker::canBreak(int index, const MotionDemand& demand) { return checkWithout(index, demand).feasible; }

bool MotionChecker::canBreak(const std::string& name, const MotionDemand& demand) {
  return canBreak(programs_->stance().indexOf(name), demand);
}

const ComOffset& MotionChecker::comOffset(const MotionDemand& demand, const Eigen::Vector3d& box) {
  return programs_->comOffset(demand, box);
}

// The one-shot helpers build only the program they solve (1e-9: the constructor's default tolerance).
MotionCheck checkMotion(const Stance& stance, const MotionDemand& demand) {
  detail::MotionPrograms programs(stance, 1e-9);
  return programs.check(demand, -1);
}

bool canBreak(const Stance& stance, const std::string& name, const MotionDemand& demand) {
  detail::MotionPrograms programs(stance, 1e-9);
  return programs.check(demand, stance.indexOf(name)).feasible;
}

ComOffset comOffset(const Stance& stance, const MotionDemand& demand, const Eigen::Vector3d& box) {
  detail::MotionPrograms programs(stance, 1e-9);
  return programs.comOffset(demand, box);
}

}  // namespace dbm
