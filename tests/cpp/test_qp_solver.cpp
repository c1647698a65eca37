// QPSolver behaviour: statuses, least-violation answers, warm starts, multipliers, bad input.
#include <catch2/catch.hpp>

#include <dbm/qp/solver.hpp>

#include <Eigen/LU>

#include "test_qp_problem.hpp"

#include <random>
#include <stdexcept>

using dbm::ActiveBound;
using dbm::kInf;
using dbm::QPChange;
using dbm::QPStatus;
using dbm::test::QPData;
using dbm::test::randomProblem;
using dbm::test::run;

TEST_CASE("linear program: optimal vertex, and unbounded when a direction is free", "[qp]") {
  QPData p(2);
  p.g = Eigen::Vector2d(-1, -1);
  p.C.resize(2, 2);
  p.C << 1, 2, 3, 1;
  p.lower = Eigen::VectorXd::Constant(2, -kInf);
  p.upper = Eigen::Vector2d(4, 6);
  p.lb = Eigen::VectorXd::Zero(2);
  p.ub = Eigen::VectorXd::Constant(2, kInf);
  dbm::QPSolver s(2, 0, 2);
  const auto& r = run(s, p);
  REQUIRE(r.status == QPStatus::Optimal);
  CHECK(r.x.isApprox(Eigen::Vector2d(1.6, 1.2), 1e-9));
  CHECK(r.objective == Approx(-2.8).epsilon(1e-12));

  p.C(0, 1) = -2;  // x1 - 2 x2 <= 4 no longer bounds x2
  p.upper(1) = kInf;
  REQUIRE(run(s, p).status == QPStatus::Unbounded);
}

TEST_CASE("infeasible inequalities: the least-violation point", "[qp]") {
  // x1 >= 1 and x1 <= 0 (plus a free x2): the squared violation is least at x1 = 1/2.
  QPData p(2);
  p.H.setIdentity();
  p.C.resize(3, 2);
  p.C << 1, 0, 1, 0, 0, 1;
  p.lower = Eigen::Vector3d(1, -kInf, -kInf);
  p.upper = Eigen::Vector3d(kInf, 0, 5);
  dbm::QPSolver s(2, 0, 3);
  const auto& r = run(s, p);
  REQUIRE(r.status == QPStatus::LeastViolation);
  CHECK(r.x(0) == Approx(0.5).margin(1e-7));
  CHECK(r.x(1) == Approx(0.0).margin(1e-7));
  CHECK(r.violation == Approx(0.5).margin(1e-7));

  SECTION("without the least-violation phase only the verdict is given") {
    dbm::QPSettings settings;
    settings.least_violation = false;
    dbm::QPSolver plain(2, 0, 3, settings);
    REQUIRE(run(plain, p).status == QPStatus::Infeasible);
  }
  SECTION("inconsistent equalities are infeasible whatever the inequalities") {
    QPData q(2);
    q.H.setIdentity();
    q.A.resize(2, 2);
    q.A << 1, 1, 2, 2;
    q.b = Eigen::Vector2d(1, 3);
    dbm::QPSolver e(2, 2, 0);
    REQUIRE(run(e, q).status == QPStatus::Infeasible);
  }
}

TEST_CASE("dependent but consistent equalities are fine", "[qp]") {
  QPData p(3);
  p.H.setIdentity();
  p.A.resize(3, 3);
  p.A << 1, 1, 0, 2, 2, 0, 0, 0, 1;
  p.b = Eigen::Vector3d(2, 4, 1);
  dbm::QPSolver s(3, 3, 0);
  const auto& r = run(s, p);
  REQUIRE(r.status == QPStatus::Optimal);
  CHECK(r.x.isApprox(Eigen::Vector3d(1, 1, 1), 1e-9));
}

TEST_CASE("iteration cap and time limit report the last iterate", "[qp]") {
  std::mt19937 rng(3);
  const QPData p = randomProblem(rng, 30, 5, 120, 30);
  dbm::QPSettings settings;
  settings.max_iterations = 1;
  dbm::QPSolver capped(30, 5, 120, settings);
  const auto& r = run(capped, p);
  REQUIRE(r.status == QPStatus::MaxIterations);
  REQUIRE(r.x.size() == 30);
  settings = dbm::QPSettings();
  settings.time_limit = 1e-12;
  dbm::QPSolver timed(30, 5, 120, settings);
  REQUIRE(run(timed, p).status == QPStatus::TimeLimit);
}

