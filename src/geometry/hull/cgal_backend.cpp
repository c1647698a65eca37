// CGAL's d-dimensional triangulation as a hull backend: orientation tests are exact (filtered
// predicates on the double input), so coplanar generators are recognised exactly, and the hull
// facets are the finite faces of the infinite full cells.
#include <CGAL/Epick_d.h>
#include <CGAL/Triangulation.h>

#include <Eigen/LU>
#include <stdexcept>
#include <vector>

#include "hull.hpp"

namespace dbm::detail {

Hyperplanes cgalHyperplanes(const Eigen::MatrixXd& points) {
  using Kernel = CGAL::Epick_d<CGAL::Dynamic_dimension_tag>;
  using Triangulation = CGAL::Triangulation<Kernel>;
  const int dim = static_cast<int>(points.rows());

  std::vector<Kernel::Point_d> input;
  input.reserve(points.cols());
  for (Eigen::Index j = 0; j < points.cols(); ++j) input.emplace_back(points.col(j).data(), points.col(j).data() + dim);
  Triangulation triangulation(dim);
  triangulation.insert(input.begin(), input.end());
  if (triangulation.current_dimension() != dim)
    throw std::runtime_error("CGAL: the generator points do not span the expected dimension");

  const Eigen::VectorXd centroid = points.rowwise().mean();
  std::vector<Eigen::VectorXd> normals;
  std::vector<double> offsets;
  Eigen::MatrixXd simplex(dim, dim);
  for (auto cell = triangulation.full_cells_begin(); cell != triangulation.full_cells_end(); ++cell) {
    if (!triangulation.is_infinite(cell)) continue;
    int k = 0;
    for (int v = 0; v <= dim; ++v) {
      const auto vertex = cell->vertex(v);
      if (triangulation.is_infinite(vertex)) continue;
      const auto& p = vertex->point();
      for (int i = 0; i < dim; ++i) simplex(i, k) = p[i];
      ++k;
    }
    // The facet normal spans the null space of the simplex's edge vectors.
    Eigen::MatrixXd edges = (simplex.rightCols(dim - 1).colwise() - simplex.col(0)).transpose();
    Eigen::FullPivLU<Eigen::MatrixXd> lu(edges);
    Eigen::MatrixXd kernel = lu.kernel();
    if (kernel.cols() != 1) continue;  // cannot happen for a proper simplex; skip defensively
    Eigen::VectorXd n = kernel.col(0).normalized();
    if (n.dot(centroid - simplex.col(0)) < 0) n = -n;
    normals.push_back(n);
    offsets.push_back(n.dot(simplex.col(0)));
  }
  Hyperplanes out;
  out.normals.resize(dim, static_cast<Eigen::Index>(normals.size()));
  out.offsets.resize(static_cast<Eigen::Index>(normals.size()));
  for (std::size_t f = 0; f < normals.size(); ++f) {
    out.normals.col(static_cast<Eigen::Index>(f)) = normals[f];
    out.offsets(static_cast<Eigen::Index>(f)) = offsets[f];
  }
  return out;
}

}  // namespace dbm::detail
