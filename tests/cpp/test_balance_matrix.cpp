#include <catch2/catch.hpp>
#include <dbm/geometry/balance_matrix.hpp>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <random>

#include "random_contacts.hpp"

using namespace dbm;

namespace {

MatrixX2d rectangle(double length, double width) {
  MatrixX2d v(4, 2);
  v << length / 2, width / 2, -length / 2, width / 2, -length / 2, -width / 2, length / 2, -width / 2;
  return v;
}

// Largest distance from a row of A to its nearest row of B (rows are unit vectors).
double rowSetDistance(const MatrixX6d& A, const MatrixX6d& B) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    double best = 1e300;
    for (Eigen::Index j = 0; j < B.rows(); ++j) best = std::min(best, (A.row(i) - B.row(j)).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

TEST_CASE("rectangular foot rows match Table 1 with both backends", "[dbm]") {
  // Table 1, "Rectangular" columns: rows of the DBM for orientation A and B.
  const struct { int m, a, b; } table[] = {{4, 16, 32}, {6, 54, 50}, {8, 80, 132}, {10, 178, 186}, {12, 240, 328}};
  const MatrixX2d foot = rectangle(0.22, 0.10);
  for (const auto& row : table) {
    for (HullBackend backend : {HullBackend::Qhull, HullBackend::Cgal}) {
      if (backend == HullBackend::Cgal && row.m > 8) continue;  // the slow exact backend: m <= 8 here
      CAPTURE(row.m, toString(backend));
      CHECK(balanceMatrix(Contact::surface(foot, FrictionCone::typeA(0.5, row.m)), backend).Z.rows() == row.a);
      CHECK(balanceMatrix(Contact::surface(foot, FrictionCone::typeB(0.5, row.m)), backend).Z.rows() == row.b);
    }
  }
}

TEST_CASE("every row is a unit, distinct, supporting hyperplane of the generators", "[dbm]") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Contact c = test::randomSurface(rng);
    const BalanceMatrix d = balanceMatrix(c);
    const auto G = wrenchGenerators(c);
    REQUIRE(d.Z.rows() > 0);
    CHECK(d.E.rows() == 0);
    CHECK((d.Z.rowwise().norm().array() - 1.0).abs().maxCoeff() < 1e-12);
    const Eigen::MatrixXd D = d.Z * G;
    CHECK(D.minCoeff() > -1e-12);
    for (Eigen::Index r = 0; r < d.Z.rows(); ++r) {
      // A facet of the 6-D cone touches generators spanning 5 dimensions.
      Eigen::MatrixXd touching(6, 0);
      for (Eigen::Index k = 0; k < G.cols(); ++k)
        if (std::abs(D(r, k)) < 1e-9) {
          touching.conservativeResize(6, touching.cols() + 1);
          touching.col(touching.cols() - 1) = G.col(k);
        }
      CHECK(Eigen::FullPivLU<Eigen::MatrixXd>(touching).rank() == 5);
      for (Eigen::Index s = r + 1; s < d.Z.rows(); ++s) CHECK((d.Z.row(r) - d.Z.row(s)).norm() > 1e-6);
    }
  }
}

TEST_CASE("Qhull and CGAL give the same rows on random contacts", "[dbm][backends]") {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 25; ++trial) {
    const Contact c = test::randomSurface(rng, 3, 7);
    const BalanceMatrix q = balanceMatrix(c, HullBackend::Qhull), g = balanceMatrix(c, HullBackend::Cgal);
    CAPTURE(trial, c.vertices().rows(), c.cone().faces());
    REQUIRE(q.Z.rows() == g.Z.rows());
    CHECK(rowSetDistance(q.Z, g.Z) < 1e-9);
    CHECK(rowSetDistance(g.Z, q.Z) < 1e-9);
  }
  // Symmetric feet: many coplanar simplices that rounding makes nearly (not exactly) coplanar.
  for (int m : {4, 8}) {
    const Contact c = Contact::surface(rectangle(0.22, 0.1), FrictionCone::typeB(0.8, m));
    const BalanceMatrix q = balanceMatrix(c, HullBackend::Qhull), g = balanceMatrix(c, HullBackend::Cgal);
    REQUIRE(q.Z.rows() == g.Z.rows());
    CHECK(rowSetDistance(q.Z, g.Z) < 1e-9);
  }
}

