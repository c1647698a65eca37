#pragma once
// Fixed-size Eigen aliases and constants used across the public API.
#include <Eigen/Core>
#include <limits>

namespace dbm {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
/// Rows of linear conditions acting on a wrench [Fx, Fy, Fz, Mx, My, Mz].
using MatrixX6d = Eigen::Matrix<double, Eigen::Dynamic, 6>;
/// Planar points, one per row, in a contact frame (z = 0 is the contact plane).
using MatrixX2d = Eigen::Matrix<double, Eigen::Dynamic, 2>;

/// "No bound": the value of an absent lower (negated) or upper limit.
inline constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace dbm
