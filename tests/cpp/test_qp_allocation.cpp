// QPSolver::solve allocates no heap memory once the solver exists, on every path: cold and warm,
// definite and semi-definite (proximal iterations), and infeasible (least-violation phases).
// dbm::test::AllocationScope counts operator new and (outside sanitizer builds) malloc, which
// Eigen uses.
#include <catch2/catch.hpp>

#include <dbm/qp/solver.hpp>

#include "alloc_counter.hpp"
#include "test_qp_problem.hpp"

#include <cstddef>
#include <random>

using dbm::kInf;
using dbm::test::QPData;

namespace {

QPData controllerSizedProblem(std::mt19937& rng, int n, int ne, int m, int rankH, bool infeasible) {
  const auto randn = [&](int r, int c) { return dbm::test::randomNormal(rng, r, c); };
  QPData p(n);
  const Eigen::MatrixXd F = randn(n, rankH);
  p.H = F * F.transpose();
  p.g = randn(n, 1);
  const Eigen::VectorXd x0 = randn(n, 1);
  p.A = randn(ne, n);
  p.b = p.A * x0;
  p.C = randn(m, n);
  p.lower = p.C * x0 - Eigen::VectorXd::Constant(m, 0.5);
  p.upper = p.C * x0 + Eigen::VectorXd::Constant(m, 0.5);
  p.lb = x0.array() - 2.0;
  p.ub = x0.array() + 2.0;
  if (infeasible) {
    p.C.row(1) = p.C.row(0);
    p.lower(1) = p.upper(0) + 1.0;
    p.upper(1) = kInf;
  }
  return p;
}

}  // namespace

TEST_CASE("QPSolver::solve allocates no heap memory", "[qp][alloc]") {
  std::mt19937 rng(21);
  struct Case {
    const char* name;
    int rank;
    bool infeasible;
    dbm::QPStatus expected;
  };
  const Case cases[] = {{"definite", 40, false, dbm::QPStatus::Optimal},
                        {"semi-definite", 20, false, dbm::QPStatus::Optimal},
                        {"linear program", 0, false, dbm::QPStatus::Optimal},
                        {"infeasible (least violation)", 40, true, dbm::QPStatus::LeastViolation}};
  // 10 equalities are added to the factorisation of H; 20 (>= n / 3) are eliminated by a QR of
  // A' first, also when the problem uses fewer rows than the solver holds (16 of 20).
  struct Shape {
    int neCap, ne;
  };
  for (const Shape shape : {Shape{10, 10}, Shape{20, 20}, Shape{20, 16}})
    for (const Case& c : cases) {
      DYNAMIC_SECTION(c.name << ", " << shape.ne << " of " << shape.neCap << " equalities") {
        const QPData p = controllerSizedProblem(rng, 40, shape.ne, 120, c.rank, c.infeasible);
        QPData q = p;
        q.g.array() += 1e-3;
        QPData r = q;  // new matrices
        r.C.array() += 1e-3;
        r.A.array() += 1e-3;
        r.H.diagonal().array() += 1e-3;
        dbm::QPSolver solver(40, shape.neCap, 120);
        // The least-violation workspace is built at the first need unless reserved.
        solver.reserveLeastViolation();
        std::size_t allocations = 0;
        dbm::QPStatus cold, hot, warm, coldAgain;
        {
          dbm::test::AllocationScope scope;
          cold = solver.solve(p, dbm::QPChange::All).status;
          // Warm on the same matrices (hot: the factorisation is kept), then on changed ones,
          // then cold on the same ones (cached factorisation).
          hot = solver.solve(q, dbm::QPChange::G, dbm::QPStart::Warm).status;
          warm = solver.solve(r, dbm::QPChange::H | dbm::QPChange::A | dbm::QPChange::C, dbm::QPStart::Warm).status;
          coldAgain = solver.solve(r, dbm::QPChange::None).status;
          allocations = scope.count();
        }
        REQUIRE(cold == c.expected);
        REQUIRE(hot == c.expected);
        REQUIRE(warm == c.expected);
        REQUIRE(coldAgain == c.expected);
        CHECK(allocations == 0);
      }
    }
}

