#include <dbm/geometry/friction_cone.hpp>

#include <cmath>

#include "../common/validate.hpp"

namespace dbm {

namespace {
constexpr double kPi = 3.14159265358979323846;

// The range of friction coefficients a pyramid takes. Outside it the generators' tangential
// parts dwarf their normal ones (or vanish next to them) and the hulls lose facets: at mu = 1e5
// and 1e-5 Qhull and CGAL already disagree, at 1e6 and 1e-8 CGAL finds no facet, at 1e154 the
// rows are NaN and below 1e-10 the hull fails (found by tests/python/test_properties.py).
// [1e-4, 1e4] is far wider than any physical contact.
constexpr double kMinFriction = 1e-4, kMaxFriction = 1e4;
// Beyond it, rounding in phase + 2 pi k / m exceeds 1e-10 rad.
constexpr double kMaxPhase = 1e6;

}  // namespace

FrictionCone::FrictionCone(double mu, int faces, double phase) : mu_(mu), faces_(faces), phase_(phase) {
  detail::requireFinite(mu, "friction coefficient mu");
  if (!(mu > 0.0)) detail::fail("friction coefficient mu must be > 0, got " + detail::show(mu));
  if (mu < kMinFriction || mu > kMaxFriction)
    detail::fail("friction coefficient mu must be in [" + detail::show(kMinFriction) + ", " +
                 detail::show(kMaxFriction) + "], got " + detail::show(mu));
  if (faces < 3) detail::fail("a friction pyramid needs at least 3 faces, got " + detail::show(faces));
  // Past a few thousand faces the pyramid is the cone to machine precision and the hull
  // sizes explode; refuse rather than run for hours.
  if (faces > 4096) detail::fail("friction pyramid faces must be <= 4096, got " + detail::show(faces));
  detail::requireFinite(phase, "friction pyramid phase");
  // phase + 2 pi k / m must still tell the edges apart (libFuzzer: a phase of -1.8e308 gave all
  // edges one direction, and the hull a runtime_error).
  if (std::abs(phase) > kMaxPhase)
    detail::fail("friction pyramid phase must be within +-" + detail::show(kMaxPhase) + " rad, got " +
                 detail::show(phase));
}

FrictionCone FrictionCone::typeA(double mu, int faces) {
  // Edges at 2*pi*(k - 1/2)/m, k = 1..m (eq. 6): the first edge sits half a sector past the x axis.
  return FrictionCone(mu, faces, faces >= 3 ? kPi / faces : 0.0);
}

FrictionCone FrictionCone::typeB(double mu, int faces) { return FrictionCone(mu, faces, 0.0); }

Eigen::Vector3d FrictionCone::edge(int k) const {
  if (k < 0 || k >= faces_)
    detail::fail("pyramid edge index must be in [0, " + detail::show(faces_) + "), got " + detail::show(k));
  const double angle = phase_ + 2.0 * kPi * k / faces_;
  return {mu_ * std::cos(angle), mu_ * std::sin(angle), 1.0};
}

Eigen::Matrix<double, 3, Eigen::Dynamic> FrictionCone::spanForm() const {
  Eigen::Matrix<double, 3, Eigen::Dynamic> U(3, faces_);
  for (int k = 0; k < faces_; ++k) U.col(k) = edge(k);
  return U;
}

Eigen::Matrix<double, Eigen::Dynamic, 3> FrictionCone::faceForm() const {
  // The face between edges k and k+1 faces the mid angle; its inward normal tilts up by the
  // apothem mu cos(pi/m), which makes it orthogonal to both edges.
  Eigen::Matrix<double, Eigen::Dynamic, 3> S(faces_, 3);
  const double apothem = mu_ * std::cos(kPi / faces_);
  for (int k = 0; k < faces_; ++k) {
    const double mid = phase_ + 2.0 * kPi * (k + 0.5) / faces_;
    Eigen::Vector3d n(-std::cos(mid), -std::sin(mid), apothem);
    S.row(k) = n.normalized().transpose();
  }
  return S;
}

double FrictionCone::volumeFraction() const {
  // Cross-sections at F_z = 1: a regular m-gon inscribed in a circle of radius mu.
  return faces_ * std::sin(2.0 * kPi / faces_) / (2.0 * kPi);
}

double FrictionCone::forceFraction() const { return std::cos(kPi / faces_); }

}  // namespace dbm
