#include "posture_check.hpp"

#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/dynamics/kinematics.hpp>
#include <dbm/feasibility/motion_checker.hpp>
#include <dbm/spatial/transform.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

namespace dbm::planning::detail {

namespace {

// The first failed check is the reason.
struct Verdict {
  std::string reason;
  void fail(const std::string& what) {
    if (reason.empty()) reason = what;
  }
};

std::string jointOfCoordinate(const Model& model, int index) {
  for (int j = 1; j < model.njoints; ++j)
    if (index >= model.idx_q[j] && index < model.idx_q[j] + model.nq_joint[j]) return model.joint_names[j];
  return "?";
}

std::string number(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

}  // namespace

void checkPosture(const Model& model, Data& data, const PostureRequest& request, const Stance& stance,
                  const Eigen::VectorXd& q_in, const Eigen::VectorXd& wrenches, PostureResult& result) {
  Verdict verdict;
  // Joint limits (Ipopt keeps its iterates within bounds; a rounding-sized excess is clamped).
  Eigen::VectorXd q = q_in;
  for (int i = 7; i < model.nq; ++i) {
    const double lo = model.lower_position_limit(i), hi = model.upper_position_limit(i);
    const double excess = std::max(lo - q(i), q(i) - hi);
    if (excess > 0.0 && excess <= 1e-9 * std::max(1.0, std::abs(q(i)))) q(i) = std::min(std::max(q(i), lo), hi);
    if (q(i) < lo || q(i) > hi)
      verdict.fail("joint '" + jointOfCoordinate(model, i) + "' is outside its limits by " + number(excess));
  }
  result.q = q;
  result.wrenches = wrenches;
  const double weight = model.total_mass * model.gravity.norm();

  // Torques g(q) - sum_k J_k' F_k, the Jacobians taken at the points the wrenches act at.
  Eigen::VectorXd torques = gravityTorques(model, data, q);
  forwardKinematics(model, data, q);
  const int targets = static_cast<int>(request.contacts.size());
  result.contact_errors.setZero(targets, 2);
  Eigen::MatrixXd J(6, model.nv);
  for (int k = 0; k < targets; ++k) {
    const ContactTarget& t = request.contacts[static_cast<std::size_t>(k)];
    const int frame = targetFrame(model, t.site);
    const Transform placement = getFramePlacement(model, data, frame);
    const bool point = t.contact.kind() == ContactKind::Point;
    const Eigen::Vector3d local = point ? Eigen::Vector3d(t.contact.vertices()(0, 0), t.contact.vertices()(0, 1), 0.0)
                                        : t.contact.reference();
    const Eigen::Vector3d offset = placement.rotation * local;
    if (point) {
      result.contact_errors(k, 0) = (placement.translation + offset - t.referencePoint()).norm();
    } else {
      result.contact_errors(k, 0) = (placement.translation - t.position).norm();
      result.contact_errors(k, 1) = Eigen::AngleAxisd(t.rotation.transpose() * placement.rotation).angle();
    }
    if (result.contact_errors(k, 0) > kPlacementPositionTolerance)
      verdict.fail("contact '" + t.site + "' is " + number(result.contact_errors(k, 0)) + " m from its target");
    if (result.contact_errors(k, 1) > kPlacementAngleTolerance)
      verdict.fail("contact '" + t.site + "' is turned " + number(result.contact_errors(k, 1)) +
                   " rad from its target");
    getFrameJacobian(model, data, frame, Reference::WorldAligned, J);
    J.topRows<3>() -= spatial::skew(offset) * J.bottomRows<3>();
    const StanceRows s = stance.rowRange(k);
    torques.noalias() -= J.topRows(s.wrench_size).transpose() * wrenches.segment(s.wrench_offset, s.wrench_size);
  }
  result.torques = torques;
  for (int c = 6; c < model.nv; ++c) {
    const double limit = model.effort_limit(c);
    if (std::abs(torques(c)) > (1.0 + kTorqueTolerance) * limit)
      verdict.fail("torque of joint '" + jointOfCoordinate(model, c + 1) + "' is " + number(torques(c)) +
                   " N m, beyond its limit " + number(limit));
  }

  // Balance: G_C F = -m g about the CoM, and the composite DBM.
  result.com = computeCenterOfMass(model, data, q);
  Vector6d residual = stance.contactMatrix(result.com) * wrenches;
  residual.head<3>() += model.total_mass * model.gravity;
  if (residual.lpNorm<Eigen::Infinity>() > kBalanceTolerance * weight)
    verdict.fail("the wrenches do not balance gravity (residual " + number(residual.lpNorm<Eigen::Infinity>()) + ")");
  const CompositeMatrix composite = stance.compositeMatrix();
  const double lowest = (composite.Z * wrenches).minCoeff();
  if (lowest < -kBalanceTolerance * weight)
    verdict.fail("the wrenches leave the composite DBM (min Zbar F = " + number(lowest) + " N)");
  if (composite.E.rows() > 0) {
    const double equality = (composite.E * wrenches).lpNorm<Eigen::Infinity>();
    if (equality > kBalanceTolerance * weight)
      verdict.fail("the wrenches violate Ebar F = 0 (" + number(equality) + ")");
  }
  MotionDemand demand;
  demand.mass = model.total_mass;
  demand.com = result.com;
  demand.gravity = model.gravity;
  const MotionCheck check = checkMotion(stance, demand);
  result.margin = check.margin;
  if (!check.feasible) verdict.fail("check_motion finds the stance infeasible at this CoM");
  for (int i = 0; i < 3; ++i) {
    const double c = result.com(i), tol = kPlacementPositionTolerance;
    if (c < request.com_lower(i) - tol || c > request.com_upper(i) + tol)
      verdict.fail("the CoM is outside its box on axis " + std::to_string(i));
  }
  result.success = verdict.reason.empty();
  result.reason = verdict.reason;
}

}  // namespace dbm::planning::detail
