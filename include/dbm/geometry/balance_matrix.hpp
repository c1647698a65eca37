#pragma once
// The Dynamic Balance Matrix of one contact (paper section 2.2, eq. 7-15).
#include <dbm/geometry/contact.hpp>
#include <dbm/spatial/types.hpp>

#include <string>
#include <vector>

namespace dbm {

/// Convex-hull engines. Both give the same rows (within 1e-9 after normalisation).
enum class HullBackend {
  Qhull,  ///< libqhull_r, floating point; the default.
  /// CGAL's d-dimensional hull with exact predicates; the reference. For a line or point
  /// contact a facet may come out cutting the generators (exact predicates on rounded, projected
  /// points); those rows are then taken from Qhull's merged run instead.
  Cgal
};

/// Parses "qhull" or "cgal"; throws std::invalid_argument for anything else.
HullBackend parseHullBackend(const std::string& name);
const char* toString(HullBackend backend);

/// Two facets of the generator hull are one row of Z when every generator lies on both of them
/// or on neither, judged with this tolerance on the distance of a generator (scaled to the
/// contact's size) from a unit-normal hyperplane. cos/sin rounding moves points by ~1e-16, so
/// genuinely coplanar simplices are within it, and distinct facets of any contact whose points
/// are more than ~1e-7 of its size apart are not.
constexpr double kFacetMergeTolerance = 1e-9;

/// Default tolerance of BalanceMatrix::contains, relative to max(1, |w|).
constexpr double kContainsTolerance = 1e-9;

/// Z w >= 0 and E w = 0 hold for a contact wrench w = [F; M] (force, and moment about the
/// contact's reference point, both in the contact frame) exactly when forces at the contact
/// points, each inside its friction pyramid, sum to w (Theorem 1).
struct BalanceMatrix {
  /// Inequality rows, one per facet of the generator hull, each of unit norm, no duplicates.
  MatrixX6d Z;
  /// Equality rows of the hull's affine span: 0 rows for a surface contact, 1 for a line
  /// (no moment about the line), 3 for a point (no moment about the point). Orthonormal.
  MatrixX6d E;
  /// The contact's reference point (contact frame): the moments w refers to are about it.
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();

  /// True when Z w >= -tol * max(1, |w|) and |E w| <= tol * max(1, |w|). w must be finite.
  bool contains(const Vector6d& w, double tol = kContainsTolerance) const;
  /// min over rows of Z w (how far w is from the nearest facet; negative when outside). Ignores E.
  double margin(const Vector6d& w) const;
};

/// Computes the DBM of a contact with the chosen hull backend.
BalanceMatrix balanceMatrix(const Contact& contact, HullBackend backend = HullBackend::Qhull);

/// balanceMatrix of each contact, in order, computed on worker threads (threads: 0 for all
/// cores; never more than contacts.size()). Entry i equals balanceMatrix(contacts[i], backend).
/// Throws std::invalid_argument for threads < 0, and rethrows the first contact's error.
std::vector<BalanceMatrix> balanceMatrices(const std::vector<Contact>& contacts,
                                           HullBackend backend = HullBackend::Qhull, int threads = 0);

/// The generators of the contact wrench cone, one 6-vector [u; r x u] per (point, pyramid edge)
/// pair, point-major; their 5-D images (eq. 12) are the columns of P in eq. 10-11.
Eigen::Matrix<double, 6, Eigen::Dynamic> wrenchGenerators(const Contact& contact);

}  // namespace dbm
