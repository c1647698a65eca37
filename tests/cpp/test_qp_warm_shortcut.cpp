// The warm-set shortcut (src/qp/warm_set_shortcut.hpp): a warm start on changed matrices first
// takes its active set as the optimal one and verifies it. Its answers must be those of a cold
// solve by the dual method (an independent path), it must fire where the active set holds (no
// iterations), and whatever answers (its repair or the dual method) must be right when its
// certificate does not hold: a wrong active set, an H that is not positive definite, dependent
// rows. Its repair steps are tested on their own in test_qp_warm_repair.cpp.
#include <catch2/catch.hpp>

#include <dbm/qp/solver.hpp>

#include "alloc_counter.hpp"
#include "test_qp_problem.hpp"
#include "test_qp_warm_helpers.hpp"

#include <random>

using dbm::ActiveBound;
using dbm::QPChange;
using dbm::QPStart;
using dbm::QPStatus;
using dbm::test::QPData;

namespace {
using dbm::test::definiteProblem;
using dbm::test::nudge;
using dbm::test::requireSameAnswer;
using dbm::test::run;
}  // namespace

TEST_CASE("warm starts on changed matrices: the shortcut fires where the active set holds", "[qp]") {
  struct Size {
    int n, ne, m;
    double drift;
  };
  // Small drifts keep the active set over most ticks; the larger one changes it on many.
  for (const Size size : {Size{20, 4, 30, 1e-4}, Size{33, 6, 40, 1e-3}, Size{30, 10, 80, 1e-2}}) {
    DYNAMIC_SECTION("n = " << size.n << ", drift " << size.drift) {
      std::mt19937 rng(17 + size.n);
      QPData p = definiteProblem(rng, size.n, size.ne, size.m);
      dbm::QPSolver warm(size.n, size.ne, size.m), cold(size.n, size.ne, size.m);
      REQUIRE(run(warm, p).status == QPStatus::Optimal);
      int shortcuts = 0, changed = 0;
      for (int tick = 0; tick < 60; ++tick) {
        nudge(rng, p, size.drift);
        const dbm::QPResult w = run(warm, p, QPStart::Warm);
        const dbm::QPResult& c = run(cold, p);
        requireSameAnswer(w, c, p);
        if (w.iterations == 0)
          ++shortcuts;
        else
          ++changed;
      }
      INFO("shortcuts " << shortcuts << ", ticks with iterations " << changed);
      if (size.drift < 1e-2) {
        CHECK(shortcuts >= 20);
      } else {
        CHECK(changed >= 10);  // the fallback, after the shortcut was tried or skipped
      }
    }
  }
}

