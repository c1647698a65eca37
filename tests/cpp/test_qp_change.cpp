// QPProblem and QPChange: the solver reads what the mask names (and whatever it holds no
// checked copy of), keeps the rest, and gives the answer a fresh solver gives; the statuses a
// result has before any solve and when no point satisfies the constraints.
#include <catch2/catch.hpp>

#include <dbm/qp/problem.hpp>
#include <dbm/qp/solver.hpp>

#include "test_qp_problem.hpp"

#include <cstring>
#include <random>
#include <stdexcept>

using dbm::kInf;
using dbm::QPChange;
using dbm::QPStart;
using dbm::QPStatus;
using dbm::test::QPData;
using dbm::test::randomProblem;
using dbm::test::run;

namespace {

// got is the answer of a solver sized like `solver`'s: it must be that of a solver of the same
// size that never saw an earlier problem.
void requireFreshAnswer(const dbm::QPResult& got, const dbm::QPProblem& p, const dbm::QPSolver& solver) {
  dbm::QPSolver fresh(solver.variables(), solver.maxEqualities(), solver.maxInequalities());
  const dbm::QPResult ref = run(fresh, p);
  REQUIRE(got.status == ref.status);
  CHECK(got.objective == Approx(ref.objective).epsilon(1e-10).margin(1e-10));
  CHECK((got.x - ref.x).lpNorm<Eigen::Infinity>() <= 1e-8);
  CHECK((got.active_set - ref.active_set).cwiseAbs().maxCoeff() == 0);
}

}  // namespace

TEST_CASE("QPProblem: sized once, with explicit absent parts", "[qp][change]") {
  const dbm::QPProblem p(3, 1, 2);
  CHECK(p.variables() == 3);
  CHECK(p.equalities() == 1);
  CHECK(p.inequalities() == 2);
  CHECK(p.H.isZero());
  CHECK(p.g.isZero());
  CHECK(p.A.rows() == 1);
  CHECK(p.C.rows() == 2);
  CHECK((p.lower.array() == -kInf).all());
  CHECK((p.upper.array() == kInf).all());
  CHECK((p.lb.array() == -kInf).all());
  CHECK((p.ub.array() == kInf).all());
  REQUIRE_THROWS_WITH(dbm::QPProblem(0), Catch::Contains("n (number of variables) must be >= 1, got 0"));
  REQUIRE_THROWS_WITH(dbm::QPProblem(2, -1, 0), Catch::Contains("n_eq must be >= 0"));
  REQUIRE_THROWS_AS(dbm::QPProblem(2, 0, -3), std::invalid_argument);
  CHECK(hasAny(QPChange::G | QPChange::Bounds, QPChange::Bounds));
  CHECK_FALSE(hasAny(QPChange::G | QPChange::Bounds, QPChange::H | QPChange::C));
  CHECK((~QPChange::H | QPChange::H) == QPChange::All);
}

TEST_CASE("a mask naming the changed part gives the answer of a cold solve", "[qp][change]") {
  // After a first solve, one part changes and the mask names only it: cold and warm, the answer
  // is a fresh solver's. Equalities eliminated (n_eq >= n / 3) or not; H definite or not.
  std::mt19937 rng(41);
  std::normal_distribution<double> normal;
  struct Case {
    int ne, rank;
  };
  for (const Case c : {Case{3, 20}, Case{8, 20}, Case{8, 12}})
    for (QPChange part : {QPChange::H, QPChange::G, QPChange::A, QPChange::B, QPChange::C, QPChange::Bounds})
      for (QPStart start : {QPStart::Cold, QPStart::Warm}) {
        DYNAMIC_SECTION("n_eq " << c.ne << ", rank " << c.rank << ", part " << static_cast<unsigned>(part)
                                << (start == QPStart::Warm ? ", warm" : ", cold")) {
          QPData p = randomProblem(rng, 20, c.ne, 50, c.rank);
          dbm::QPSolver s(20, c.ne, 50);
          REQUIRE(run(s, p).status == QPStatus::Optimal);
          switch (part) {
            case QPChange::H: {
              const Eigen::MatrixXd E = 0.05 * dbm::test::randomNormal(rng, 20, 20);
              p.H += E * E.transpose();
              break;
            }
            case QPChange::G: p.g += 0.1 * dbm::test::randomNormal(rng, 20, 1); break;
            case QPChange::A: p.A += 0.05 * dbm::test::randomNormal(rng, c.ne, 20); break;
            case QPChange::B: p.b += p.A * (0.1 * dbm::test::randomNormal(rng, 20, 1)); break;
            case QPChange::C: p.C += 0.05 * dbm::test::randomNormal(rng, 50, 20); break;
            default:
              for (int i = 0; i < 50; ++i) p.upper(i) += 0.1 * normal(rng);
              p.lower = p.lower.cwiseMin(p.upper);
              p.lb.array() -= 0.1;
          }
          requireFreshAnswer(run(s, p, start, part), p, s);
          // And again with nothing changed: the kept copies are this problem's.
          requireFreshAnswer(run(s, p, start, QPChange::None), p, s);
        }
      }
}