TEST_CASE("only the first infeasible solve of an unreserved solver allocates", "[qp][alloc]") {
  std::mt19937 rng(22);
  const QPData p = controllerSizedProblem(rng, 40, 10, 120, 40, true);
  dbm::QPSolver solver(40, 10, 120);
  std::size_t first = 0, later = 0;
  dbm::QPStatus a, b;
  {
    dbm::test::AllocationScope scope;
    a = solver.solve(p, dbm::QPChange::All).status;
    first = scope.count();
  }
  {
    dbm::test::AllocationScope scope;
    b = solver.solve(p, dbm::QPChange::All).status;
    later = scope.count();
  }
  REQUIRE(a == dbm::QPStatus::LeastViolation);
  REQUIRE(b == dbm::QPStatus::LeastViolation);
  if (dbm::test::mallocCounted()) CHECK(first > 0);  // the workspace, built lazily (Eigen mallocs)
  CHECK(later == 0);
}

TEST_CASE("the allocation counter sees the solver's and Eigen's allocations", "[qp][alloc]") {
  // Guards the test above against counting nothing.
  std::size_t construction = 0, eigenOnly = 0;
  {
    dbm::test::AllocationScope scope;
    dbm::QPSolver solver(10, 2, 20);
    construction = scope.count();
  }
  {
    dbm::test::AllocationScope scope;
    Eigen::MatrixXd m(50, 50);  // Eigen allocates with malloc, not operator new
    m.setZero();
    eigenOnly = scope.count();
  }
  CHECK(construction > 0);
  if (dbm::test::mallocCounted()) CHECK(eigenOnly > 0);
}

TEST_CASE("the range-space mode allocates no heap memory", "[qp][alloc]") {
  // A diagonal H of n = 160 >= 128 variables without equalities: definite (the dual method
  // alone), of rank n - 1 (proximal iterations), and with two contradictory rows (the
  // null-space fallback and least violation); cold, hot (new g), warm on a new H, cold again.
  std::mt19937 rng(23);
  std::normal_distribution<double> normal;
  const int n = 160, m = 30;
  for (const int variant : {0, 1, 2}) {
    DYNAMIC_SECTION("variant " << variant) {
      QPData p = dbm::QPProblem(n, 0, m);
      p.H.setZero();
      for (int i = 0; i < n; ++i) p.H(i, i) = 1.0 + 0.01 * i;
      if (variant == 1) p.H(7, 7) = 0.0;
      p.C = dbm::test::randomNormal(rng, normal, m, n);
      const Eigen::VectorXd x0 = dbm::test::randomNormal(rng, normal, n, 1);
      const Eigen::VectorXd cx = p.C * x0;
      p.lower = (cx.array() - 0.5).matrix();
      p.upper = (cx.array() + 0.5).matrix();
      if (variant == 2) {
        p.C.row(1) = p.C.row(0);
        p.lower(1) = p.upper(0) + 1.0;  // row 1 above where row 0 may go
        p.upper(1) = p.lower(1) + 1.0;
      }
      p.lb = (x0.array() - 1.0).matrix();
      p.ub = (x0.array() + 1.0).matrix();
      p.g = 5.0 * dbm::test::randomNormal(rng, normal, n, 1);
      QPData q = p;
      q.g.array() += 1e-2;
      QPData r = q;
      r.H.diagonal().array() *= 1.01;
      const dbm::QPStatus expected = variant == 2 ? dbm::QPStatus::LeastViolation : dbm::QPStatus::Optimal;
      dbm::QPSolver solver(n, 0, m);
      solver.reserveLeastViolation();
      std::size_t allocations = 0;
      dbm::QPStatus cold, hot, warm, coldAgain;
      {
        dbm::test::AllocationScope scope;
        cold = solver.solve(p, dbm::QPChange::All).status;
        hot = solver.solve(q, dbm::QPChange::G, dbm::QPStart::Warm).status;
        warm = solver.solve(r, dbm::QPChange::H, dbm::QPStart::Warm).status;
        coldAgain = solver.solve(r, dbm::QPChange::None).status;
        allocations = scope.count();
      }
      REQUIRE(cold == expected);
      REQUIRE(hot == expected);
      REQUIRE(warm == expected);
      REQUIRE(coldAgain == expected);
      CHECK(allocations == 0);
    }
  }
}
