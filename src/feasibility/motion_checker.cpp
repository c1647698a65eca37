// The feasibility programs of paper section 3 on the dense active-set solver (the margin LP in
// the reduced form described in feasibility.hpp).
#include <dbm/feasibility/motion_checker.hpp>

#include "../common/validate.hpp"

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <vector>

namespace dbm {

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
}  // namespace

MotionChecker::MotionChecker(const Stance& stance, double tolerance, Lazy)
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
  zRowBegin_.setZero(stance.contactCount());
  zRowCount_.setZero(stance.contactCount());
  int row = 0;
  for (int k = 0; k < stance.contactCount(); ++k) {
    const PlacedContact& c = stance.contact(k);
    const int rows = c.size == 3 ? c.contact.cone().faces() : static_cast<int>(c.dbm.Z.rows());
    zRowBegin_(k) = row;
    zRowCount_(k) = rows;
    row += rows;
  }
  margin_.resize(static_cast<std::size_t>(stance.contactCount()) + 1);
  check_.wrenches.setZero(w_);
  offsetResult_.wrenches.setZero(w_);
}

MotionChecker::MotionChecker(const Stance& stance, double tolerance) : MotionChecker(stance, tolerance, Lazy{}) {
  // Every program up front, so that no call allocates.
  for (int broken = -1; broken < stance.contactCount(); ++broken) marginVariant(broken);
  offsetProgram();
}

MotionChecker::MarginVariant& MotionChecker::marginVariant(int broken) {
  std::unique_ptr<MarginVariant>& slot = margin_[static_cast<std::size_t>(broken + 1)];
  if (slot) return *slot;
  // The contacts in use: their columns of F_ext and their rows of Zbar.
  const int ne = 6 + nE_;
  const Eigen::MatrixXd G0 = stance_.contactMatrix(Eigen::Vector3d::Zero());
  int ws = 0, m = 0;
  for (int c = 0; c < stance_.contactCount(); ++c)
    if (c != broken) {
      ws += stance_.contact(c).size;
      m += zRowCount_(c);
    }
  // The equalities on those columns, with moments about the world origin (A F_s = [b; 0]), and
  // the rows of Zbar on them.
  Eigen::MatrixXd A(ne, ws), Zs = Eigen::MatrixXd::Zero(m, ws);
  for (int c = 0, col = 0, row = 0; c < stance_.contactCount(); ++c) {
    if (c == broken) continue;
    const PlacedContact& pc = stance_.contact(c);
    A.block(0, col, 6, pc.size) = G0.middleCols(pc.offset, pc.size);
    if (nE_ > 0) A.block(6, col, nE_, pc.size) = E_.middleCols(pc.offset, pc.size);
    Zs.block(row, col, zRowCount_(c), pc.size) = Z_.block(zRowBegin_(c), pc.offset, zRowCount_(c), pc.size);
    col += pc.size;
    row += zRowCount_(c);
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
      Ps = Q.leftCols(r) *
           qr.matrixR().topLeftCorner(r, r).transpose().triangularView<Eigen::Lower>().solve(pick);
    }
  }
  const int k = ws - r;
  slot = std::make_unique<MarginVariant>(k, m, checkerSettings());
  MarginVariant& v = *slot;
  v.P.setZero(w_, 6);
  v.N.setZero(w_, k);
  for (int c = 0, col = 0; c < stance_.contactCount(); ++c) {
    if (c == broken) continue;
    const PlacedContact& pc = stance_.contact(c);
    v.P.middleRows(pc.offset, pc.size) = Ps.middleRows(col, pc.size);
    v.N.middleRows(pc.offset, pc.size) = Ns.middleRows(col, pc.size);
    col += pc.size;
  }
  v.residual = A * Ps;
  v.residual.topRows<6>() -= Eigen::Matrix<double, 6, 6>::Identity();
  v.checkResidual = r < ne;
  v.ZP = Zs * Ps;
  v.C.resize(m, k + 1);
  v.C.leftCols(k) = Zs * Ns;
  v.C.col(k).setConstant(-1.0);  // Zbar (F0 + N z) - t >= 0
  v.H.setZero(k + 1, k + 1);
  v.g.setZero(k + 1);
  v.g(k) = -1.0;
  v.lower.setZero(m);
  v.ub.setConstant(k + 1, kInf);
  v.b.setZero(6);
  v.res.setZero(ne);
  v.active.setZero(k + 1);
  v.Q.setZero(k + 1, k + 1);
  v.R.setZero(k + 1, k + 1);
  v.y.setZero(k + 1);
  v.step.setZero(k + 1);
  v.next.setZero(k + 1);
  v.rowNorm = v.C.rowwise().norm();
  v.cy.setZero(m);
  v.cNext.setZero(m);
  return v;
}

