#pragma once
// The m-faced friction pyramid that replaces the Coulomb cone |F_t| <= mu F_z (paper eq. 2-6).
#include <Eigen/Core>

namespace dbm {

/// A regular m-faced pyramid inscribed in the friction cone of coefficient mu: its edges lie on
/// the cone, at angles phase + 2*pi*k/m (k = 0..m-1) around the contact normal z.
/// Orientation "A" (paper eq. 6, faces parallel to the x and y axes when m is divisible by 4)
/// is phase = pi/m; orientation "B" (edges in the x-z and y-z planes) is phase = 0.
class FrictionCone {
 public:
  /// Throws std::invalid_argument unless 1e-4 <= mu <= 1e4 (outside it the hulls lose facets),
  /// 3 <= faces <= 4096 and |phase| <= 1e6 (rad).
  FrictionCone(double mu, int faces, double phase);
  static FrictionCone typeA(double mu, int faces);
  static FrictionCone typeB(double mu, int faces);

  double mu() const { return mu_; }
  int faces() const { return faces_; }
  double phase() const { return phase_; }

  /// Edge k, (mu cos t_k, mu sin t_k, 1): a force of unit normal component on the cone.
  Eigen::Vector3d edge(int k) const;
  /// Span form U (3 x m, eq. 5-6): F is in the pyramid iff F = U alpha with alpha >= 0.
  Eigen::Matrix<double, 3, Eigen::Dynamic> spanForm() const;
  /// Face form S (m x 3, eq. 3): F is in the pyramid iff S F >= 0. Rows are unit vectors; row k
  /// is the inward normal of the face between edges k and k+1.
  Eigen::Matrix<double, Eigen::Dynamic, 3> faceForm() const;

  /// Share of the cone's volume the pyramid keeps: m sin(2 pi / m) / (2 pi).
  double volumeFraction() const;
  /// Share of the maximal tangential force kept in the worst direction: cos(pi / m).
  double forceFraction() const;

 private:
  double mu_;
  int faces_;
  double phase_;
};

}  // namespace dbm