TEST_CASE("multipliers satisfy the KKT conditions", "[qp]") {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const QPData p = randomProblem(rng, 12, 3, 30, 12);
    dbm::QPSolver s(12, 3, 30);
    const auto& r = run(s, p);
    REQUIRE(r.status == QPStatus::Optimal);
    const Eigen::VectorXd stationarity = p.H * r.x + p.g + p.A.transpose() * r.y + p.C.transpose() * r.z + r.z_box;
    CHECK(stationarity.lpNorm<Eigen::Infinity>() <= 1e-8);
    for (int i = 0; i < 30; ++i) {
      if (r.active_set(i) == toInt(ActiveBound::AtLower)) CHECK(r.z(i) <= 1e-12);
      if (r.active_set(i) == toInt(ActiveBound::AtUpper)) CHECK(r.z(i) >= -1e-12);
      if (r.active_set(i) == toInt(ActiveBound::Inactive)) CHECK(r.z(i) == 0.0);
    }
  }
}

TEST_CASE("warm starts give the cold-start answer in fewer iterations", "[qp]") {
  std::mt19937 rng(9);
  std::normal_distribution<double> normal;
  int warmIterations = 0, coldIterations = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const int rank = trial % 2 ? 40 : 25;  // definite, then semi-definite
    QPData p = randomProblem(rng, 40, 8, 150, rank);
    dbm::QPSolver s(40, 8, 150);
    REQUIRE(run(s, p).status == QPStatus::Optimal);
    for (int i = 0; i < 40; ++i) p.g(i) += 1e-3 * normal(rng);
    for (int i = 0; i < 150; ++i) p.upper(i) += 1e-3 * normal(rng);
    const dbm::QPResult warm = run(s, p, dbm::QPStart::Warm, QPChange::G | QPChange::Bounds);
    dbm::QPSolver fresh(40, 8, 150);
    const dbm::QPResult& cold = run(fresh, p);
    REQUIRE(warm.status == cold.status);
    CHECK(warm.objective == Approx(cold.objective).epsilon(1e-8).margin(1e-8));
    if (rank == 40) CHECK((warm.x - cold.x).lpNorm<Eigen::Infinity>() <= 1e-7);
    warmIterations += warm.iterations;
    coldIterations += cold.iterations;
  }
  CHECK(warmIterations * 3 < coldIterations);
}

// The same problem with its equalities written as rows of C with lower = upper, which the
// solver treats as inequalities (no elimination, no equality factorisation): an independent path.
QPData equalitiesAsRows(const QPData& p) {
  QPData q = p;
  const int ne = static_cast<int>(p.A.rows()), m = static_cast<int>(p.C.rows());
  q.A.resize(0, p.n());
  q.b.resize(0);
  q.C.resize(ne + m, p.n());
  q.C << p.A, p.C;
  q.lower.resize(ne + m);
  q.lower << p.b, p.lower;
  q.upper.resize(ne + m);
  q.upper << p.b, p.upper;
  return q;
}

