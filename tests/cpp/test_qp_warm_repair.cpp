// The warm-set shortcut's repair (src/qp/warm_set_repair.cpp), driven directly: from the
// previous tick's active set it must reach the optimum of the changed problem, certified, and
// give exactly what an independent cold solve by the dual method gives; where it cannot (too many
// changes, an infeasible problem, no step budget, an H that stopped being definite) it must say
// so instead of answering.
#include <catch2/catch.hpp>

#include <dbm/qp/solver.hpp>

#include "../../src/qp/warm_set_shortcut.hpp"
#include "alloc_counter.hpp"
#include "test_qp_warm_helpers.hpp"

#include <Eigen/Eigenvalues>
#include <random>

using dbm::QPStart;
using dbm::QPStatus;
using dbm::detail::DenseProblem;
using dbm::detail::WarmSetShortcut;
using dbm::test::definiteProblem;
using dbm::test::nudge;
using dbm::test::QPData;
using dbm::test::run;

namespace {

constexpr double kTolerance = 1e-9;

// p copied into d as QPSolver::solve does (d allocated for p's sizes).
void load(DenseProblem& d, dbm::detail::CacheState& cache, const QPData& p) {
  const int ne = static_cast<int>(p.A.rows()), m = static_cast<int>(p.C.rows());
  d.ne = ne;
  d.m = m;
  REQUIRE(d.copyH(p.H));
  REQUIRE(d.copyA(p.A));
  REQUIRE(d.copyC(p.C));
  d.g = p.g;
  if (ne > 0) d.b.head(ne) = p.b;
  if (m > 0) {
    d.lower.head(m) = p.lower;
    d.upper.head(m) = p.upper;
  }
  d.lb = p.lb;
  d.ub = p.ub;
  d.prepare(kTolerance, false);
  cache.invalidate(dbm::QPChange::All);
}

struct Repairer {
  DenseProblem problem;
  dbm::detail::CacheState cache;
  WarmSetShortcut shortcut;
  Repairer(int n, int ne, int m) {
    problem.allocate(n, ne, m);
    shortcut.allocate(n, m, cache);
  }
  bool tryFrom(const QPData& p, const Eigen::VectorXi& warm, int maxSteps = 1000) {
    load(problem, cache, p);
    return shortcut.tryWarmSet(problem, warm, 1e-10, 1e-12, maxSteps);
  }
};

// The repaired point is the cold optimum: x, active set, and multipliers that satisfy the KKT
// conditions with the right signs.
void requireColdAnswer(const Repairer& r, const dbm::QPResult& cold, const QPData& p) {
  const WarmSetShortcut& s = r.shortcut;
  CHECK((s.x() - cold.x).lpNorm<Eigen::Infinity>() <= 1e-7);
  CHECK((s.activeSet() - cold.active_set).cwiseAbs().maxCoeff() == 0);
  Eigen::VectorXd y(p.A.rows()), z(p.C.rows()), zBox(p.n());
  s.multipliers(y, z, zBox);
  const Eigen::VectorXd stationarity = p.H * s.x() + p.g + p.A.transpose() * y + p.C.transpose() * z + zBox;
  CHECK(stationarity.lpNorm<Eigen::Infinity>() <= 1e-8 * (1.0 + p.g.lpNorm<Eigen::Infinity>()));
  CHECK((z - cold.z).lpNorm<Eigen::Infinity>() <= 1e-6 * (1.0 + cold.z.lpNorm<Eigen::Infinity>()));
  CHECK((zBox - cold.z_box).lpNorm<Eigen::Infinity>() <= 1e-6 * (1.0 + cold.z_box.lpNorm<Eigen::Infinity>()));
  CHECK((y - cold.y).lpNorm<Eigen::Infinity>() <= 1e-6 * (1.0 + cold.y.lpNorm<Eigen::Infinity>()));
  for (int i = 0; i < p.C.rows(); ++i) {
    if (s.activeSet()(i) == toInt(dbm::ActiveBound::AtLower)) CHECK(z(i) <= 1e-12);
    if (s.activeSet()(i) == toInt(dbm::ActiveBound::AtUpper)) CHECK(z(i) >= -1e-12);
    if (s.activeSet()(i) == toInt(dbm::ActiveBound::Inactive)) CHECK(z(i) == 0.0);
  }
}

}  // namespace

