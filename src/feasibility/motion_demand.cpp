#include <dbm/feasibility.hpp>

#include "../common/validate.hpp"

namespace dbm {

Eigen::Matrix<double, 6, 1> MotionDemand::requiredWrench() const {
  Eigen::Matrix<double, 6, 1> w;
  w.head<3>() = mass * (comAcceleration - gravity);
  w.tail<3>() = angularMomentumRate;
  return w;
}

void MotionDemand::validate() const {
  if (!std::isfinite(mass) || mass <= 0) detail::fail("mass must be finite and > 0, got " + detail::show(mass));
  detail::requireFinite(com, "com");
  detail::requireFinite(comAcceleration, "com_acc");
  detail::requireFinite(angularMomentumRate, "angmom_rate");
  detail::requireFinite(gravity, "gravity");
}

}  // namespace dbm
