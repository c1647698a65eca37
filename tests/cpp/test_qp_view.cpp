// QPProblemView: the solver reads views of the caller's storage (fewer rows than its room, as
// blocks of larger matrices) as it reads a QPProblem holding the same rows, and a caller's bound
// on H's smallest eigenvalue (which spares the warm-set shortcut its definiteness test) does not
// change the answers.
#include <catch2/catch.hpp>

#include <dbm/qp/problem.hpp>
#include <dbm/qp/solver.hpp>

#include "test_qp_problem.hpp"

#include <random>

namespace {

// The first `rows` rows of C (and their bounds) as a QPProblem of their own.
dbm::QPProblem firstRows(const dbm::QPProblem& p, int rows) {
  dbm::QPProblem out(p.variables(), p.equalities(), rows);
  out.H = p.H;
  out.g = p.g;
  out.A = p.A;
  out.b = p.b;
  out.C = p.C.topRows(rows);
  out.lower = p.lower.head(rows);
  out.upper = p.upper.head(rows);
  out.lb = p.lb;
  out.ub = p.ub;
  return out;
}

}  // namespace

TEST_CASE("QPProblemView: views of fewer rows solve as a QPProblem of those rows", "[qp][view]") {
  std::mt19937 rng(7);
  const int n = 8, ne = 2, m = 14;
  dbm::QPSolver viewed(n, ne, m), copied(n, ne, m);
  for (int trial = 0; trial < 12; ++trial) {
    const dbm::QPProblem p = dbm::test::randomQP(rng, n, ne, m);
    const int rows = 3 + trial % 10;
    const dbm::QPProblem q = firstRows(p, rows);
    dbm::QPProblemView view(p.H, p.g, p.A, p.b, p.C.topRows(rows), p.lower.head(rows), p.upper.head(rows), p.lb, p.ub);
    // H = F F' + 0.1 I (randomQP): lambda_min(H) >= 0.1 for the warm solves' shortcut.
    if (trial % 2 == 1) view.h_min_eigenvalue = 0.05;
    const dbm::QPStart start = trial == 0 ? dbm::QPStart::Cold : dbm::QPStart::Warm;
    const dbm::QPResult got = viewed.solve(view, dbm::QPChange::All, start);
    const dbm::QPResult ref = copied.solve(q, dbm::QPChange::All, start);
    dbm::QPSolver fresh(n, ne, m);
    const dbm::QPResult cold = fresh.solve(q, dbm::QPChange::All);
    INFO("trial " << trial << ", " << rows << " rows");
    REQUIRE(got.status == ref.status);
    REQUIRE(got.status == cold.status);
    if (got.status != dbm::QPStatus::Optimal) continue;
    CHECK((got.x - ref.x).lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + ref.x.lpNorm<Eigen::Infinity>()));
    CHECK((got.x - cold.x).lpNorm<Eigen::Infinity>() <= 1e-8 * (1.0 + cold.x.lpNorm<Eigen::Infinity>()));
    CHECK((got.active_set - ref.active_set).cwiseAbs().maxCoeff() == 0);
    CHECK(got.z.tail(m - rows).cwiseAbs().maxCoeff() == 0.0);  // no multiplier for a row not given
  }
}
