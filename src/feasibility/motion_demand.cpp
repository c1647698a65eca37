#include <dbm/feasibility/motion_demand.hpp>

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
  detail::requireFinite(comAcceleration, "comAcceleration");
  detail::requireFinite(angularMomentumRate, "angularMomentumRate");
  detail::requireFinite(gravity, "gravity");
}

}  // namespace dbm