TEST_CASE("eliminated equalities give the answer of equalities written as two-sided rows", "[qp]") {
  // With n_eq >= n / 3 the solver eliminates A x = b by a QR of A' and works in its null space
  // (C Z formed for a cold solve, Z' c computed per added row for a warm one). The reference
  // holds the same equalities as rows of C with lower = upper. Objectives, points and the KKT
  // conditions (with the equalities' multipliers recovered from the QR) must agree, cold, warm
  // and on repeated matrices.
  std::mt19937 rng(17);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 30, ne = 10 + trial % 18, m = 90;
    const int rank = trial % 3 == 0 ? 20 : n;  // some semi-definite (proximal iterations)
    QPData p = randomProblem(rng, n, ne, m, rank);
    const QPData q = equalitiesAsRows(p);
    dbm::QPSolver eliminating(n, ne, m), rows(n, 0, ne + m);
    const dbm::QPResult a = run(eliminating, p);
    const dbm::QPResult& ref = run(rows, q);
    REQUIRE(a.status == QPStatus::Optimal);
    REQUIRE(ref.status == QPStatus::Optimal);
    CHECK(a.objective == Approx(ref.objective).epsilon(1e-8).margin(1e-8));
    if (rank == n) CHECK((a.x - ref.x).lpNorm<Eigen::Infinity>() <= 1e-7);
    CHECK((p.A * a.x - p.b).lpNorm<Eigen::Infinity>() <= 1e-9 * (1 + p.b.lpNorm<Eigen::Infinity>()));
    const Eigen::VectorXd stationarity = p.H * a.x + p.g + p.A.transpose() * a.y + p.C.transpose() * a.z + a.z_box;
    CHECK(stationarity.lpNorm<Eigen::Infinity>() <= 1e-6 * (1 + a.y.lpNorm<Eigen::Infinity>()));
    if (rank == n) {
      // The equality rows' multipliers of the reference are the equalities' multipliers.
      CHECK((a.y - ref.z.head(ne)).lpNorm<Eigen::Infinity>() <= 1e-6 * (1 + a.y.lpNorm<Eigen::Infinity>()));
    }
    // Same H, A, C with new g, b and bounds: cold again (the cached factorisation) and warm.
    for (int i = 0; i < n; ++i) p.g(i) += 1e-2 * normal(rng);
    for (int i = 0; i < m; ++i) p.lower(i) -= 1e-2 * std::abs(normal(rng));
    const Eigen::VectorXd shift = 1e-2 * dbm::test::randomNormal(rng, n, 1);
    p.b += p.A * shift;
    p.lb += shift;
    p.ub += shift;
    dbm::QPSolver fresh(n, 0, ne + m);
    const dbm::QPResult& ref2 = run(fresh, equalitiesAsRows(p));
    const dbm::QPResult again = run(eliminating, p, dbm::QPStart::Cold, QPChange::G | QPChange::B | QPChange::Bounds);
    REQUIRE(again.status == QPStatus::Optimal);
    CHECK(again.objective == Approx(ref2.objective).epsilon(1e-8).margin(1e-8));
    const dbm::QPResult warm = run(eliminating, p, dbm::QPStart::Warm, QPChange::None);
    REQUIRE(warm.status == QPStatus::Optimal);
    CHECK(warm.objective == Approx(ref2.objective).epsilon(1e-8).margin(1e-8));
    // New matrices, warm (the active set re-added in the new null space).
    p.C += 1e-3 * dbm::test::randomNormal(rng, m, n);
    p.A += 1e-3 * dbm::test::randomNormal(rng, ne, n);
    dbm::QPSolver fresh3(n, 0, ne + m);
    const dbm::QPResult& ref3 = run(fresh3, equalitiesAsRows(p));
    const dbm::QPResult warmNew = run(eliminating, p, dbm::QPStart::Warm, QPChange::A | QPChange::C);
    REQUIRE(ref3.status == warmNew.status);
    if (ref3.status == QPStatus::Optimal) CHECK(warmNew.objective == Approx(ref3.objective).epsilon(1e-8).margin(1e-8));
  }
}

