#include <catch2/catch.hpp>
#include <dbm/geometry/friction_cone.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "nnls.hpp"

using dbm::FrictionCone;

TEST_CASE("pyramid fractions follow their closed forms and Table 1", "[cone]") {
  // Table 1 of the paper: % volume and % max force, as printed (one decimal).
  const struct {
    int m;
    double volume, force;
  } table[] = {{4, 63.7, 70.7}, {6, 82.7, 86.6}, {8, 90.0, 92.4}, {10, 93.6, 95.1}, {12, 95.5, 96.6}};
  for (const auto& row : table) {
    const FrictionCone cone = FrictionCone::typeA(0.9, row.m);
    // m = 10: the closed form gives 93.55 %, which the paper prints as 93.6.
    CHECK(std::round(1000.0 * cone.volumeFraction()) / 10.0 == Approx(row.volume).margin(row.m == 10 ? 0.11 : 0.051));
    CHECK(std::round(1000.0 * cone.forceFraction()) / 10.0 == Approx(row.force).margin(0.051));
  }
  // The volume ratio is the area ratio of the cross-sections: an inscribed m-gon in a circle.
  const FrictionCone cone(0.7, 5, 0.3);
  const double m = 5, pi = std::acos(-1.0);
  CHECK(cone.volumeFraction() == Approx(0.5 * m * std::sin(2 * pi / m) / pi).epsilon(1e-14));
}

TEST_CASE("orientation A and B put the edges where eq. 6 says", "[cone]") {
  const double pi = std::acos(-1.0);
  const FrictionCone a = FrictionCone::typeA(0.5, 4), b = FrictionCone::typeB(0.5, 4);
  for (int k = 1; k <= 4; ++k) {
    const double angleA = 2 * pi * (k - 0.5) / 4, angleB = 2 * pi * (k - 1) / 4;
    CHECK(a.edge(k - 1).isApprox(Eigen::Vector3d(0.5 * std::cos(angleA), 0.5 * std::sin(angleA), 1.0), 1e-14));
    CHECK(b.edge(k - 1).isApprox(Eigen::Vector3d(0.5 * std::cos(angleB), 0.5 * std::sin(angleB), 1.0), 1e-14));
  }
}

TEST_CASE("face form and span form describe the same pyramid", "[cone]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int m = 3; m <= 12; ++m) {
    const FrictionCone cone(0.6, m, 0.1 * m);
    const auto U = cone.spanForm();
    const auto S = cone.faceForm();
    // Every edge lies on exactly two faces and inside all others.
    const Eigen::MatrixXd SU = S * U;
    CHECK(SU.minCoeff() > -1e-14);
    for (int k = 0; k < m; ++k) CHECK((SU.col(k).array().abs() < 1e-14).count() == 2);
    // Random forces: S F >= 0 exactly when F is a non-negative combination of edges.
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d F(u(rng), u(rng), u(rng) + 0.3);
      const bool insideByFaces = (S * F).minCoeff() >= -1e-12;
      const Eigen::VectorXd alpha = dbm::test::nnls(U, F);
      const bool insideBySpan = (U * alpha - F).norm() <= 1e-9;
      if (std::abs((S * F).minCoeff()) > 1e-6) CHECK(insideByFaces == insideBySpan);
    }
  }
}

TEST_CASE("friction cones reject bad parameters", "[cone][bad-input]") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(FrictionCone(0.0, 4, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(FrictionCone(-0.5, 4, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(FrictionCone(nan, 4, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(FrictionCone(inf, 4, 0.0), std::invalid_argument);
  CHECK_THROWS_WITH(FrictionCone(5e153, 3, 0.0), Catch::Matchers::Contains("mu must be in [0.0001, 10000]"));
  CHECK_THROWS_WITH(FrictionCone(1e-10, 3, 0.0), Catch::Matchers::Contains("mu must be in [0.0001, 10000]"));
  CHECK_NOTHROW(FrictionCone(1e4, 4, 0.0));
  CHECK_NOTHROW(FrictionCone(1e-4, 4, 0.0));
  CHECK_THROWS_AS(FrictionCone(0.5, 2, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(FrictionCone(0.5, -7, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(FrictionCone(0.5, 1000000, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(FrictionCone(0.5, 4, nan), std::invalid_argument);
  CHECK_THROWS_WITH(FrictionCone(-0.5, 4, 0.0), Catch::Contains("-0.5"));
  CHECK_THROWS_AS(FrictionCone::typeA(0.5, 4).edge(4), std::invalid_argument);
}
