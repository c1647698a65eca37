#pragma once
// [a]x [a]x = a a^T - |a|^2 I, the matrix in the parallel-axis theorem (internal).
#include <Eigen/Core>

namespace dbm {

inline Eigen::Matrix3d skewSquared(const Eigen::Vector3d& a) {
  return a * a.transpose() - a.squaredNorm() * Eigen::Matrix3d::Identity();
}

}  // namespace dbm