TEST_CASE("eliminated equalities: dependent, inconsistent and fully determining", "[qp]") {
  std::mt19937 rng(5);
  const int n = 12, m = 20;
  QPData p = randomProblem(rng, n, 6, m, n);
  SECTION("a dependent but consistent row changes nothing") {
    QPData d = p;
    d.A.conservativeResize(7, n);
    d.b.conservativeResize(7);
    d.A.row(6) = 2.0 * d.A.row(0) - d.A.row(3);
    d.b(6) = 2.0 * d.b(0) - d.b(3);
    dbm::QPSolver s(n, 6, m), t(n, 7, m);
    const dbm::QPResult a = run(s, p);
    const dbm::QPResult& b = run(t, d);
    REQUIRE(a.status == QPStatus::Optimal);
    REQUIRE(b.status == QPStatus::Optimal);
    CHECK(b.objective == Approx(a.objective).epsilon(1e-10));
    const Eigen::VectorXd stationarity = d.H * b.x + d.g + d.A.transpose() * b.y + d.C.transpose() * b.z + b.z_box;
    CHECK(stationarity.lpNorm<Eigen::Infinity>() <= 1e-8);
    SECTION("and an inconsistent one makes the problem infeasible") {
      d.b(6) += 1e-3;
      dbm::QPSettings settings;
      settings.least_violation = false;
      dbm::QPSolver u(n, 7, m, settings);
      CHECK(run(u, d).status == QPStatus::Infeasible);
    }
  }
  SECTION("n independent equalities fix x") {
    QPData f = randomProblem(rng, n, n, m, n);
    f.lower.setConstant(-kInf);
    f.upper.setConstant(kInf);
    f.lb.setConstant(-kInf);
    f.ub.setConstant(kInf);
    dbm::QPSolver s(n, n, m);
    const dbm::QPResult& r = run(s, f);
    REQUIRE(r.status == QPStatus::Optimal);
    const Eigen::VectorXd expected = f.A.partialPivLu().solve(f.b);
    CHECK((r.x - expected).lpNorm<Eigen::Infinity>() <= 1e-9 * (1 + expected.lpNorm<Eigen::Infinity>()));
    // Stationarity with y alone: A' y = -(H x + g).
    const Eigen::VectorXd stationarity = f.H * r.x + f.g + f.A.transpose() * r.y;
    CHECK(stationarity.lpNorm<Eigen::Infinity>() <= 1e-7 * (1 + r.y.lpNorm<Eigen::Infinity>()));
    // A violated bound then cannot be met.
    f.ub = expected.array() + 1.0;
    f.ub(0) = expected(0) - 0.1;
    dbm::QPSettings settings;
    settings.least_violation = false;
    dbm::QPSolver t(n, n, m, settings);
    CHECK(run(t, f).status == QPStatus::Infeasible);
  }
  SECTION("a badly conditioned variable reduction falls back to the QR of A'") {
    // U1 unit upper triangular with -1 above the diagonal, so U1^-1 1 = (2^6, ..., 2, 1): too
    // large an entry for the reduced basis (EqualityBasis::kMaxReducedEntry), hence the QR.
    const int r = 7;
    QPData u = randomProblem(rng, r + 1, r, m, r + 1);
    u.A.setZero();
    for (int k = 0; k < r; ++k) {
      u.A(k, k) = 1.0;
      for (int j = k + 1; j < r; ++j) u.A(k, j) = -1.0;
      u.A(k, r) = 1.0;
    }
    const Eigen::VectorXd x0 = (u.lb + u.ub) / 2;
    u.b = u.A * x0;
    dbm::QPSolver s(r + 1, r, m), ref(r + 1, 0, r + m);
    const dbm::QPResult a = run(s, u);
    const dbm::QPResult& b = run(ref, equalitiesAsRows(u));
    REQUIRE(a.status == QPStatus::Optimal);
    REQUIRE(b.status == QPStatus::Optimal);
    CHECK(a.objective == Approx(b.objective).epsilon(1e-9));
    CHECK((a.x - b.x).lpNorm<Eigen::Infinity>() <= 1e-8);
    const Eigen::VectorXd stationarity = u.H * a.x + u.g + u.A.transpose() * a.y + u.C.transpose() * a.z + a.z_box;
    CHECK(stationarity.lpNorm<Eigen::Infinity>() <= 1e-8 * (1 + a.y.lpNorm<Eigen::Infinity>()));
    const dbm::QPResult& warm = run(s, u, dbm::QPStart::Warm, QPChange::None);
    CHECK(warm.objective == Approx(b.objective).epsilon(1e-9));
  }
  SECTION("H indefinite off the null space of A is still a convex problem there") {
    // x = (x1, x2) with x2 = 0 fixed: minimise x1^2 - x2^2 - x1, optimum x1 = 1/2.
    QPData c(2);
    c.H << 2, 0, 0, -2;
    c.g << -1, 0;
    c.A.resize(1, 2);
    c.A << 0, 1;
    c.b = Eigen::VectorXd::Zero(1);
    dbm::QPSolver s(2, 1, 0);
    const dbm::QPResult& r = run(s, c);
    REQUIRE(r.status == QPStatus::Optimal);
    CHECK(r.x(0) == Approx(0.5).epsilon(1e-12));
    CHECK(r.x(1) == Approx(0.0).margin(1e-14));
  }
}

TEST_CASE("a problem may use fewer rows than the workspace holds", "[qp]") {
  std::mt19937 rng(13);
  const QPData p = randomProblem(rng, 10, 2, 15, 10);
  dbm::QPSolver big(10, 6, 40), exact(10, 2, 15);
  const auto& a = run(big, p);
  const auto& b = run(exact, p);
  REQUIRE(a.status == QPStatus::Optimal);
  CHECK(a.objective == Approx(b.objective).epsilon(1e-12));
}

TEST_CASE("a warm start from a point seeds the constraints active there", "[qp]") {
  std::mt19937 rng(17);
  const QPData p = randomProblem(rng, 20, 4, 60, 20);
  dbm::QPSolver s(20, 4, 60);
  const dbm::QPResult cold = run(s, p);
  dbm::QPSolver t(20, 4, 60);
  t.setInitialPoint(cold.x, p);
  const auto& warm = run(t, p, dbm::QPStart::Warm);
  REQUIRE(warm.status == QPStatus::Optimal);
  CHECK(warm.objective == Approx(cold.objective).epsilon(1e-10));
  CHECK(warm.iterations <= 1);
}

