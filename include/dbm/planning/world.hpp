#pragma once
// The environment a contact plan moves over: flat convex surfaces, each with its own friction.
#include <dbm/spatial/types.hpp>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace dbm::planning {

/// A convex polygon in the x-y plane of its own frame (z: the surface normal, pointing out of
/// the surface), placed in the world by rotation (the frame's axes in world coordinates) and
/// position (its origin), with a Coulomb friction coefficient.
struct Surface {
  std::string name;
  MatrixX2d vertices;  ///< counter-clockwise corners, surface frame
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double mu = 1.0;

  /// The surface frame coordinates of a world point.
  Eigen::Vector3d toLocal(const Eigen::Vector3d& world) const;
  /// True when the in-plane point (x, y) lies inside the polygon or on its boundary (to tolerance, m).
  bool containsLocal(const Eigen::Vector2d& point, double tolerance = 1e-9) const;
  Eigen::Vector3d normal() const { return rotation.col(2); }
};

class World {
 public:
  /// Adds a surface. vertices: n >= 3 rows of (x, y) in the surface frame, or (x, y, z) with
  /// z = 0 (to 1e-9: the polygon must be planar), forming a convex polygon in either order
  /// (stored counter-clockwise; no three consecutive corners collinear). Throws
  /// std::invalid_argument naming the surface for a duplicate or empty name, a non-convex or
  /// non-planar polygon, a non-rotation, NaN anywhere, or mu <= 0.
  void addSurface(const std::string& name, const Eigen::MatrixXd& vertices, const Eigen::Matrix3d& rotation,
                  const Eigen::Vector3d& position, double mu);

  const std::vector<Surface>& surfaces() const { return surfaces_; }
  /// Throws std::invalid_argument naming an unknown surface.
  const Surface& surface(const std::string& name) const;
  /// The surface a world point lies on: within `distance` (m) of its plane and inside its polygon
  /// (to `distance` as well). Among several, the nearest plane; at equal distance, the one added
  /// last (a patch laid on a larger surface wins). Empty when none.
  std::optional<std::size_t> surfaceAt(const Eigen::Vector3d& point, double distance = 1e-3) const;
  /// The largest friction coefficient of all surfaces (0 for an empty world).
  double largestMu() const;

 private:
  std::vector<Surface> surfaces_;
};

}  // namespace dbm::planning
