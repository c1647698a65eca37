#include <dbm/geometry/balance_matrix.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <stdexcept>

#include "../common/validate.hpp"
#include "hull/hull.hpp"

namespace dbm {

HullBackend parseHullBackend(const std::string& name) {
  if (name == "qhull") return HullBackend::Qhull;
  if (name == "cgal") return HullBackend::Cgal;
  detail::fail("unknown hull backend '" + name + "' (expected 'qhull' or 'cgal')");
}

const char* toString(HullBackend backend) { return backend == HullBackend::Cgal ? "cgal" : "qhull"; }

namespace {

// The generators of eq. 11 with moments about `point` (contact frame).
Eigen::Matrix<double, 6, Eigen::Dynamic> generatorsAbout(const Contact& contact, const Eigen::Vector3d& point) {
  const auto U = contact.cone().spanForm();
  const MatrixX2d& v = contact.vertices();
  const Eigen::Index m = U.cols();
  Eigen::Matrix<double, 6, Eigen::Dynamic> G(6, v.rows() * m);
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const Eigen::Vector3d r = Eigen::Vector3d(v(i, 0), v(i, 1), 0.0) - point;
    for (Eigen::Index j = 0; j < m; ++j) {
      const Eigen::Vector3d u = U.col(j);
      G.col(i * m + j) << u, r.cross(u);
    }
  }
  return G;
}

}  // namespace

Eigen::Matrix<double, 6, Eigen::Dynamic> wrenchGenerators(const Contact& contact) {
  return generatorsAbout(contact, contact.reference());
}

