#pragma once
// The inputs of bench_dynamics.cpp (dbm) and bench_dynamics_pinocchio.cpp (Pinocchio), drawn
// here from nothing but the model's sizes and joint limits, so that both libraries time the same
// numbers without either benchmark linking the other library.
#include <Eigen/Core>

#include <cmath>
#include <random>
#include <vector>

namespace dbm::bench {

constexpr double kPi = 3.14159265358979323846;
constexpr int kDynamicsSamples = 64;  // cycled through, so that no single configuration stays in cache
constexpr const char* kContactFrames[] = {"left_sole", "right_sole", "left_hand_contact", "right_hand_contact"};

struct DynamicsSamples {
  std::vector<Eigen::VectorXd> qs, vs, as;
};

/// q = [base position in [-1, 1]^3, unit quaternion (x, y, z, w) uniform on the sphere, joint
/// angles uniform within [lower, upper] (or [-pi, pi] where unbounded)]; v and a standard normal.
/// Needs a floating base with one coordinate per joint after it (Pinocchio's and dbm's layout).
inline DynamicsSamples drawDynamicsSamples(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int nv) {
  std::mt19937 engine(42);
  std::normal_distribution<double> gaussian;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int nq = static_cast<int>(lower.size());
  DynamicsSamples out;
  for (int s = 0; s < kDynamicsSamples; ++s) {
    Eigen::VectorXd q(nq), v(nv), a(nv);
    for (int k = 0; k < 3; ++k) q[k] = 2.0 * unit(engine) - 1.0;
    Eigen::Vector4d quaternion;
    for (int k = 0; k < 4; ++k) quaternion[k] = gaussian(engine);
    q.segment<4>(3) = quaternion.normalized();
    for (int k = 7; k < nq; ++k) {
      const bool bounded = std::isfinite(lower[k]) && std::isfinite(upper[k]);
      const double lo = bounded ? lower[k] : -kPi, hi = bounded ? upper[k] : kPi;
      q[k] = lo + (hi - lo) * unit(engine);
    }
    for (int k = 0; k < nv; ++k) {
      v[k] = gaussian(engine);
      a[k] = gaussian(engine);
    }
    out.qs.push_back(q);
    out.vs.push_back(v);
    out.as.push_back(a);
  }
  return out;
}

}  // namespace dbm::bench
