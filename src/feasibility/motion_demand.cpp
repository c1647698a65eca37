#include <dbm/feasibility/motion_demand.hpp>

#include "../common/validate.hpp"

namespace dbm {

Vector6d MotionDemand::requiredWrench() const {
  Vector6d w;
  w.head<3>() = mass * (com_acceleration - gravity);
  w.tail<3>() = angular_momentum_rate;
  return w;
}

void MotionDemand::validate() const {
  if (!std::isfinite(mass) || mass <= 0) detail::fail("mass must be finite and > 0, got " + detail::show(mass));
  detail::requireFinite(com, "com");
  detail::requireFinite(com_acceleration, "com_acceleration");
  detail::requireFinite(angular_momentum_rate, "angular_momentum_rate");
  detail::requireFinite(gravity, "gravity");
}

}  // namespace dbm
