#pragma once
// The workspace of the algorithms for one model: everything is sized in the constructor, so
// the per-tick calls only overwrite memory (one Data per thread).
#include <Eigen/Core>
#include <vector>

#include <dbm/dynamics/model.hpp>
#include <dbm/spatial/transform.hpp>
#include <dbm/spatial/types.hpp>

namespace dbm {

/// Mass properties of a body (or a set of bodies) in world coordinates, kept about the world
/// origin so that sets of bodies add up by plain sums.
struct WorldInertia {
  double mass = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();       ///< mass * centre of mass
  Eigen::Matrix3d inertia_at_origin = Eigen::Matrix3d::Zero();  ///< rotational inertia about the world origin

  void setZero() {
    mass = 0.0;
    first_moment.setZero();
    inertia_at_origin.setZero();
  }
  WorldInertia& operator+=(const WorldInertia& other) {
    mass += other.mass;
    first_moment += other.first_moment;
    inertia_at_origin += other.inertia_at_origin;
    return *this;
  }
  /// The spatial momentum [linear; angular about the origin] of these bodies moving with `motion`.
  Vector6d momentum(const Vector6d& motion) const {
    Vector6d out;
    out.head<3>() = mass * motion.head<3>() + motion.tail<3>().cross(first_moment);
    out.tail<3>() = inertia_at_origin * motion.tail<3>() + first_moment.cross(motion.head<3>());
    return out;
  }
};

/// How far the last forward pass went, so later calls can refuse stale or missing inputs.
enum class KinematicsLevel { None = 0, Positions = 1, Velocities = 2 };

class Data {
 public:
  explicit Data(const Model& model);

  // ---- per joint (index 0 = the world) ----
  std::vector<Transform> oMi;  ///< joint placements in the world
  std::vector<Vector6d> ov;    ///< spatial velocities, world coordinates
  std::vector<Vector6d>
      oa;  ///< spatial accelerations (q̈ = 0 after forwardKinematics), world coordinates, without gravity
  std::vector<Vector6d> oa_rnea;         ///< accelerations of the last rnea call (with its q̈, without gravity)
  std::vector<Vector6d> of;              ///< spatial forces transmitted by each joint (RNEA), world coordinates
  std::vector<WorldInertia> oinertia;    ///< each body in the world
  std::vector<WorldInertia> ocomposite;  ///< each body plus its whole subtree

  // ---- whole-model results ----
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;     ///< motion subspace of every velocity column, world coordinates
  Eigen::MatrixXd H;                              ///< joint-space inertia (crba)
  Eigen::VectorXd tau;                            ///< rnea result
  Eigen::VectorXd nle;                            ///< nonlinear effects h0 = C(q, v) v + g(q)
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jcom;  ///< CoM Jacobian
  Eigen::Matrix<double, 6, Eigen::Dynamic> Ag;    ///< centroidal momentum matrix
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_acceleration_bias = Eigen::Vector3d::Zero();
  Vector6d centroidal_momentum = Vector6d::Zero();  ///< [linear; angular about the CoM]

  KinematicsLevel level = KinematicsLevel::None;
  int model_nq = 0, model_nv = 0, model_njoints = 0;  ///< the model this workspace was made for
};

}  // namespace dbm