TEST_CASE("the first solve, and a call after a rejected one, read every part they need", "[qp][change]") {
  std::mt19937 rng(43);
  const QPData p = randomProblem(rng, 12, 4, 30, 12);
  SECTION("nothing is held before the first solve, whatever the mask says") {
    dbm::QPSolver s(12, 4, 30);
    requireFreshAnswer(run(s, p, QPStart::Warm, QPChange::None), p, s);
  }
  SECTION("a call that threw leaves nothing it read counted as checked") {
    dbm::QPSolver s(12, 4, 30);
    REQUIRE(run(s, p).status == QPStatus::Optimal);
    QPData bad = p;
    bad.H(0, 1) += 1.0;  // not symmetric
    bad.g(2) += 1.0;
    REQUIRE_THROWS_WITH(run(s, bad, QPStart::Warm, QPChange::H | QPChange::G), Catch::Contains("H must be symmetric"));
    // Back to p with "nothing changed": H and g are read again (and checked), so the answer is p's.
    requireFreshAnswer(run(s, p, QPStart::Warm, QPChange::None), p, s);
    REQUIRE_THROWS_WITH(run(s, bad, QPStart::Cold, QPChange::H | QPChange::G), Catch::Contains("H must be symmetric"));
    // The rejected H and g are read again, so still rejected, though the mask names nothing.
    REQUIRE_THROWS_WITH(run(s, bad, QPStart::Cold, QPChange::None), Catch::Contains("H must be symmetric"));
  }
  SECTION("a different number of rows must be named") {
    dbm::QPSolver s(12, 4, 30);
    REQUIRE(run(s, p).status == QPStatus::Optimal);
    QPData fewer = p;
    fewer.C.conservativeResize(20, 12);
    fewer.lower.conservativeResize(20);
    fewer.upper.conservativeResize(20);
    REQUIRE_THROWS_WITH(run(s, fewer, QPStart::Warm, QPChange::C),
                        Catch::Contains("C has 20 rows, the last solve's had 30: QPChange must include C and Bounds"));
    QPData noEqualities = p;
    noEqualities.A.resize(0, 12);
    noEqualities.b.resize(0);
    REQUIRE_THROWS_WITH(run(s, noEqualities, QPStart::Cold, QPChange::A),
                        Catch::Contains("QPChange must include A and B"));
    requireFreshAnswer(run(s, fewer, QPStart::Warm, QPChange::C | QPChange::Bounds), fewer, s);
  }
}

TEST_CASE("statuses: NotRun before any solve, LeastViolation and Infeasible after an infeasible one", "[qp][change]") {
  CHECK(dbm::QPResult().status == QPStatus::NotRun);
  dbm::QPSolver s(2, 0, 2);
  CHECK(s.result().status == QPStatus::NotRun);
  // x1 + 2 x2 >= 1 and 3 x1 + x2 <= -1 cannot hold on [0, 1]^2. The squared violation
  // (1 - x1 - 2 x2)^2 + (3 x1 + x2 + 1)^2 is least at x = (0, 1/5): on x1 = 0 its derivative
  // 10 x2 - 2 vanishes there, and its derivative in x1 (7.2 - 1.2) keeps x1 at its bound.
  QPData p(2);
  p.H.setIdentity();
  p.C.resize(2, 2);
  p.C << 1, 2, 3, 1;
  p.lower = Eigen::Vector2d(1, -kInf);
  p.upper = Eigen::Vector2d(kInf, -1);
  p.lb.setZero();
  p.ub.setOnes();
  const dbm::QPResult& r = run(s, p);
  REQUIRE(r.status == QPStatus::LeastViolation);
  CHECK((r.x - Eigen::Vector2d(0, 0.2)).lpNorm<Eigen::Infinity>() <= 1e-8);
  CHECK(r.violation == Approx(1.2 / std::sqrt(10.0)).epsilon(1e-8));  // row 2, per unit row norm
  dbm::QPSettings settings;
  settings.least_violation = false;
  dbm::QPSolver plain(2, 0, 2, settings);
  CHECK(run(plain, p).status == QPStatus::Infeasible);
  // Bounds that cannot hold leave no least-violation point either (they stay hard).
  p.lb(0) = 2.0;
  p.ub(0) = 3.0;
  p.lb(1) = 0.0;
  p.ub(1) = -1.0;
  CHECK_THROWS_WITH(run(s, p), Catch::Contains("lb[1] = 0 exceeds ub[1] = -1"));
  p.ub(1) = 1.0;
  p.A = Eigen::RowVector2d(1, 0);  // x1 = 0 against lb(0) = 2
  p.b = Eigen::VectorXd::Zero(1);
  dbm::QPSolver withEquality(2, 1, 2);
  CHECK(run(withEquality, p).status == QPStatus::Infeasible);

  for (QPStatus status : {QPStatus::NotRun, QPStatus::Optimal, QPStatus::Infeasible, QPStatus::LeastViolation,
                          QPStatus::Unbounded, QPStatus::MaxIterations, QPStatus::TimeLimit})
    CHECK(std::strcmp(toString(status), "unknown") != 0);
  CHECK(std::strcmp(toString(QPStatus::NotRun), "not_run") == 0);
  CHECK(std::strcmp(toString(QPStatus::LeastViolation), "least_violation") == 0);
  CHECK(std::strcmp(toString(QPStatus::Infeasible), "infeasible") == 0);
}
