#pragma once
// Shared helpers of the dynamics tests: the models they use and finite-difference tools.
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/kinematics.hpp>
#include <dbm/dynamics/model.hpp>

#include <Eigen/Geometry>
#include <random>

namespace dbm::test {

/// Loaded once: parsing the URDF for every test case would dominate the run time.
inline const Model& humanoidModel() {
  static const Model model = Model::humanoid();
  return model;
}

inline Eigen::VectorXd randomVelocity(const Model& model, unsigned seed, double scale = 1.0) {
  std::mt19937 engine(seed);
  std::normal_distribution<double> gaussian(0.0, scale);
  Eigen::VectorXd v(model.nv);
  for (int i = 0; i < model.nv; ++i) v[i] = gaussian(engine);
  return v;
}

/// Rotation vector of R (log map), for finite differences of orientations.
inline Eigen::Vector3d rotationVector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

inline double relativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

}  // namespace dbm::test