TEST_CASE("line and point contacts carry the equality rows of their span", "[dbm]") {
  const FrictionCone cone = FrictionCone::typeA(0.6, 6);
  SECTION("a line contact: no moment about the line") {
    const Contact line = Contact::line({0.1, 0.05}, {0.1, -0.05}, cone);
    for (HullBackend backend : {HullBackend::Qhull, HullBackend::Cgal}) {
      const BalanceMatrix d = balanceMatrix(line, backend);
      REQUIRE(d.E.rows() == 1);
      // Forces at (0.1, y, 0) give My = -0.1 Fz whatever their split along the line.
      Vector6d expected;
      expected << 0, 0, 0.1, 0, 1, 0;  // 0.1 Fz + My = 0
      CHECK(std::abs(std::abs(d.E.row(0).dot(expected.normalized())) - 1.0) < 1e-12);
      CHECK(d.contains((Vector6d() << 0, 0, 1, 0, -0.1, 0).finished()));
      CHECK_FALSE(d.contains((Vector6d() << 0, 0, 1, 0, -0.09, 0).finished()));
    }
    CHECK(balanceMatrix(line, HullBackend::Qhull).Z.rows() == balanceMatrix(line, HullBackend::Cgal).Z.rows());
  }
  SECTION("a point contact: the friction pyramid and no moment") {
    const Contact point = Contact::point(cone, {0.02, -0.03});
    const BalanceMatrix d = balanceMatrix(point);
    CHECK(d.Z.rows() == 6);
    CHECK(d.E.rows() == 3);
    CHECK((d.E * d.E.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    // A force in the pyramid applied at the point passes; the same force with a stray moment does not.
    const Eigen::Vector3d f = cone.spanForm() * Eigen::VectorXd::Constant(6, 0.3);
    const Eigen::Vector3d r(0.02, -0.03, 0.0);
    Vector6d w;
    w << f, r.cross(f);
    CHECK(d.contains(w));
    w(5) += 0.01;
    CHECK_FALSE(d.contains(w));
  }
  SECTION("a partial contact is the contact of its vertices") {
    const Contact foot = Contact::surface(rectangle(0.22, 0.1), cone);
    // Corners run counter-clockwise from the lowest-x, lowest-y one: (-x,-y), (x,-y), (x,y), (-x,y).
    REQUIRE(foot.vertices()(1, 0) > 0);
    REQUIRE(foot.vertices()(2, 0) > 0);
    const Contact front = foot.partial({1, 2});
    CHECK(front.kind() == ContactKind::Line);
    const Contact corner = foot.partial({2});
    CHECK(corner.kind() == ContactKind::Point);
    const Contact three = foot.partial({0, 1, 2});
    CHECK(three.kind() == ContactKind::Surface);
    // The front edge holds less than the whole foot: a CoP at the heel passes the full DBM only.
    const Vector6d heelLoad = (Vector6d() << 0, 0, 1, 0, 0.1, 0).finished();  // CoP at x = -0.1
    CHECK(balanceMatrix(foot).contains(heelLoad));
    CHECK_FALSE(balanceMatrix(front).contains(heelLoad));
    // A CoP at (-0.1, 0.04) lies in the foot but outside the triangle of corners 0, 1, 2.
    const Vector6d upperLeft = (Vector6d() << 0, 0, 1, 0.04, 0.1, 0).finished();
    CHECK(balanceMatrix(foot).contains(upperLeft));
    CHECK_FALSE(balanceMatrix(three).contains(upperLeft));
  }
}

TEST_CASE("contains rejects non-finite wrenches", "[dbm][bad-input]") {
  const BalanceMatrix d = balanceMatrix(Contact::surface(rectangle(0.2, 0.1), FrictionCone::typeA(0.5, 4)));
  Vector6d w = Vector6d::Zero();
  w(2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(d.contains(w), std::invalid_argument);
  CHECK_THROWS_AS(parseHullBackend("cdd"), std::invalid_argument);
  CHECK_THROWS_WITH(parseHullBackend("cdd"), Catch::Contains("cdd"));
}