TEST_CASE("the shortcut steps aside when its certificate fails", "[qp]") {
  std::mt19937 rng(3);
  const QPData base = definiteProblem(rng, 15, 3, 25);
  dbm::QPSolver reference(15, 3, 25);
  const dbm::QPResult optimum = run(reference, base);
  REQUIRE(optimum.status == QPStatus::Optimal);

  SECTION("a wrong active set: one constraint flipped, one dropped, one inactive row added") {
    // Repaired by the shortcut or solved by the dual method: either way iterations, and the
    // cold answer.
    Eigen::VectorXi guess = optimum.active_set;
    int flipped = -1, dropped = -1, added = -1;
    for (int i = 0; i < 25; ++i) {
      if (guess(i) != toInt(ActiveBound::Inactive) && flipped < 0)
        flipped = i;
      else if (guess(i) != toInt(ActiveBound::Inactive) && dropped < 0)
        dropped = i;
      else if (guess(i) == toInt(ActiveBound::Inactive) && added < 0)
        added = i;
    }
    REQUIRE(dropped >= 0);
    for (int variant = 0; variant < 3; ++variant) {
      Eigen::VectorXi g = guess;
      if (variant == 0) g(flipped) = -g(flipped);
      if (variant == 1) g(dropped) = toInt(ActiveBound::Inactive);
      if (variant == 2) g(added) = toInt(ActiveBound::AtUpper);
      dbm::QPSolver s(15, 3, 25);
      s.setActiveSet(g);
      QPData p = base;
      p.C.array() += 1e-6;  // changed matrices, so the shortcut is tried
      dbm::QPSolver fresh(15, 3, 25);
      const dbm::QPResult& cold = run(fresh, p);
      const dbm::QPResult& w = run(s, p, QPStart::Warm);
      requireSameAnswer(w, cold, p);
      CHECK(w.iterations > 0);
    }
  }

  SECTION("an H indefinite off the null space of A is left to the dual method") {
    // H = diag(-1, 1, ..., 1) with x_0 fixed by an equality: convex on the feasible set only.
    QPData p(6);
    p.H = Eigen::MatrixXd::Identity(6, 6);
    p.H(0, 0) = -1.0;
    p.g = Eigen::VectorXd::LinSpaced(6, -1.0, 1.0);
    p.A = Eigen::MatrixXd::Zero(1, 6);
    p.A(0, 0) = 1.0;
    p.b = Eigen::VectorXd::Constant(1, 0.5);
    p.C = Eigen::MatrixXd::Zero(3, 6);
    for (int i = 0; i < 3; ++i) p.C(i, i + 1) = 1.0;  // x_1..x_3 within +-0.2
    p.lower = Eigen::VectorXd::Constant(3, -0.2);
    p.upper = Eigen::VectorXd::Constant(3, 0.2);
    dbm::QPSolver s(6, 1, 3);
    REQUIRE(run(s, p).status == QPStatus::Optimal);
    p.C(2, 3) = 1e-6;  // changed matrices
    const dbm::QPResult w = run(s, p, QPStart::Warm);
    dbm::QPSolver fresh(6, 1, 3);
    const dbm::QPResult& cold = run(fresh, p);
    REQUIRE(w.status == QPStatus::Optimal);
    CHECK(w.objective == Approx(cold.objective).epsilon(1e-12));
    CHECK(w.x(0) == Approx(0.5));
  }

  SECTION("an H that is not positive semi-definite is still rejected on a warm start") {
    QPData p = base;
    dbm::QPSolver s(15, 3, 25);
    REQUIRE(run(s, p).status == QPStatus::Optimal);
    p.H = -p.H;
    CHECK_THROWS_AS(run(s, p, QPStart::Warm), std::invalid_argument);
  }

  SECTION("a warm row that repeats an equality is not added (it is constant on the affine set)") {
    QPData p = base;
    p.C.row(0) = p.A.row(0);
    p.lower(0) = p.b(0);
    p.upper(0) = p.b(0) + 1.0;
    dbm::QPSolver s(15, 3, 25);
    Eigen::VectorXi g = Eigen::VectorXi::Zero(25 + 15);
    g(0) = toInt(ActiveBound::AtLower);
    s.setActiveSet(g);
    dbm::QPSolver fresh(15, 3, 25);
    const dbm::QPResult& cold = run(fresh, p);
    const dbm::QPResult& w = run(s, p, QPStart::Warm);
    REQUIRE(w.status == cold.status);
    CHECK(w.objective == Approx(cold.objective).epsilon(1e-9).margin(1e-9));
    // The reference: the same problem without that row (it only repeats an equality).
    QPData q = p;
    q.lower(0) = -dbm::kInf;
    q.upper(0) = dbm::kInf;
    dbm::QPSolver without(15, 3, 25);
    CHECK(w.objective == Approx(run(without, q).objective).epsilon(1e-9).margin(1e-9));
  }

  SECTION("a row repeating an equality, with sides that exclude its value: infeasible, cold and warm") {
    QPData p = base;
    p.C.row(0) = p.A.row(0);
    p.lower(0) = p.b(0) + 0.5;
    p.upper(0) = p.b(0) + 1.0;
    dbm::QPSolver s(15, 3, 25);
    CHECK(run(s, p).status == QPStatus::LeastViolation);
    Eigen::VectorXi g = Eigen::VectorXi::Zero(25 + 15);
    g(0) = toInt(ActiveBound::AtLower);
    s.setActiveSet(g);
    CHECK(run(s, p, QPStart::Warm, QPChange::None).status == QPStatus::LeastViolation);
  }
}

TEST_CASE("the shortcut reuses its factorisations while only g, b and the bounds change", "[qp]") {
  std::mt19937 rng(31);
  std::normal_distribution<double> normal(0.0, 1e-4);
  QPData p = definiteProblem(rng, 25, 5, 50);
  dbm::QPSolver warm(25, 5, 50);
  REQUIRE(run(warm, p).status == QPStatus::Optimal);
  int shortcuts = 0;
  for (int tick = 0; tick < 30; ++tick) {
    QPChange changed = QPChange::All;
    if (tick % 3 == 0) {
      nudge(rng, p, 1e-5);  // new matrices
    } else {
      for (int j = 0; j < 25; ++j) p.g(j) += normal(rng);  // same matrices, new g, b and bounds
      for (int k = 0; k < 5; ++k) p.b(k) += normal(rng);
      p.lower.array() -= 1e-5;
      changed = QPChange::G | QPChange::B | QPChange::Bounds;
    }
    const dbm::QPResult w = run(warm, p, QPStart::Warm, changed);
    dbm::QPSolver fresh(25, 5, 50);
    requireSameAnswer(w, run(fresh, p), p);
    shortcuts += w.iterations == 0;
  }
  CHECK(shortcuts >= 20);
}

