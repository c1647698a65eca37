#pragma once
// Every dynamics call of the controller goes through this class (internal): one forward pass
// per tick, then the frame and point quantities the contacts and tasks read from it.
#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>
#include <dbm/spatial/transform.hpp>

#include <Eigen/Core>

namespace dbm::control::detail {

/// Kinematics of a point fixed on a body: world-aligned, rows [linear; angular].
struct PointMotion {
  Vector6d velocity;  ///< [velocity of the point; angular velocity]
  Vector6d bias;      ///< the classical acceleration when qdd = 0 (J-dot v)
};

class RobotTerms {
 public:
  explicit RobotTerms(const Model& model);

  /// H, h0, the CoM terms and every frame's kinematics at (q, v). q and v must be valid.
  void compute(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v);

  const Eigen::MatrixXd& inertia() const { return data_.H; }
  const Eigen::VectorXd& nonlinearEffects() const { return data_.nle; }
  const Eigen::Vector3d& com() const { return data_.com; }
  const Eigen::Vector3d& comVelocity() const { return data_.com_velocity; }
  const Eigen::Vector3d& comBias() const { return data_.com_acceleration_bias; }
  const Eigen::Matrix<double, 3, Eigen::Dynamic>& comJacobian() const { return data_.Jcom; }

  /// World placement of a frame.
  Transform placement(int frame) const;
  /// The point frame origin + offset (offset in world axes) of the frame's body: its 6 x nv
  /// Jacobian J (rows [linear; angular], so that velocity = J v) and its motion. The linear rows
  /// move from the origin o to p = o + r as v_p = v_o + w x r and a_p = a_o + alpha x r +
  /// w x (w x r): the last term is the centripetal acceleration of a point of the rotating body.
  PointMotion point(int frame, const Eigen::Vector3d& offset, Eigen::Ref<Eigen::MatrixXd> J) const;
  /// target - q as a velocity (dbm::difference(q, target)), nv entries.
  void configurationError(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& target,
                          Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  const Model& model_;
  Data data_;
};

}  // namespace dbm::control::detail
