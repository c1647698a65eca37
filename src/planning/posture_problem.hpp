#pragma once
// The posture NLP, independent of the solver that drives it (internal to dbm::planning).
//
// Variables x = [p (3), w (3), theta (nv - 6), f (wrench size)]:
//   p      base position (world);
//   w      rotation vector of the base about R0, the starting point's base orientation:
//          R = R0 exp([w]x). With the tangent space as variables no unit-norm constraint is
//          needed; w stays in [-3, 3]^3, far from |w| = 2 pi where the map turns singular;
//   theta  the joint coordinates, bounded by the joint limits;
//   f      F_ext / W (W = m |g|), in makeStance(targets) layout.
// A velocity v of the model relates to x by v_lin = R' dp, v_ang = Jr(w) dw (base frame, Jr the
// right Jacobian of SO(3)), v_joints = dtheta: every derivative is computed along v with the
// library's Jacobians, then its base columns are multiplied by R' and Jr(w).
//
// Objective: 1/2 wj |theta - theta_ref|^2 + 1/4 wb |R - R_ref|_F^2 + 1/2 wc |c(q) - c*|^2
//            + 1/2 wf |f|^2 + 1/2 wt sum_j (tau_j / effort_j)^2 (joints of finite effort).
// Constraints, in row order:
//   placement  per target: point contact: its point's world position - target (3 rows);
//              line/surface: the frame origin - target (3) and log(R_t' R_f) (3, a rotation vector,
//              zero only when R_f = R_t);
//   CoM box    c(q) in [lower, upper] (3 rows, only when a bound is finite);
//   torques    (g(q) - Jbar(q)' W f)_j / effort_j in [-1, 1] for every joint of finite effort;
//   balance    G_0 f + [g/|g|; c(q) x g/|g|] = 0: Newton-Euler about the world origin with the
//              targets' reference points (6 rows);
//   Ebar f = 0;  Zbar f >= min_margin / W  (composite DBM at the targets, constant).
// Exact first derivatives: placements from the frame Jacobians (d log/dt = Jr(log)^-1 R_f' w);
// the CoM from its Jacobian; the torques from StaticTorques (analytic, see static_torques.hpp).
#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>
#include <dbm/planning/posture_generator.hpp>

#include <Eigen/Core>
#include <vector>

#include "static_torques.hpp"

namespace dbm::planning::detail {

/// Right Jacobian of SO(3): exp(w + dw) = exp(w) exp([Jr(w) dw]x) to first order.
Eigen::Matrix3d rightJacobian(const Eigen::Vector3d& w);
/// exp([w]x) (Rodrigues).
Eigen::Matrix3d rotationExp(const Eigen::Vector3d& w);

class PostureProblem {
 public:
  PostureProblem(const Model& model, const PostureOptions& options);

  /// Validates the request (throws std::invalid_argument) and lays the problem out.
  void setup(const PostureRequest& request);

  int variableCount() const { return n_; }
  int constraintCount() const { return m_; }
  /// Structural nonzeros of the constraint Jacobian, as (row, col) pairs.
  const std::vector<std::pair<int, int>>& jacobianStructure() const { return structure_; }

  void bounds(Eigen::Ref<Eigen::VectorXd> x_lower, Eigen::Ref<Eigen::VectorXd> x_upper,
              Eigen::Ref<Eigen::VectorXd> g_lower, Eigen::Ref<Eigen::VectorXd> g_upper) const;
  const Eigen::VectorXd& startingPoint() const { return x0_; }

