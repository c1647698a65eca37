#pragma once
// Level 0, the physics, solved once per tick (internal): every x = [qdd; tau; F_ext] with
// H qdd + h0 = S' tau + Jbar' F and Jbar qdd + Jbardot v = 0 is x = x0 + Phi u.
//
// The actuated rows of eq. 22 give tau = H_a qdd + h0_a - Jbar_a' F, an affine function of
// y = [qdd; F]; what remains is M y = m with
//   M = [H_u  -Jbar_u'; Jbar  0],  m = [-h0_u; -Jbardot v]
// (H_u, h0_u, Jbar_u: the floating base's 6 rows or columns; a fixed base has no such rows).
// A column-pivoted Householder QR  M' P = Q R  reveals M's rank r: the last ny - r columns of Q
// are an orthonormal basis N of M's null space, and y0 = Q [s; 0] with s the least-squares
// solution of R(1:r, :)' s = P' m solves M y = m (in least squares when redundant contacts make
// it inconsistent to rounding). Then Phi = T N and x0 = T y0 + t for the affine map x = T y + t.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>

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
  Eigen::MatrixXd Mt_;  // M', ny x (unactuated + nf)
  Eigen::VectorXd m_;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_;
  Eigen::VectorXd c_, y0_, work_;
  Eigen::MatrixXd s_;  // ny x 1: Eigen applies reflectors to a vector block through a temporary
  Eigen::MatrixXd N_, phi_;
  Eigen::VectorXd x0_;
  // Least squares when M is rank deficient: the normal equations of the r pivoted columns.
  Eigen::MatrixXd trapezoid_, normal_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace dbm::control::detail
