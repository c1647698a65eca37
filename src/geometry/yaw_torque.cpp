#include <dbm/geometry/yaw_torque.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>

#include "../common/validate.hpp"

namespace dbm {

TorqueInterval yawTorqueRange(const BalanceMatrix& dbm, const Eigen::Vector2d& cop,
                              const Eigen::Vector2d& tangentialForce, double normalForce) {
  detail::requireFinite(cop, "centre of pressure");
  detail::requireFinite(tangentialForce, "tangential force");
  detail::requireFinite(normalForce, "normal force");
  if (normalForce < 0.0) detail::fail("normal force must be >= 0, got " + detail::show(normalForce));

  // w(tau) = base + tau * e_z(moment): every row of Z (and E) is affine in tau.
  const Eigen::Vector3d force(tangentialForce.x(), tangentialForce.y(), normalForce);
  const Eigen::Vector3d arm = Eigen::Vector3d(cop.x(), cop.y(), 0.0) - dbm.reference;
  Vector6d base;
  base << force, arm.cross(force);
  double lower = -std::numeric_limits<double>::infinity(), upper = std::numeric_limits<double>::infinity();
  const double tol = kContainsTolerance * std::max(1.0, base.norm());
  for (Eigen::Index r = 0; r < dbm.Z.rows(); ++r) {
    const double a = dbm.Z.row(r).dot(base), b = dbm.Z(r, 5);
    if (std::abs(b) <= 1e-14) {
      if (a < -tol) return {};
    } else if (b > 0) {
      lower = std::max(lower, -a / b);
    } else {
      upper = std::min(upper, -a / b);
    }
  }
  for (Eigen::Index r = 0; r < dbm.E.rows(); ++r) {
    const double a = dbm.E.row(r).dot(base), b = dbm.E(r, 5);
    if (std::abs(b) <= 1e-14) {
      if (std::abs(a) > tol) return {};
    } else {
      lower = std::max(lower, -a / b - tol);
      upper = std::min(upper, -a / b + tol);
    }
  }
  if (lower > upper + tol) return {};
  // tau shifts to Mz by the normal moment of F acting at the CoP.
  const double offset = base(5);
  return {lower + offset, std::max(lower, upper) + offset, false};
}

}  // namespace dbm