  double objective(const Eigen::Ref<const Eigen::VectorXd>& x);
  void gradient(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad);
  void constraints(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> g);
  /// Values in jacobianStructure() order.
  void jacobianValues(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> values);
  /// The dense constraint Jacobian (m x n) at x.
  const Eigen::MatrixXd& jacobian(const Eigen::Ref<const Eigen::VectorXd>& x);
  /// sigma grad f + J' lambda at x, without forming J (O(n) per constraint block).
  void lagrangianGradient(const Eigen::Ref<const Eigen::VectorXd>& x, double sigma,
                          const Eigen::Ref<const Eigen::VectorXd>& lambda, Eigen::Ref<Eigen::VectorXd> out);
  /// The Hessian of the Lagrangian sigma f + lambda' g (n x n, symmetric): its columns along the
  /// configuration variables by forward differences of lagrangianGradient (exact, analytic),
  /// the force-force block exactly (sigma (wf I + wt W^2 A D^-2 A'), A the torques' wrench
  /// columns and D the efforts: the constraints are at most linear in f, the torques linear).
  /// Without a CoM target the joint columns are differenced in groups (Curtis-Powell-Reid): a
  /// second derivative in joints a and b vanishes unless one supports the other (every term is
  /// a placement, a body's CoM or a joint torque, each depending on its chain only), so joints
  /// of which no joint is related to two (e.g. a knee and the other leg's hip) share one
  /// gradient evaluation; the base rows of the joint columns come from the base columns by
  /// symmetry. About 15 evaluations instead of nv + 1 on the humanoid. A torque cost couples
  /// the joints below a joint of finite effort: grouped only while each such subtree is a chain.
  const Eigen::MatrixXd& lagrangianHessian(const Eigen::Ref<const Eigen::VectorXd>& x, double sigma,
                                           const Eigen::Ref<const Eigen::VectorXd>& lambda);

  /// The configuration (nq) and F_ext (newtons) of a point x.
  Eigen::VectorXd configuration(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  Eigen::VectorXd wrenches(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  const Stance& stance() const { return stance_; }
  const PostureRequest& request() const { return request_; }
  double weight() const { return weight_; }

 private:
  // Two cached levels: the kinematics of x (placements, Jacobians, loads, torques, CoM), and on
  // top the constraint values and dense Jacobian.
  void evaluateKinematics(const Eigen::Ref<const Eigen::VectorXd>& x);
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& x);
  void objectiveGradientInVelocity(Eigen::Ref<Eigen::VectorXd> grad) const;  // base entries in v coordinates
  void toVariables(Eigen::Ref<Eigen::VectorXd> grad) const;                  // base entries: v coordinates -> x
  // Adds sum_c weights_c d tau_c to grad (v coordinates; weights per velocity column, 0 off torque rows).
  void addTorqueGradient(const Eigen::VectorXd& weights, Eigen::Ref<Eigen::VectorXd> grad);
  Eigen::VectorXd referenceOnTargets();       // the default starting point
  void placeOnTargets(Eigen::VectorXd& x);    // the start's contacts moved onto their targets
  void balancedWrenches(Eigen::VectorXd& x);  // the start's wrenches from check_motion
  void configurationInto(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd& q) const;

  const Model& model_;
  const PostureOptions& options_;
  Data data_;
  StaticTorques torques_;
  PostureRequest request_;
  Stance stance_;
  double weight_ = 0.0;    // W = m |g|
  Eigen::Vector3d gUnit_;  // g / |g|
  int nv_ = 0, w_ = 0, n_ = 0, m_ = 0;
  bool comTarget_ = false, comBox_ = false, groupedHessian_ = true;
  // Row blocks.
  int placementRows_ = 0, comRow_ = 0, torqueRow_ = 0, balanceRow_ = 0, equalityRow_ = 0, inequalityRow_ = 0;
  std::vector<int> placementRow_, frame_, frameJoint_;  // per target
  std::vector<int> torqueColumns_;                      // velocity columns with a torque row
  // Hessian column groups (joint columns only) and, per joint column, the rows of its
  // structural nonzeros outside the base rows (related joint columns, then supported wrenches).
  std::vector<std::vector<int>> hessianGroups_, hessianRows_;
  Eigen::Matrix3d rotation0_, referenceRotation_;
  Eigen::VectorXd referenceJoints_, x0_;
  Eigen::MatrixXd zbar_, ebar_, g0_;
  std::vector<std::pair<int, int>> structure_;

  // Caches of the last evaluated points (kinematics at xk_, constraints and Jacobian at x_).
  bool cachedKinematics_ = false, cached_ = false;
  Eigen::VectorXd xk_, x_, q_, tau_, g_;
  Eigen::MatrixXd dtau_, jcom_, frameJ_, jac_, hessian_, base_;
  Eigen::VectorXd lagrangianGradient_, shifted_, xh_, torqueWeights_, yq_, forceColumn_;
  std::vector<Transform> placements_;
  Eigen::Vector3d com_;
  Eigen::Matrix3d rotation_, jr_;
  std::vector<WrenchLoad> loads_;
};

}  // namespace dbm::planning::detail
