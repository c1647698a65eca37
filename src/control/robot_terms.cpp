#include "robot_terms.hpp"

#include <dbm/dynamics/all_terms.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/kinematics.hpp>

namespace dbm::control::detail {

RobotTerms::RobotTerms(const Model& model) : model_(model), data_(model) {}

void RobotTerms::compute(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v) {
  computeAllTerms(model_, data_, q, v);
}

Transform RobotTerms::placement(int frame) const { return getFramePlacement(model_, data_, frame); }

PointMotion RobotTerms::point(int frame, const Eigen::Vector3d& offset, Eigen::Ref<Eigen::MatrixXd> J) const {
  getFrameJacobian(model_, data_, frame, Reference::WorldAligned, J);
  const Vector6d velocity = getFrameVelocity(model_, data_, frame, Reference::WorldAligned);
  const Vector6d bias = getFrameAccelerationBias(model_, data_, frame, Reference::WorldAligned);
  PointMotion out{velocity, bias};
  if (offset.isZero(0.0)) return out;
  for (Eigen::Index c = 0; c < J.cols(); ++c) {
    const Eigen::Vector3d w = J.col(c).tail<3>();
    J.col(c).head<3>() += w.cross(offset);
  }
  const Eigen::Vector3d omega = velocity.tail<3>();
  out.velocity.head<3>() += omega.cross(offset);
  out.bias.head<3>() += bias.tail<3>().cross(offset) + omega.cross(omega.cross(offset));
  return out;
}

void RobotTerms::configurationError(const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& target,
                                    Eigen::Ref<Eigen::VectorXd> out) const {
  difference(model_, q, target, out);
}

}  // namespace dbm::control::detail