TEST_CASE("after a shortcut answer, solves that change only g resume from its final set", "[qp]") {
  // The controller's proximal steps: new matrices (the shortcut answers), then g alone changes a
  // few times, by amounts small enough to keep the active set and large enough to change it
  // (the resumed repair's steps, or the fallback). Every answer is a fresh cold solve's.
  std::mt19937 rng(43);
  QPData p = definiteProblem(rng, 27, 6, 40);
  dbm::QPSolver warm(27, 6, 40);
  REQUIRE(run(warm, p).status == QPStatus::Optimal);
  int solves = 0;
  for (int tick = 0; tick < 20; ++tick) {
    nudge(rng, p, 1e-4);
    const dbm::QPResult first = run(warm, p, QPStart::Warm);
    dbm::QPSolver fresh(27, 6, 40);
    requireSameAnswer(first, run(fresh, p), p);
    for (const double size : {1e-6, 1e-3, 1e-1, 1.0}) {
      std::normal_distribution<double> normal(0.0, size);
      for (int j = 0; j < 27; ++j) p.g(j) += normal(rng);
      const dbm::QPResult w = run(warm, p, QPStart::Warm, QPChange::G);
      dbm::QPSolver cold(27, 6, 40);
      requireSameAnswer(w, run(cold, p), p);
      ++solves;
    }
  }
  CHECK(solves == 80);
}

TEST_CASE("a warm start answered by the shortcut allocates no heap memory", "[qp][alloc]") {
  std::mt19937 rng(8);
  QPData p = definiteProblem(rng, 40, 10, 120);
  dbm::QPSolver s(40, 10, 120);
  REQUIRE(run(s, p).status == QPStatus::Optimal);
  nudge(rng, p, 1e-6);
  int iterations = -1;
  std::size_t allocations = 0;
  {
    dbm::test::AllocationScope scope;
    iterations = run(s, p, QPStart::Warm).iterations;
    allocations = scope.count();
  }
  REQUIRE(iterations == 0);  // the shortcut answered
  CHECK(allocations == 0);

  // Off a vertex (free directions left, so the reduced Hessian is factorised), then again on
  // the same matrices (the factorisations reused).
  QPData q(12);
  q.H = Eigen::MatrixXd::Identity(12, 12);
  q.g = Eigen::VectorXd::LinSpaced(12, -1.0, 1.0);
  q.A = Eigen::MatrixXd::Ones(1, 12);
  q.b = Eigen::VectorXd::Zero(1);
  q.C = Eigen::MatrixXd::Identity(3, 12);
  q.lower = Eigen::VectorXd::Constant(3, -0.5);
  q.upper = Eigen::VectorXd::Constant(3, 0.5);
  dbm::QPSolver t(12, 1, 3);
  const dbm::QPResult first = run(t, q);
  REQUIRE(first.status == QPStatus::Optimal);
  REQUIRE(first.active_set.cwiseAbs().sum() == 3);  // x_0..x_2 at their upper sides; 8 free directions
  q.H(4, 4) = 1.5;                                  // new matrices
  int a = -1, b = -1;
  {
    dbm::test::AllocationScope scope;
    a = run(t, q, QPStart::Warm, QPChange::H).iterations;
    q.g(5) += 1e-3;  // same matrices
    b = run(t, q, QPStart::Warm, QPChange::G).iterations;
    allocations = scope.count();
  }
  REQUIRE(a == 0);
  REQUIRE(b == 0);
  CHECK(allocations == 0);
}

TEST_CASE("a warm start with more equality rows than variables: the shortcut steps aside", "[qp]") {
  // Regression: W holds at most n rows, and the shortcut copied all of A's rows into it before
  // checking (a heap overflow under ASan when A had more, dependent, rows than variables).
  // Eight consistent rows on four variables (each of four rows twice), two inequalities.
  const int n = 4, ne = 8, m = 2;
  QPData p(dbm::QPProblem(n, ne, m));
  p.H = Eigen::MatrixXd::Identity(n, n);
  p.H(0, 1) = p.H(1, 0) = 0.2;
  p.g << 1.0, -2.0, 0.5, 0.0;
  Eigen::MatrixXd a(2, n);
  a << 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0;
  for (int k = 0; k < 4; ++k) p.A.row(k) = a.row(k % 2) * (1.0 + k);
  p.A.bottomRows(4) = p.A.topRows(4);
  for (int k = 0; k < ne; ++k) p.b(k) = (k % 2 == 0 ? 0.3 : -0.1) * (1.0 + k % 4);
  p.C << 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0;
  p.lower << 0.0, -dbm::kInf;
  p.upper << dbm::kInf, 0.1;
  dbm::QPSolver warm(n, ne, m), cold(n, ne, m);
  const dbm::QPResult first = run(warm, p);
  REQUIRE(first.status == QPStatus::Optimal);
  for (int tick = 0; tick < 5; ++tick) {
    p.H(2, 2) += 0.01;  // H changes: the warm start tries the shortcut
    p.g(3) += 0.02;
    const dbm::QPResult w = run(warm, p, QPStart::Warm, QPChange::H | QPChange::G);
    const dbm::QPResult& c = run(cold, p);
    REQUIRE(c.status == QPStatus::Optimal);
    REQUIRE(w.status == QPStatus::Optimal);
    CHECK((w.x - c.x).lpNorm<Eigen::Infinity>() <= 1e-9);
    CHECK((p.A * w.x - p.b).lpNorm<Eigen::Infinity>() <= 1e-9);
    CHECK(w.objective == Approx(c.objective).margin(1e-12));
  }
}