namespace {

// A reference point further than kFarReference times the contact's extent (at least
// kMinExtent) from the contact's centre would put generator coordinates of very different
// sizes in one hull, which Qhull misjudges (flat simplices, lost facets): the rows are computed
// about the centre and moved. Beyond kMaxReference times the extent, the moved rows' entries
// would dwarf the friction terms below double precision: refused.
constexpr double kFarReference = 100.0;
constexpr double kMaxReference = 1e12;
constexpr double kMinExtent = 0.01;  // m: the extent a point contact is given

// Rows of wrenches [F; M_a] (moments about a) rewritten for [F; M_b], d = b - a: since
// M_a = M_b + d x F, z_F . F + z_M . M_a = (z_F - d x z_M) . F + z_M . M_b.
void moveRows(MatrixX6d& rows, const Eigen::Vector3d& d) {
  for (Eigen::Index i = 0; i < rows.rows(); ++i) {
    const Eigen::Vector3d zm = rows.row(i).tail<3>().transpose();
    rows.row(i).head<3>() -= d.cross(zm).transpose();
  }
}

// Eq. 12: every generator has F_z = 1, so dropping that coordinate gives its 5-D point.
Eigen::MatrixXd fiveDimensionalPoints(const Eigen::Matrix<double, 6, Eigen::Dynamic>& G) {
  Eigen::MatrixXd P(5, G.cols());
  P.row(0) = G.row(0);
  P.row(1) = G.row(1);
  P.bottomRows(3) = G.bottomRows(3);
  return P;
}

// Eq. 13-14: the 5-D condition v . p >= w becomes the wrench row [v1 v2 -w v3 v4 v5].
Vector6d wrenchRow(const Eigen::Matrix<double, 5, 1>& v, double w) {
  Vector6d row;
  row << v(0), v(1), -w, v(2), v(3), v(4);
  return row;
}

// The affine span of a contact's 5-D generator points (full for a surface contact).
struct AffineSpan {
  int dim = 0;
  Eigen::Matrix<double, 5, 1> centre;
  Eigen::MatrixXd basis;  // 5 x dim, orthonormal
};

// Lifts hull hyperplanes to unit wrench rows orthogonal to E, then keeps one row per facet.
// Facets are identified by the generators they touch: the simplices of one facet (CGAL, Qhull
// without merging) share that set. Returns false when a hyperplane cuts the generator set,
// i.e. the backend's answer is not a hull.
bool facetRows(const detail::Hyperplanes& planes, const AffineSpan& span, const MatrixX6d& E,
               const Eigen::Matrix<double, 6, Eigen::Dynamic>& G, bool refit, MatrixX6d& Z) {
  const Eigen::Index raw = planes.normals.cols(), count = G.cols();
  MatrixX6d rows(raw, 6);
  for (Eigen::Index f = 0; f < raw; ++f) {
    Eigen::Matrix<double, 5, 1> v;
    double w;
    if (span.dim == 5) {
      v = planes.normals.col(f);
      w = planes.offsets(f);
    } else {
      v = span.basis * planes.normals.col(f);
      w = planes.offsets(f) + v.dot(span.centre);
    }
    Vector6d row = wrenchRow(v, w);
    if (E.rows() > 0) row -= E.transpose() * (E * row);
    rows.row(f) = row.normalized().transpose();
  }

  // Row-major: the scan below walks each hyperplane's distances contiguously.
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> distances = rows * G;
  const Eigen::RowVectorXd genNorm = G.colwise().norm();
  const Eigen::Index words = (count + 63) / 64;
  std::vector<std::uint64_t> tight(static_cast<std::size_t>(raw * words), 0);  // one bit set per row
  std::vector<Eigen::Index> order;
  order.reserve(static_cast<std::size_t>(raw));
  for (Eigen::Index f = 0; f < raw; ++f) {
    std::uint64_t* bits = &tight[static_cast<std::size_t>(f * words)];
    int touching = 0;
    for (Eigen::Index k = 0; k < count; ++k) {
      const double d = distances(f, k), tol = kFacetMergeTolerance * genNorm(k);
      if (d < -1e3 * tol) return false;
      if (d <= tol) {
        bits[k / 64] |= std::uint64_t{1} << (k % 64);
        ++touching;
      }
    }
    if (touching >= span.dim) order.push_back(f);
  }
  const auto bitsOf = [&](Eigen::Index f) { return &tight[static_cast<std::size_t>(f * words)]; };
  const auto less = [&](Eigen::Index a, Eigen::Index b) {
    return std::lexicographical_compare(bitsOf(a), bitsOf(a) + words, bitsOf(b), bitsOf(b) + words);
  };
  const auto same = [&](Eigen::Index a, Eigen::Index b) { return std::equal(bitsOf(a), bitsOf(a) + words, bitsOf(b)); };
  std::sort(order.begin(), order.end(), less);
  order.erase(std::unique(order.begin(), order.end(), same), order.end());

  Z.resize(static_cast<Eigen::Index>(order.size()), 6);
  Eigen::Index kept = 0;
  for (const Eigen::Index f : order) {
    Vector6d row = rows.row(f).transpose();
    if (refit) {
      // Refit the row to all its touching generators (and E) so it does not depend on which
      // simplex of the facet it came from: the null vector of their Gram matrix.
      Matrix6d gram = E.transpose() * E;
      const std::uint64_t* bits = bitsOf(f);
      for (Eigen::Index k = 0; k < count; ++k)
        if (bits[k / 64] >> (k % 64) & 1U)
          gram.noalias() += G.col(k) * G.col(k).transpose() / (genNorm(k) * genNorm(k));
      Eigen::SelfAdjointEigenSolver<Matrix6d> eig(gram);
      if (eig.eigenvalues()(1) < 1e-12) continue;  // touches too little to be a facet
      const Vector6d fitted = eig.eigenvectors().col(0);
      row = fitted.dot(row) < 0 ? Vector6d(-fitted) : fitted;
    }
    Z.row(kept++) = row.transpose();
  }
  Z.conservativeResize(kept, 6);
  return true;
}

}  // namespace

namespace {
BalanceMatrix hullRows(const Contact& contact, const Eigen::Vector3d& point, HullBackend backend);
}  // namespace

BalanceMatrix balanceMatrix(const Contact& contact, HullBackend backend) {
  const MatrixX2d& v = contact.vertices();
  const Eigen::Vector3d centre(v.col(0).mean(), v.col(1).mean(), 0.0);
  double extent = kMinExtent;
  for (Eigen::Index i = 0; i < v.rows(); ++i)
    extent = std::max(extent, (v.row(i).transpose() - centre.head<2>()).norm());
  const Eigen::Vector3d d = contact.reference() - centre;
  if (d.norm() <= kFarReference * extent) return hullRows(contact, contact.reference(), backend);
  if (!(d.norm() <= kMaxReference * extent))
    detail::fail("the contact's reference point is " + detail::show(d.norm()) + " m from the contact's centre, over " +
                 detail::show(kMaxReference) + " times its extent (" + detail::show(extent) +
                 " m): too far for DBM rows in double precision");
  BalanceMatrix out = hullRows(contact, centre, backend);
  moveRows(out.Z, d);
  out.Z.rowwise().normalize();
  if (out.E.rows() > 0) {
    moveRows(out.E, d);
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(out.E.transpose());
    out.E = (qr.householderQ() * Eigen::MatrixXd::Identity(6, out.E.rows())).transpose();
  }
  out.reference = contact.reference();
  return out;
}

