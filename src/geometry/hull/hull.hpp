#pragma once
// Internal interface of the convex-hull backends: both take full-dimensional points and return
// the supporting hyperplanes of the hull's facets. Merging and validation happen in the caller.
#include <Eigen/Core>

namespace dbm::detail {

/// Facet f satisfies normals.col(f) . x >= offsets(f) for every input point x, with equality on
/// the facet; normals have unit length (inward). A backend may return one hyperplane per
/// simplex of a triangulated facet; duplicates are expected.
struct Hyperplanes {
  Eigen::MatrixXd normals;  // d x F
  Eigen::VectorXd offsets;  // F
};

/// points: d x N, affinely spanning R^d (d >= 2). Throw std::runtime_error on engine failure.
/// merge = false runs Qhull without pre-merging (option Q0): it returns one hyperplane per
/// simplex, about 3x faster on these highly coplanar point sets; merge = true lets Qhull merge
/// coplanar facets itself (its default), the fallback when the fast run fails.
Hyperplanes qhullHyperplanes(const Eigen::MatrixXd& points, bool merge);
Hyperplanes cgalHyperplanes(const Eigen::MatrixXd& points);

}  // namespace dbm::detail
