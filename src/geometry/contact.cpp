#include <dbm/geometry/contact.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "../common/validate.hpp"

namespace dbm {

const char* toString(ContactKind kind) {
  switch (kind) {
    case ContactKind::Point: return "point";
    case ContactKind::Line: return "line";
    case ContactKind::Surface: return "surface";
  }
  return "unknown";
}

namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain; drops interior points, duplicates and points on edges (a corner
// counts when it bends the boundary by more than `tol` in area units).
MatrixX2d convexHull2d(const MatrixX2d& points, double tol) {
  std::vector<Eigen::Vector2d> p(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) p[i] = points.row(i).transpose();
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {  // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= tol) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= tol) --k;
    hull[k++] = p[i];
  }
  const std::size_t corners = k > 1 ? k - 1 : k;  // the last point repeats the first
  MatrixX2d out(corners, 2);
  for (std::size_t i = 0; i < corners; ++i) out.row(i) = hull[i].transpose();
  return out;
}

double extent(const MatrixX2d& points) { return points.rows() ? std::max(1.0, points.cwiseAbs().maxCoeff()) : 1.0; }

// Contact points further than this from their frame's origin (metres) are refused: beyond it the
// contact's centre, extent and generators overflow or lose every digit of the contact's size
// (libFuzzer found 1e308 coordinates reaching the hull as a runtime_error).
constexpr double kMaxCoordinate = 1e9;

void requireModerate(const MatrixX2d& points, const char* name) {
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    for (Eigen::Index k = 0; k < 2; ++k)
      if (std::abs(points(i, k)) > kMaxCoordinate)
        detail::fail(std::string(name) + " must be within " + detail::show(kMaxCoordinate) +
                     " m of the contact frame's origin, got " + detail::show(points(i, k)) + " at (" + detail::show(i) +
                     ", " + detail::show(k) + ")");
}

// Contacts wider than this (metres between two vertices) are refused: the hull finds the
// generators' span to 1e-9 of their extent, and across more than about 1e5 m the moments drown
// the friction directions of even mu = 1e-4 (libFuzzer found a 1.8e8 m line hulled as a point,
// its tangential forces made equalities).
constexpr double kMaxSpan = 1e4;

void requireModerateSpan(const MatrixX2d& points, const char* name) {
  if (points.rows() < 2) return;
  const Eigen::Vector2d span = points.colwise().maxCoeff() - points.colwise().minCoeff();
  if (span.norm() > kMaxSpan)
    detail::fail(std::string(name) + " must span at most " + detail::show(kMaxSpan) + " m, got " +
                 detail::show(span.norm()) + " m (their bounding box's diagonal)");
}

}  // namespace

Contact::Contact(ContactKind kind, MatrixX2d vertices, const FrictionCone& cone, const Eigen::Vector3d& reference)
    : kind_(kind), vertices_(std::move(vertices)), cone_(cone), reference_(reference) {
  detail::requireFinite(reference_, "contact reference point");
  requireModerate(vertices_, "contact vertices");
  requireModerateSpan(vertices_, "contact vertices");
}

Contact Contact::point(const FrictionCone& cone, const Eigen::Vector2d& location, const Eigen::Vector3d& reference) {
  detail::requireFinite(location, "point contact location");
  MatrixX2d v(1, 2);
  v.row(0) = location.transpose();
  return Contact(ContactKind::Point, v, cone, reference);
}

Contact Contact::line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const FrictionCone& cone,
                      const Eigen::Vector3d& reference) {
  detail::requireFinite(a, "line contact point a");
  detail::requireFinite(b, "line contact point b");
  const double scale = std::max({1.0, a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff()});
  if ((a - b).norm() <= 1e-9 * scale)
    detail::fail("a line contact needs two distinct points, got (" + detail::show(a.transpose()) + ") twice");
  MatrixX2d v(2, 2);
  v.row(0) = a.transpose();
  v.row(1) = b.transpose();
  return Contact(ContactKind::Line, v, cone, reference);
}

Contact Contact::surface(const MatrixX2d& points, const FrictionCone& cone, const Eigen::Vector3d& reference) {
  if (points.rows() < 3) detail::fail("a surface contact needs at least 3 points, got " + detail::show(points.rows()));
  detail::requireFinite(points, "surface contact points");
  const double scale = extent(points);
  // Corners within about 1e-9 of the extent from the line through their neighbours are dropped:
  // such a sliver corner changes no force by more than rounding, but its near-coplanar wrench
  // generators broke both hull engines (Qhull's topology error QH6271, CGAL's cutting facets;
  // tests/fuzz/known/contact-ci-2026-12-23).
  MatrixX2d hull = convexHull2d(points, 1e-9 * scale * scale);
  // A perimeter with fewer than 3 corners, or of negligible area, is a line or a point.
  double area2 = 0.0;
  for (Eigen::Index i = 0; i < hull.rows(); ++i) {
    const Eigen::Index j = (i + 1) % hull.rows();
    area2 += hull(i, 0) * hull(j, 1) - hull(j, 0) * hull(i, 1);
  }
  if (hull.rows() < 3 || area2 <= 1e-10 * scale * scale)
    detail::fail("surface contact points are collinear or coincident (enclosed area " + detail::show(0.5 * area2) +
                 "); use a line or point contact");
  return Contact(ContactKind::Surface, std::move(hull), cone, reference);
}

Contact Contact::partial(const std::vector<int>& vertexIndices) const {
  if (vertexIndices.empty()) detail::fail("a partial contact needs at least one vertex index");
  MatrixX2d sub(static_cast<Eigen::Index>(vertexIndices.size()), 2);
  for (std::size_t i = 0; i < vertexIndices.size(); ++i) {
    const int index = vertexIndices[i];
    if (index < 0 || index >= vertices_.rows())
      detail::fail("partial contact vertex index " + detail::show(index) + " is out of range [0, " +
                   detail::show(vertices_.rows()) + ")");
    sub.row(static_cast<Eigen::Index>(i)) = vertices_.row(index);
  }
  return fromVertices(sub, cone_, reference_);
}

Contact Contact::fromSite(const ContactSite& site, const FrictionCone& cone) {
  if (site.vertices.rows() == 0) detail::fail("contact site '" + site.name + "' has no vertices");
  return fromVertices(site.vertices, cone, Eigen::Vector3d::Zero());
}

Contact Contact::fromVertices(const MatrixX2d& vertices, const FrictionCone& cone, const Eigen::Vector3d& reference) {
  if (vertices.rows() == 1) return point(cone, vertices.row(0).transpose(), reference);
  if (vertices.rows() == 2) return line(vertices.row(0).transpose(), vertices.row(1).transpose(), cone, reference);
  return surface(vertices, cone, reference);
}

}  // namespace dbm