TEST_CASE("the repair reaches the cold optimum from the previous tick's active set", "[qp]") {
  struct Size {
    int n, ne, m;
    double drift;
    double box;  // half-width of the bounds around the problem's interior point (0: the default)
  };
  // With and without equalities, at a vertex and off one (fewer active rows than free
  // directions), with drifts that change a few active rows per tick; the last with tight
  // bounds, so that bounds enter and leave the set.
  for (const Size size : {Size{30, 6, 60, 1e-2, 0}, Size{24, 0, 50, 1e-2, 0}, Size{20, 10, 40, 2e-2, 0},
                          Size{12, 2, 14, 5e-2, 0}, Size{20, 4, 10, 2e-2, 0.3}}) {
    DYNAMIC_SECTION("n = " << size.n << ", n_eq = " << size.ne << ", n_ineq = " << size.m << ", box " << size.box) {
      std::mt19937 rng(5 + size.n);
      QPData p = definiteProblem(rng, size.n, size.ne, size.m);
      if (size.box > 0) {
        const Eigen::VectorXd centre = 0.5 * (p.lb + p.ub);
        p.lb = centre.array() - size.box;
        p.ub = centre.array() + size.box;
        p.g *= 10.0;
      }
      dbm::QPSolver cold(size.n, size.ne, size.m);
      Repairer repairer(size.n, size.ne, size.m);
      Eigen::VectorXi previous = run(cold, p).active_set;
      int answered = 0, withSteps = 0, changedTicks = 0, infeasibleTicks = 0, boundTicks = 0;
      for (int tick = 0; tick < 40; ++tick) {
        nudge(rng, p, size.drift);
        const dbm::QPResult reference = run(cold, p);
        if (reference.status != QPStatus::Optimal) {
          CHECK_FALSE(repairer.tryFrom(p, previous));  // no certificate for a problem with no optimum
          ++infeasibleTicks;
          continue;
        }
        const bool changed = reference.active_set != previous;
        changedTicks += changed;
        boundTicks += reference.active_set.tail(size.n) != previous.tail(size.n);
        if (repairer.tryFrom(p, previous)) {
          ++answered;
          withSteps += repairer.shortcut.steps() > 0;
          requireColdAnswer(repairer, reference, p);
          CHECK((repairer.shortcut.steps() > 0) == changed);
        }
        previous = reference.active_set;
      }
      INFO("answered " << answered << ", after steps " << withSteps << ", ticks with a new set " << changedTicks
                       << ", infeasible " << infeasibleTicks << ", bound changes " << boundTicks);
      CHECK(changedTicks >= 10);
      CHECK(answered >= 40 - infeasibleTicks - 4);
      CHECK(withSteps >= changedTicks - 4);
      if (size.box > 0) CHECK(boundTicks >= 5);  // bounds entered or left the set
    }
  }
}

