#pragma once
// Level 0, the physics, solved once per tick (internal): every x = [qdd; tau; F_ext] with
// H qdd + h0 = S' tau + Jbar' F and Jbar qdd + Jbardot v = 0 is x = x0 + Phi u.
//
// The actuated rows of eq. 22 give tau = H_a qdd + h0_a - Jbar_a' F, an affine function of
// y = [qdd; F]; what remains is M y = m with
//   M = [H_u  -Jbar_u'; Jbar  0],  m = [-h0_u; -Jbardot v]
// (H_u, h0_u, Jbar_u: the floating base's 6 rows or columns; a fixed base has no such rows).
// A column-pivoted Householder QR  M P = Q R  reveals M's rank r, R = [R11 R12] on its first r
// rows (the others are below the rank threshold). With z = P' y, M y = Q R z, so the ny - r
// columns of N = P [-R11^-1 R12; I] span M's null space, and y0 = P [R11^-1 (Q'm)_1..r; 0]
// solves M y = m (in least squares when redundant contacts make it inconsistent to rounding:
// the residual is then Q'm's last rows, which no z changes). N is not orthonormal and need not
// be: ReducedProblem rescales whatever basis it gets to the metric |tau|^2 + |F|^2.
// Then Phi = T N and x0 = T y0 + t for the affine map x = T y + t.
#include <Eigen/Core>

#include "task_rows.hpp"

namespace dbm::control::detail {

class LevelZero {
 public:
  void allocate(const Sizes& sizes, bool floating_base);
  /// Factorises this tick's level 0. The basis is resized (allocated) only when M's rank
  /// changes. No heap allocation otherwise.
  void compute(const Eigen::MatrixXd& H, const Eigen::VectorXd& h0, const Eigen::MatrixXd& Jbar,
               const Eigen::VectorXd& jbarDotV, double rankTolerance);

  int dimension() const { return static_cast<int>(phi_.cols()); }  ///< entries of u
  const Eigen::MatrixXd& phi() const { return phi_; }              ///< nx x dimension()
  const Eigen::VectorXd& x0() const { return x0_; }                ///< nx

 private:
  Sizes sizes_;
  int unactuated_ = 0;  // 6 for a floating base, 0 otherwise
  // Column-pivoted Householder QR of M (Eigen's ColPivHouseholderQR: its pivoting, norm
  // downdating and rank rule) on M' in Mt_, so that each reflector's update of the trailing
  // block is one product and one rank-1 update over contiguous columns (the wide M's row-vector
  // updates cost four times as much): R' in Mt_'s lower triangle, the reflectors' essential
  // parts in its upper one, tau_, and the column order perm_.
  void factorize(double rankTolerance);
  Eigen::MatrixXd Mt_;  // ny x (unactuated + nf)
  Eigen::VectorXd m_;
  Eigen::VectorXd tau_, normsUpdated_, normsDirect_, v_, w_;
  Eigen::VectorXi perm_;
  int rank_ = 0;
  Eigen::VectorXd z_, y0_;
  Eigen::MatrixXd Xt_;  // -(R11^-1 R12)' (ny - rank x rank)
  Eigen::MatrixXd N_, phi_;
  Eigen::VectorXd x0_;
};

}  // namespace dbm::control::detail
