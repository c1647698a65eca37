#pragma once
// A rigid transform (rotation + translation) and the few spatial-algebra helpers the
// rigid-body algorithms share. Spatial motions are 6-vectors [linear; angular] and spatial
// forces [force; moment], both taken at the origin of the frame they are expressed in.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <dbm/spatial/types.hpp>

namespace dbm {

/// Placement of a frame B in a frame A: p_A = rotation * p_B + translation.
struct Transform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Transform() = default;
  Transform(const Eigen::Matrix3d& r, const Eigen::Vector3d& p) : rotation(r), translation(p) {}

  static Transform identity() { return Transform(); }

  Transform operator*(const Transform& other) const {
    return Transform(rotation * other.rotation, rotation * other.translation + translation);
  }
  Transform inverse() const { return Transform(rotation.transpose(), -(rotation.transpose() * translation)); }
  /// Maps a point given in B into A.
  Eigen::Vector3d act(const Eigen::Vector3d& point) const { return rotation * point + translation; }
  /// The 4x4 homogeneous matrix, for users who want one.
  Eigen::Matrix4d matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = rotation;
    m.topRightCorner<3, 1>() = translation;
    return m;
  }
};

namespace spatial {

/// [a]x b = a.cross(b), as a matrix.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

/// [a]x [a]x = a a' - |a|^2 I, the matrix of the parallel-axis theorem.
inline Eigen::Matrix3d skewSquared(const Eigen::Vector3d& a) {
  return a * a.transpose() - a.squaredNorm() * Eigen::Matrix3d::Identity();
}

/// Motion-on-motion cross product m1 x m2 (how a motion vector changes when carried by m1).
inline Vector6d crossMotion(const Vector6d& m1, const Vector6d& m2) {
  Vector6d out;
  const Eigen::Vector3d v1 = m1.head<3>(), w1 = m1.tail<3>(), v2 = m2.head<3>(), w2 = m2.tail<3>();
  out.head<3>() = w1.cross(v2) + v1.cross(w2);
  out.tail<3>() = w1.cross(w2);
  return out;
}

/// Motion-on-force cross product m x* f (the dual of crossMotion).
inline Vector6d crossForce(const Vector6d& m, const Vector6d& f) {
  Vector6d out;
  const Eigen::Vector3d v = m.head<3>(), w = m.tail<3>(), fl = f.head<3>(), fa = f.tail<3>();
  out.head<3>() = w.cross(fl);
  out.tail<3>() = v.cross(fl) + w.cross(fa);
  return out;
}

}  // namespace spatial
}  // namespace dbm