void MotionChecker::MarginVariant::keepActiveSet(const QPResult& r) {
  q = -1;
  if (r.status != QPStatus::Optimal) return;
  y = r.x;
  cy.noalias() = C * y;
  // Gram-Schmidt (twice) on the active rows: C_A' = Q R.
  int count = 0;
  for (int i = 0; i <= m; ++i) {
    const bool at = i < m ? r.active_set(i) == kAtLower : r.active_set(m + k) == kAtUpper;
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

bool MotionChecker::MarginVariant::resolveOnActiveSet(double cap) {
  if (q < 0) return false;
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
  cNext.noalias() = C * next;
  if (((cNext - lower).array() < -tol * (rowNorm + lower.cwiseAbs()).array()).any()) return false;
  y.swap(next);
  cy.swap(cNext);
  return true;
}

MotionChecker::OffsetProgram& MotionChecker::offsetProgram() {
  if (offset_) return *offset_;
  const int no = w_ + 3;
  offset_ = std::make_unique<OffsetProgram>(no, 6 + nE_, nZ_, checkerSettings());
  OffsetProgram& o = *offset_;
  o.H.setZero(no, no);
  o.H.bottomRightCorner<3, 3>().setIdentity();
  o.g.setZero(no);
  o.A.setZero(6 + nE_, no);
  if (nE_ > 0) o.A.block(6, 0, nE_, w_) = E_;
  o.b.setZero(6 + nE_);
  o.C.setZero(nZ_, no);
  o.C.leftCols(w_) = Z_;  // Zbar F >= 0
  o.lower.setZero(nZ_);
  o.upper.setConstant(nZ_, kInf);
  o.lb.setConstant(no, -kInf);
  o.ub.setConstant(no, kInf);
  return o;
}

const MotionCheck& MotionChecker::runMargin(const MotionDemand& demand, int broken) {
  demand.validate();
  const Vector6d wrench = demand.requiredWrench();
  const double scale = forceScale(wrench);
  MarginVariant& v = marginVariant(broken);
  // The demand with moments about the world origin: b = T(c)^-1 w = [f; m + c x f].
  const Eigen::Vector3d f = wrench.head<3>();
  v.b.head<3>() = f;
  v.b.tail<3>() = wrench.tail<3>() + demand.com.cross(f);
  check_.wrenches.noalias() = v.P * v.b;
  if (v.checkResidual) {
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
  v.lower.noalias() = v.ZP * v.b;  // Zbar F0
  if (v.k == 0) {
    // F_ext is fixed by the equalities: t* is its smallest row value (capped).
    check_.margin = v.m > 0 ? std::min(scale, v.lower.minCoeff()) : scale;
  } else {
    v.lower = -v.lower;
    v.ub(v.k) = scale;  // t <= t_cap
    if (!(v.warm && v.resolveOnActiveSet(scale))) {
      // The previous active set no longer fits this demand. After a small change of the demand
      // (as between control ticks) a warm solve from that set is the faster; after a jump a
      // cold one is (fewer proximal restarts: 5.3 against 7.4 us for 2 feet and 15 against
      // 24 us for 2 feet + 2 hands on random demands, bench_feasibility's Jumps cases).
      const bool small = (v.b - v.lastB).lpNorm<Eigen::Infinity>() <= 0.05 * std::max(1.0, v.b.lpNorm<Eigen::Infinity>());
      const QPResult& r = v.solver.solve(v.H, v.g, v.noEqualities, v.none, v.C, v.lower, v.none, v.none, v.ub,
                                         v.warm && small ? QPStart::Warm : QPStart::Cold);
      v.lastB = v.b;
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

const MotionCheck& MotionChecker::check(const MotionDemand& demand) { return runMargin(demand, -1); }

const MotionCheck& MotionChecker::checkWithout(int index, const MotionDemand& demand) {
  stance_.contact(index);  // throws for an index out of range
  return runMargin(demand, index);
}

bool MotionChecker::canBreak(int index, const MotionDemand& demand) { return checkWithout(index, demand).feasible; }

bool MotionChecker::canBreak(const std::string& name, const MotionDemand& demand) {
  return canBreak(stance_.indexOf(name), demand);
}

const ComOffset& MotionChecker::comOffset(const MotionDemand& demand, const Eigen::Vector3d& box) {
  demand.validate();
  for (int i = 0; i < 3; ++i)
    if (std::isnan(box(i)) || box(i) < 0)
      detail::fail("bound on the CoM offset must be >= 0 (or inf), got " + detail::show(box(i)) + " on axis " +
                   detail::show(i));
  OffsetProgram& o = offsetProgram();
  const Vector6d wrench = demand.requiredWrench();
  stance_.contactMatrix(demand.com, G_);
  o.A.topLeftCorner(6, w_) = G_;
  // Eq. 21: moving the CoM by Delta adds W x Delta to the moment the contacts must supply.
  const Eigen::Vector3d W = wrench.head<3>();
  Eigen::Matrix3d cross;
  cross << 0.0, -W.z(), W.y(), W.z(), 0.0, -W.x(), -W.y(), W.x(), 0.0;
  o.A.block<3, 3>(3, w_) = cross;
  o.b.head<6>() = wrench;
  o.lb.tail<3>() = -box;
  o.ub.tail<3>() = box;
  const QPResult& r = o.solver.solve(o.H, o.g, o.A, o.b, o.C, o.lower, o.upper, o.lb, o.ub,
                                     o.warm ? QPStart::Warm : QPStart::Cold);
  o.warm = true;
  ComOffset& out = offsetResult_;
  out.status = r.status;
  out.feasible = r.status == QPStatus::Optimal;
  out.wrenches = r.x.head(w_);
  if (out.feasible) {
    out.delta = r.x.tail<3>();
  } else {
    out.delta.setZero();
  }
  return out;
}

// The one-shot helpers build only the program they solve (1e-9: the constructor's default tolerance).
MotionCheck checkMotion(const Stance& stance, const MotionDemand& demand) {
  MotionChecker checker(stance, 1e-9, MotionChecker::Lazy{});
  return checker.check(demand);
}

bool canBreak(const Stance& stance, const std::string& name, const MotionDemand& demand) {
  MotionChecker checker(stance, 1e-9, MotionChecker::Lazy{});
  return checker.canBreak(name, demand);
}

ComOffset comOffset(const Stance& stance, const MotionDemand& demand, const Eigen::Vector3d& box) {
  MotionChecker checker(stance, 1e-9, MotionChecker::Lazy{});
  return checker.comOffset(demand, box);
}

}  // namespace dbm