TEST_CASE("bad input throws std::invalid_argument naming the value", "[qp]") {
  QPData p(2);
  p.H.setIdentity();
  p.C.resize(1, 2);
  p.C << 1, 1;
  p.lower = Eigen::VectorXd::Constant(1, 0.0);
  p.upper = Eigen::VectorXd::Constant(1, 1.0);
  dbm::QPSolver s(2, 1, 1);
  auto expectThrow = [&](const QPData& q, const char* needle) {
    REQUIRE_THROWS_WITH(run(s, q), Catch::Contains(needle));
    REQUIRE_THROWS_AS(run(s, q), std::invalid_argument);
  };
  REQUIRE(run(s, p).status == QPStatus::Optimal);
  QPData q = p;
  q.H = Eigen::MatrixXd::Identity(3, 3);
  expectThrow(q, "H must be 2 x 2");
  q = p;
  q.g(1) = std::nan("");
  expectThrow(q, "g must be finite");
  q = p;
  q.lower(0) = 2;
  expectThrow(q, "lower[0] = 2 exceeds upper[0] = 1");
  q = p;
  q.upper(0) = std::nan("");
  expectThrow(q, "upper[0] is NaN");
  q = p;
  q.H(0, 1) = 0.5;
  expectThrow(q, "H must be symmetric");
  q = p;
  q.H(1, 1) = -1;
  expectThrow(q, "positive semi-definite");
  q = p;
  q.A = Eigen::MatrixXd::Ones(2, 2);
  q.b = Eigen::VectorXd::Ones(2);
  expectThrow(q, "more than n_eq = 1");
  q = p;
  q.A = Eigen::MatrixXd::Ones(1, 2);
  q.b = Eigen::VectorXd::Ones(2);
  expectThrow(q, "b must have as many entries");
  q = p;
  q.lb = Eigen::VectorXd::Constant(2, 1.0);
  q.ub = Eigen::VectorXd::Constant(2, 0.0);
  expectThrow(q, "lb[0] = 1 exceeds ub[0] = 0");
  q = p;
  q.H(1, 0) = q.H(0, 1) = std::nan("");
  expectThrow(q, "H must be finite");
  q = p;
  q.C(0, 1) = kInf;
  expectThrow(q, "C must be finite");
  q = p;
  q.A = Eigen::MatrixXd::Ones(1, 2);
  q.A(0, 0) = -kInf;
  q.b = Eigen::VectorXd::Ones(1);
  expectThrow(q, "A must be finite");
  REQUIRE_THROWS_AS(dbm::QPSolver(0, 0, 0), std::invalid_argument);
  REQUIRE_THROWS_WITH(dbm::QPSolver(3, -1, 0), Catch::Contains("n_eq must be >= 0"));
}

TEST_CASE("a rejected call leaves nothing behind: the next calls are checked and solved afresh", "[qp]") {
  // The solver skips checks and keeps factorisations for matrices equal to the last accepted
  // ones; a call that throws half-way (a bad matrix, or a bad vector after good new matrices)
  // must not leave a copy that a later call mistakes for checked or factorised data.
  std::mt19937 rng(7);
  const QPData p = randomProblem(rng, 6, 2, 8, 6);
  QPData other = randomProblem(rng, 6, 2, 8, 6);
  dbm::QPSolver reference(6, 2, 8), s(6, 2, 8);
  const double objP = run(reference, p).objective, objOther = run(reference, other).objective;
  REQUIRE(run(s, p).status == QPStatus::Optimal);

  QPData bad = other;  // new matrices, then a bad vector: rejected after the matrices were read
  bad.lower(3) = bad.upper(3) + 1.0;
  REQUIRE_THROWS_AS(run(s, bad, dbm::QPStart::Warm), std::invalid_argument);
  const dbm::QPResult& r1 = run(s, other, dbm::QPStart::Warm);
  REQUIRE(r1.status == QPStatus::Optimal);
  REQUIRE(r1.objective == Approx(objOther).epsilon(1e-10));

  bad = p;  // a bad H after a good one: rejected again on every call, never cached
  bad.H(2, 3) += 1.0;
  REQUIRE_THROWS_WITH(run(s, bad), Catch::Contains("H must be symmetric"));
  REQUIRE_THROWS_WITH(run(s, bad, dbm::QPStart::Warm), Catch::Contains("H must be symmetric"));
  bad = p;
  bad.C(5, 0) = std::nan("");
  REQUIRE_THROWS_WITH(run(s, bad, dbm::QPStart::Warm), Catch::Contains("C must be finite"));
  REQUIRE_THROWS_WITH(run(s, bad, dbm::QPStart::Warm), Catch::Contains("C must be finite"));
  const dbm::QPResult& r2 = run(s, p, dbm::QPStart::Warm);
  REQUIRE(r2.status == QPStatus::Optimal);
  REQUIRE(r2.objective == Approx(objP).epsilon(1e-10));
  REQUIRE(r2.violation <= 1e-9);
}