namespace {

BalanceMatrix hullRows(const Contact& contact, const Eigen::Vector3d& point, HullBackend backend) {
  const Eigen::Matrix<double, 6, Eigen::Dynamic> G = generatorsAbout(contact, point);
  const Eigen::MatrixXd P = fiveDimensionalPoints(G);

  // The generator points span a 5-D hull for a surface contact, less for a line or a point:
  // find their affine span, compute the hull inside it, and keep its orthogonal complement as
  // equality rows.
  AffineSpan span;
  span.centre = P.rowwise().mean();
  const Eigen::MatrixXd centred = P.colwise() - span.centre;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeFullU);
  const auto& sigma = svd.singularValues();
  const double rankTol = 1e-9 * std::max(1.0, sigma(0));
  while (span.dim < sigma.size() && sigma(span.dim) > rankTol) ++span.dim;
  if (span.dim < 2) throw std::runtime_error("contact wrench generators span fewer than 2 dimensions");
  span.basis = svd.matrixU().leftCols(span.dim);

  BalanceMatrix out;
  out.reference = point;
  out.E.resize(5 - span.dim, 6);
  for (int e = 0; e < 5 - span.dim; ++e) {
    const Eigen::Matrix<double, 5, 1> n = svd.matrixU().col(span.dim + e);
    out.E.row(e) = wrenchRow(n, n.dot(span.centre)).transpose();
  }
  if (out.E.rows() > 0) {  // orthonormal rows make |E w| a distance
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(out.E.transpose());
    out.E = (qr.householderQ() * Eigen::MatrixXd::Identity(6, out.E.rows())).transpose();
  }

  const Eigen::MatrixXd hullInput = span.dim == 5 ? P : Eigen::MatrixXd(span.basis.transpose() * centred);
  // CGAL's predicates are exact on the rounded points, so for a line or point contact (points
  // projected onto their affine span in floating point) it can return sliver facets whose
  // normal rounding decides, and such a hyperplane cuts the generators (about 5 % of random
  // line contacts with a low mu and a far reference point; found by tests/fuzz). The rows then
  // come from Qhull's merged run, which the same check guards.
  if (backend == HullBackend::Cgal && facetRows(detail::cgalHyperplanes(hullInput), span, out.E, G, true, out.Z))
    return out;
  // Qhull: the fast unmerged run first; if Qhull gives up on it or its answer fails the
  // check, the run with Qhull's own facet merging.
  bool ok = false;
  if (backend == HullBackend::Qhull) {
    try {
      ok = facetRows(detail::qhullHyperplanes(hullInput, false), span, out.E, G, false, out.Z);
    } catch (const std::runtime_error&) {
      ok = false;
    }
  }
  if (ok) return out;
  try {
    if (facetRows(detail::qhullHyperplanes(hullInput, true), span, out.E, G, false, out.Z)) return out;
  } catch (const std::runtime_error&) {
    // A topology error of the merged run (QH6271 on a sliver polygon, found by tests/fuzz): CGAL's
    // exact predicates have none; its rows pass the same check or the contact is refused below.
  }
  if (backend != HullBackend::Cgal && facetRows(detail::cgalHyperplanes(hullInput), span, out.E, G, true, out.Z))
    return out;
  throw std::runtime_error("neither Qhull nor CGAL gave hyperplanes that hold the contact's generators");
}

}  // namespace

bool BalanceMatrix::contains(const Vector6d& w, double tol) const {
  detail::requireFinite(w, "wrench");
  detail::requireFinite(tol, "tolerance");
  const double scale = tol * std::max(1.0, w.norm());
  if (Z.rows() > 0 && (Z * w).minCoeff() < -scale) return false;
  if (E.rows() > 0 && (E * w).cwiseAbs().maxCoeff() > scale) return false;
  return true;
}

double BalanceMatrix::margin(const Vector6d& w) const {
  detail::requireFinite(w, "wrench");
  return Z.rows() > 0 ? (Z * w).minCoeff() : 0.0;
}

}  // namespace dbm
