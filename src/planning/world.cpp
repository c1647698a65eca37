#include <dbm/planning/world.hpp>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include "../common/validate.hpp"

namespace dbm::planning {

namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

Eigen::Vector3d Surface::toLocal(const Eigen::Vector3d& world) const {
  return rotation.transpose() * (world - position);
}

bool Surface::containsLocal(const Eigen::Vector2d& point, double tolerance) const {
  const Eigen::Index n = vertices.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d a = vertices.row(i).transpose(), b = vertices.row((i + 1) % n).transpose();
    const Eigen::Vector2d edge = b - a;
    // Counter-clockwise: inside is on the left of every edge.
    if (cross2(edge, point - a) < -tolerance * edge.norm()) return false;
  }
  return true;
}

void World::addSurface(const std::string& name, const Eigen::MatrixXd& vertices, const Eigen::Matrix3d& rotation,
                       const Eigen::Vector3d& position, double mu) {
  using dbm::detail::fail;
  using dbm::detail::show;
  if (name.empty()) fail("surface name must not be empty");
  for (const Surface& s : surfaces_)
    if (s.name == name) fail("a surface named '" + name + "' is already in the world");
  const std::string what = "surface '" + name + "'";
  if (vertices.cols() != 2 && vertices.cols() != 3)
    fail("vertices of " + what + " must have 2 (x, y) or 3 (x, y, z) columns, got " + show(vertices.cols()));
  if (vertices.rows() < 3) fail("vertices of " + what + " must have at least 3 rows, got " + show(vertices.rows()));
  dbm::detail::requireFinite(vertices, ("vertices of " + what).c_str());
  if (vertices.cols() == 3) {
    const double off = vertices.col(2).cwiseAbs().maxCoeff();
    if (off > 1e-9)
      fail("vertices of " + what +
           " are not planar: the polygon lies in its frame's z = 0 plane, but a vertex has z = " + show(off));
  }
  dbm::detail::requireRotation(rotation, "rotation of " + what);
  dbm::detail::requireFinite(position, ("position of " + what).c_str());
  if (!std::isfinite(mu) || !(mu > 0.0)) fail("mu of " + what + " must be finite and > 0, got " + show(mu));

  Surface s;
  s.name = name;
  s.vertices = vertices.leftCols<2>();
  // Convex: every turn the same way, none straight; stored counter-clockwise.
  const Eigen::Index n = s.vertices.rows();
  double scale = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) scale = std::max(scale, s.vertices.row(i).norm());
  int left = 0, right = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d a = s.vertices.row(i).transpose(), b = s.vertices.row((i + 1) % n).transpose(),
                          c = s.vertices.row((i + 2) % n).transpose();
    const double turn = cross2(b - a, c - b);
    if (std::abs(turn) <= 1e-12 * std::max(1.0, scale * scale))
      fail("vertices of " + what + " have three consecutive collinear (or repeated) corners at vertex " +
           show((i + 1) % n));
    (turn > 0 ? left : right) += 1;
  }
  if (left > 0 && right > 0) fail("vertices of " + what + " do not form a convex polygon (turns both ways)");
  // A star-shaped outline turning one way but winding twice is not convex either.
  double winding = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d a = s.vertices.row(i).transpose(), b = s.vertices.row((i + 1) % n).transpose(),
                          c = s.vertices.row((i + 2) % n).transpose();
    winding += std::atan2(cross2(b - a, c - b), (b - a).dot(c - b));
  }
  if (std::abs(std::abs(winding) - 2.0 * 3.14159265358979323846) > 1e-6)
    fail("vertices of " + what + " do not form a simple convex polygon (they wind " + show(winding / 6.283185307) +
         " times)");
  if (right > 0) s.vertices = s.vertices.colwise().reverse().eval();
  s.rotation = rotation;
  s.position = position;
  s.mu = mu;
  surfaces_.push_back(std::move(s));
}

const Surface& World::surface(const std::string& name) const {
  for (const Surface& s : surfaces_)
    if (s.name == name) return s;
  std::string known;
  for (const Surface& s : surfaces_) known += (known.empty() ? "" : ", ") + s.name;
  dbm::detail::fail("no surface named '" + name + "' in the world (surfaces: " + (known.empty() ? "none" : known) +
                    ")");
}

std::optional<std::size_t> World::surfaceAt(const Eigen::Vector3d& point, double distance) const {
  std::optional<std::size_t> best;
  double bestDistance = kInf;
  for (std::size_t i = 0; i < surfaces_.size(); ++i) {
    const Eigen::Vector3d local = surfaces_[i].toLocal(point);
    const double d = std::abs(local.z());
    if (d > distance || !surfaces_[i].containsLocal(local.head<2>(), distance)) continue;
    if (d <= bestDistance + 1e-12) {
      best = i;
      bestDistance = std::min(d, bestDistance);
    }
  }
  return best;
}

double World::largestMu() const {
  double mu = 0.0;
  for (const Surface& s : surfaces_) mu = std::max(mu, s.mu);
  return mu;
}

}  // namespace dbm::planning
