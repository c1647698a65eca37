#include <dbm/feasibility/motion_checker.hpp>

#include "../common/validate.hpp"

namespace dbm {

Vector6d MotionDemand::requiredWrench() const {
  Vector6d w;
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
