// The feasibility programs of paper section 3 on the dense active-set solver.
#include <dbm/feasibility.hpp>

#include "../common/validate.hpp"

#include <cmath>

namespace dbm {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

QPSettings checkerSettings() {
  QPSettings s;
  s.least_violation = false;  // a failed check needs the verdict, not a least-violation point
  return s;
}

// The force scale of a demand, which sets the margin cap and the tolerance on t.
double forceScale(const Eigen::Matrix<double, 6, 1>& wrench) { return std::max(1.0, wrench.head<3>().norm()); }
}  // namespace

MotionChecker::MotionChecker(const Stance& stance, double tolerance)
    : stance_(stance),
      tolerance_(tolerance),
      w_(stance.wrenchSize()),
      nZ_(stance.inequalityCount()),
      nE_(stance.equalityCount()),
      marginSolver_(std::max(1, stance.wrenchSize() + 1), 6 + stance.equalityCount(), stance.inequalityCount(),
                    checkerSettings()),
      offsetSolver_(std::max(1, stance.wrenchSize() + 3), 6 + stance.equalityCount(), stance.inequalityCount(),
                    checkerSettings()) {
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

  // Margin LP over y = (F, t): minimise -t.
  const int n = w_ + 1;
  marginH_.setZero(n, n);
  marginG_.setZero(n);
  marginG_(w_) = -1.0;
  marginA_.setZero(6 + nE_, n);
  if (nE_ > 0) marginA_.block(6, 0, nE_, w_) = E_;
  marginB_.setZero(6 + nE_);
  marginC_.setZero(nZ_, n);
  marginC_.leftCols(w_) = Z_;
  marginC_.col(w_).setConstant(-1.0);  // Zbar F - t >= 0
  marginLower_.setZero(nZ_);
  marginUpper_.setConstant(nZ_, kInf);
  marginLb_.setConstant(n, -kInf);
  marginUb_.setConstant(n, kInf);
  check_.wrenches.setZero(w_);

  // Offset QP over y = (F, Delta): minimise |Delta|^2 / 2.
  const int no = w_ + 3;
  offsetH_.setZero(no, no);
  offsetH_.bottomRightCorner<3, 3>().setIdentity();
  offsetG_.setZero(no);
  offsetA_.setZero(6 + nE_, no);
  if (nE_ > 0) offsetA_.block(6, 0, nE_, w_) = E_;
  offsetB_.setZero(6 + nE_);
  offsetC_.setZero(nZ_, no);
  offsetC_.leftCols(w_) = Z_;  // Zbar F >= 0
  offsetLower_.setZero(nZ_);
  offsetUpper_.setConstant(nZ_, kInf);
  offsetLb_.setConstant(no, -kInf);
  offsetUb_.setConstant(no, kInf);
  offset_.wrenches.setZero(w_);
}

const MotionCheck& MotionChecker::runMargin(const MotionDemand& demand, int broken) {
  demand.validate();
  const Eigen::Matrix<double, 6, 1> wrench = demand.requiredWrench();
  const double scale = forceScale(wrench);
  stance_.contactMatrix(demand.com, G_);
  marginA_.topLeftCorner(6, w_) = G_;
  marginB_.head<6>() = wrench;
  marginUb_(w_) = scale;  // t <= t_cap
  // A broken contact: its wrench is 0 and its rows of Zbar no longer apply.
  for (int k = 0; k < stance_.contactCount(); ++k) {
    const PlacedContact& c = stance_.contact(k);
    const bool off = k == broken;
    marginLower_.segment(zRowBegin_(k), zRowCount_(k)).setConstant(off ? -kInf : 0.0);
    marginLb_.segment(c.offset, c.size).setConstant(off ? 0.0 : -kInf);
    marginUb_.segment(c.offset, c.size).setConstant(off ? 0.0 : kInf);
  }
  const QPStart start = lastBroken_ == -2 ? QPStart::Cold : QPStart::Warm;
  lastBroken_ = broken;
  const QPResult& r = marginSolver_.solve(marginH_, marginG_, marginA_, marginB_, marginC_, marginLower_, marginUpper_,
                                          marginLb_, marginUb_, start);
  check_.status = r.status;
  check_.wrenches = r.x.head(w_);
  if (r.status == QPStatus::Optimal) {
    check_.margin = r.x(w_);
    check_.feasible = check_.margin >= -tolerance_ * scale;
  } else {
    check_.margin = -kInf;
    check_.feasible = false;
  }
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
  const Eigen::Matrix<double, 6, 1> wrench = demand.requiredWrench();
  stance_.contactMatrix(demand.com, G_);
  offsetA_.topLeftCorner(6, w_) = G_;
  // Eq. 21: moving the CoM by Delta adds W x Delta to the moment the contacts must supply.
  const Eigen::Vector3d W = wrench.head<3>();
  Eigen::Matrix3d cross;
  cross << 0.0, -W.z(), W.y(), W.z(), 0.0, -W.x(), -W.y(), W.x(), 0.0;
  offsetA_.block<3, 3>(3, w_) = cross;
  offsetB_.head<6>() = wrench;
  offsetLb_.tail<3>() = -box;
  offsetUb_.tail<3>() = box;
  const QPResult& r =
      offsetSolver_.solve(offsetH_, offsetG_, offsetA_, offsetB_, offsetC_, offsetLower_, offsetUpper_,
                          offsetLb_, offsetUb_, offsetWarm_ ? QPStart::Warm : QPStart::Cold);
  offsetWarm_ = true;
  offset_.status = r.status;
  offset_.feasible = r.status == QPStatus::Optimal;
  offset_.wrenches = r.x.head(w_);
  if (offset_.feasible) {
    offset_.delta = r.x.tail<3>();
  } else {
    offset_.delta.setZero();
  }
  return offset_;
}

MotionCheck checkMotion(const Stance& stance, const MotionDemand& demand) {
  MotionChecker checker(stance);
  return checker.check(demand);
}

bool canBreak(const Stance& stance, const std::string& name, const MotionDemand& demand) {
  MotionChecker checker(stance);
  return checker.canBreak(name, demand);
}

ComOffset comOffset(const Stance& stance, const MotionDemand& demand, const Eigen::Vector3d& box) {
  MotionChecker checker(stance);
  return checker.comOffset(demand, box);
}

}  // namespace dbm
