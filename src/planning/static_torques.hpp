#pragma once
// Joint torques that hold a robot still under gravity and world-fixed contact wrenches, with
// their exact derivative with respect to the configuration (internal to dbm::planning).
//
// tau(q) = g(q) - sum_k J_k(q)' [f_k; n_k] = -sum_i S_i' (loads on the subtree of i), where the
// loads are gravity m_b g at every body's CoM and the wrenches (f_k, n_k), fixed in the world,
// applied at points p_k that move with their bodies. S_i is column i of data.J (world motion at
// the world origin). Moving column j changes tau_i in two ways only:
//   j supports i (an ancestor, or the same joint): the subtree of i turns rigidly with the
//     angular velocity w_j while the loads keep their world directions, so relative to the
//     subtree they turn by -w_j:  dtau_i/dv_j = -S_i' [[F_i]x; K_i + [N_i]x] w_j;
//   i supports j (j strictly below i): only the points below j move, with v_j + w_j x p:
//     dtau_i/dv_j = -w_i' (v_j x F_j + K_j' w_j);
//   otherwise 0. Here F_i, N_i are the sums of the forces and pure moments on the subtree of i and
//   K_i = sum [p]x [f]x over its point forces (gravity included), all world-frame; for gravity
//   m_b [c_b]x [g]x = [m_b c_b]x [g]x needs only the body's first moment.
// Both cases follow from d S_i = S_j x S_i (j supports i) and d p = v_j + w_j x p.
#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>

#include <Eigen/Core>
#include <vector>

namespace dbm::planning::detail {

/// A world-frame force and pure moment applied at a point moving with a body.
struct WrenchLoad {
  int joint = 0;  ///< the body (joint index)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
};

class StaticTorques {
 public:
  explicit StaticTorques(const Model& model);

  /// supports(j, i): joint j is i or one of its ancestors.
  bool supports(int j, int i) const { return supports_(j, i) != 0; }

  /// tau (nv) and the CoM Jacobian (3 x nv, from the same subtree sums) for the kinematics in
  /// data (after forwardKinematics and computeCenterOfMass, which place the body
  /// inertias). No allocation once sized.
  void compute(const Model& model, const Data& data, const std::vector<WrenchLoad>& loads, Eigen::VectorXd& tau,
               Eigen::MatrixXd& jcom);
  /// dtau/dv (nv x nv) for the last compute().
  void derivative(const Model& model, const Data& data, Eigen::MatrixXd& dtau) const;
  /// y = lambda' dtau/dv (nv) for the last compute(), in O(nv) instead of O(nv^2):
  ///   y_d = -w_d . B_j - v_d . (F_j x A_j) - w_d . (K_j A_j)
  /// for column d of joint j, with B_j = sum of lambda_c b_c over the columns c of the subtree of j
  /// (b_c = v_c x F_i + K_i' w_c + w_c x N_i, i the joint of c) and A_j = sum of lambda_c w_c over
  /// the columns of j's strict ancestors: the two cases of the derivative, summed by one backward
  /// and one forward pass.
  void weightedDerivative(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& lambda,
                          Eigen::Ref<Eigen::VectorXd> y);

 private:
  Eigen::Matrix<char, Eigen::Dynamic, Eigen::Dynamic> supports_;
  std::vector<int> jointOfColumn_;
  // Subtree sums per joint.
  std::vector<Eigen::Vector3d> force_, moment_, pureMoment_, firstMoment_;
  std::vector<Eigen::Matrix3d> k_;
  std::vector<double> mass_;
  std::vector<Eigen::Vector3d> below_, above_;  // B_j and A_j of weightedDerivative
};

}  // namespace dbm::planning::detail