TEST_CASE("the repair says so when it cannot answer", "[qp]") {
  std::mt19937 rng(41);

  SECTION("more changes than its border holds") {
    const QPData p = definiteProblem(rng, 40, 4, 120);
    dbm::QPSolver cold(40, 4, 120);
    const dbm::QPResult& reference = run(cold, p);
    REQUIRE(reference.active_set.cwiseAbs().sum() > WarmSetShortcut::kMaxChanges);
    Repairer repairer(40, 4, 120);
    CHECK_FALSE(repairer.tryFrom(p, Eigen::VectorXi::Zero(120 + 40)));  // every active row to add
    CHECK(repairer.tryFrom(p, reference.active_set));                   // while the optimum itself passes
    CHECK(repairer.shortcut.steps() == 0);
  }

  SECTION("an infeasible problem") {
    // x_0 >= 1 by one row and x_0 <= 0 by another.
    QPData p(4);
    p.H = Eigen::MatrixXd::Identity(4, 4);
    p.g = Eigen::VectorXd::Ones(4);
    p.C = Eigen::MatrixXd::Zero(2, 4);
    p.C(0, 0) = p.C(1, 0) = 1.0;
    p.lower = Eigen::Vector2d(1.0, -dbm::kInf);
    p.upper = Eigen::Vector2d(dbm::kInf, 0.0);
    Repairer repairer(4, 0, 2);
    CHECK_FALSE(repairer.tryFrom(p, Eigen::VectorXi::Zero(2 + 4)));
    Eigen::VectorXi lower = Eigen::VectorXi::Zero(2 + 4);
    lower(0) = toInt(dbm::ActiveBound::AtLower);
    CHECK_FALSE(repairer.tryFrom(p, lower));
  }

  SECTION("no step budget") {
    QPData p = definiteProblem(rng, 20, 4, 40);
    dbm::QPSolver cold(20, 4, 40);
    Eigen::VectorXi wrong = run(cold, p).active_set;
    for (int i = 0; i < 40; ++i)
      if (wrong(i) != toInt(dbm::ActiveBound::Inactive)) {
        wrong(i) = toInt(dbm::ActiveBound::Inactive);  // one active row dropped
        break;
      }
    Repairer repairer(20, 4, 40);
    CHECK_FALSE(repairer.tryFrom(p, wrong, 0));
    CHECK(repairer.tryFrom(p, wrong, 1000));
    CHECK(repairer.shortcut.steps() >= 1);
  }

  SECTION("an H that stopped being definite after ticks that proved a margin for it") {
    // No equalities: an H indefinite anywhere makes the problem non-convex.
    QPData p = definiteProblem(rng, 16, 0, 30);
    dbm::QPSolver cold(16, 0, 30);
    Repairer repairer(16, 0, 30);
    Eigen::VectorXi previous = run(cold, p).active_set;
    for (int tick = 0; tick < 5; ++tick) {
      nudge(rng, p, 1e-6);  // slow drift: the definiteness reference is reused
      CHECK(repairer.tryFrom(p, previous));
      previous = run(cold, p).active_set;
    }
    // Lower the smallest eigenvalue to -1 (beyond the proximal weight that the dual method's
    // semi-definite test allows for).
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(p.H);
    const Eigen::VectorXd v = eig.eigenvectors().col(0);
    QPData q = p;
    q.H -= (eig.eigenvalues()(0) + 1.0) * v * v.transpose();
    q.H = (0.5 * (q.H + q.H.transpose())).eval();
    CHECK_FALSE(repairer.tryFrom(q, previous));
    // ... and a solver warm-started on it refuses it as a cold start does.
    dbm::QPSolver warm(16, 0, 30);
    REQUIRE(run(warm, p).status == QPStatus::Optimal);
    CHECK_THROWS_AS(run(warm, q, QPStart::Warm), std::invalid_argument);
    CHECK_THROWS_AS(run(cold, q), std::invalid_argument);
  }
}

TEST_CASE("warm starts repaired in a few steps allocate no heap memory", "[qp][alloc]") {
  std::mt19937 rng(12);
  QPData p = definiteProblem(rng, 30, 6, 60);
  dbm::QPSolver cold(30, 6, 60), warm(30, 6, 60);
  Repairer repairer(30, 6, 60);
  Eigen::VectorXi previous = run(cold, p).active_set;
  REQUIRE(run(warm, p).status == QPStatus::Optimal);
  int repairedWithSteps = 0, warmIterations = 0;
  std::size_t allocations = 0;
  for (int tick = 0; tick < 20; ++tick) {
    nudge(rng, p, 1e-2);
    const Eigen::VectorXi next = run(cold, p).active_set;
    load(repairer.problem, repairer.cache, p);  // outside the scope: the test's copies allocate
    {
      dbm::test::AllocationScope scope;
      if (repairer.shortcut.tryWarmSet(repairer.problem, previous, 1e-10, 1e-12, 1000))
        repairedWithSteps += repairer.shortcut.steps() > 0;
      warmIterations += run(warm, p, QPStart::Warm).iterations;
      allocations += scope.count();
    }
    previous = next;
  }
  REQUIRE(repairedWithSteps >= 5);
  REQUIRE(warmIterations > 0);
  CHECK(allocations == 0);
}
