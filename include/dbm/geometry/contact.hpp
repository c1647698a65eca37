#pragma once
// Contacts between one robot segment and the environment, each described in its own frame
// whose z axis is the contact normal and whose plane z = 0 holds the contact points.
#include <dbm/geometry/contact_site.hpp>
#include <dbm/geometry/friction_cone.hpp>
#include <dbm/spatial/types.hpp>

#include <vector>

namespace dbm {

enum class ContactKind { Point, Line, Surface };

/// Returns "point", "line" or "surface".
const char* toString(ContactKind kind);

class Contact {
 public:
  /// A single point (x, y) of the contact plane (default: the frame origin).
  static Contact point(const FrictionCone& cone, const Eigen::Vector2d& location = Eigen::Vector2d::Zero(),
                       const Eigen::Vector3d& reference = Eigen::Vector3d::Zero());
  /// The segment between two distinct points.
  static Contact line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const FrictionCone& cone,
                      const Eigen::Vector3d& reference = Eigen::Vector3d::Zero());
  /// A planar patch whose perimeter is the convex hull of >= 3 points, not all collinear.
  /// Points inside the hull (or on its edges) drop out; vertices() keeps the corners in
  /// counter-clockwise order.
  static Contact surface(const MatrixX2d& points, const FrictionCone& cone,
                         const Eigen::Vector3d& reference = Eigen::Vector3d::Zero());

  /// The contact of a model's site, in the site's frame (reference point: the frame origin):
  /// 1 vertex gives a point contact at it, 2 a line, 3 or more a surface.
  static Contact fromSite(const ContactSite& site, const FrictionCone& cone);

  /// A contact made of some of this contact's vertices (e.g. the front edge or one corner of a
  /// sole), with the same cone and reference point: 1 index gives a point contact, 2 a line,
  /// 3 or more a surface.
  Contact partial(const std::vector<int>& vertexIndices) const;

  ContactKind kind() const { return kind_; }
  const FrictionCone& cone() const { return cone_; }
  /// Contact points, one per row (1 for a point, 2 for a line, the hull corners for a surface).
  const MatrixX2d& vertices() const { return vertices_; }
  /// The point about which contact moments are taken, in the contact frame.
  const Eigen::Vector3d& reference() const { return reference_; }

 private:
  // 1 vertex: a point contact, 2: a line, more: a surface.
  static Contact fromVertices(const MatrixX2d& vertices, const FrictionCone& cone, const Eigen::Vector3d& reference);
  Contact(ContactKind kind, MatrixX2d vertices, const FrictionCone& cone, const Eigen::Vector3d& reference);
  ContactKind kind_;
  MatrixX2d vertices_;
  FrictionCone cone_;
  Eigen::Vector3d reference_;
};

}  // namespace dbm
