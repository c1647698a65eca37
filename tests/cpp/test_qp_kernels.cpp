// The QP solver's dense kernels, driven directly against independent answers: the four-column
// triangular solves against Eigen's, the elimination of the equalities (panels of four pivots,
// dependent rows moved behind) against the defining properties A Z = 0, A xp = b, A'u = s and
// the rank from Eigen's rank-revealing QR, and the one-pass checks of H and C (every position of
// an asymmetry, a NaN or an infinity is caught) through the public solver.
#include <catch2/catch.hpp>

#include <dbm/qp/solver.hpp>

#include "../../src/qp/equality_basis.hpp"
#include "../../src/qp/triangular_solve.hpp"
#include "test_qp_problem.hpp"

#include <Eigen/QR>
#include <limits>
#include <random>
#include <stdexcept>

using dbm::detail::EqualityBasis;
using dbm::test::randomNormal;
namespace tri = dbm::detail::triangular;

namespace {

// A well-conditioned r x r block stored at offset (2, 3) of a larger matrix (so that the leading
// dimension exceeds r): small random entries off the diagonal, diagonal in [1, 2] with alternating
// signs.
struct Block {
  Eigen::MatrixXd storage;
  int r;
  Block(std::mt19937& rng, int r) : storage(0.2 * randomNormal(rng, r + 5, r + 6)), r(r) {
    std::uniform_real_distribution<double> magnitude(1.0, 2.0);
    for (int i = 0; i < r; ++i) at(i, i) = (i % 2 ? -1.0 : 1.0) * magnitude(rng);
  }
  double& at(int i, int j) { return storage(2 + i, 3 + j); }
  const double* data() const { return storage.data() + 3 * storage.outerStride() + 2; }
  long ld() const { return storage.outerStride(); }
  Eigen::MatrixXd dense() const { return storage.block(2, 3, r, r); }
};

}  // namespace

TEST_CASE("four-column triangular solves agree with Eigen's", "[qp][kernels]") {
  std::mt19937 rng(11);
  for (int r : {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 13, 37, 60}) {
    CAPTURE(r);
    const Block T(rng, r);
    const Eigen::MatrixXd M = T.dense();
    Eigen::VectorXd inv(r);
    for (int i = 0; i < r; ++i) inv(i) = 1.0 / M(i, i);
    const Eigen::VectorXd b = randomNormal(rng, r, 1);
    auto check = [&](auto solve, const Eigen::VectorXd& expected) {
      Eigen::VectorXd x = b;
      solve(x.data());
      const double scale = 1.0 + expected.lpNorm<Eigen::Infinity>();
      CHECK((x - expected).lpNorm<Eigen::Infinity>() <= 1e-11 * scale);
    };
    check([&](double* x) { tri::solveLower(T.data(), T.ld(), r, inv.data(), x); },
          M.triangularView<Eigen::Lower>().solve(b));
    check([&](double* x) { tri::solveLowerTransposed(T.data(), T.ld(), r, inv.data(), x); },
          M.triangularView<Eigen::Lower>().transpose().solve(b));
    check([&](double* x) { tri::solveUnitUpper(T.data(), T.ld(), r, x); },
          M.triangularView<Eigen::UnitUpper>().solve(b));
    check([&](double* x) { tri::solveUnitUpperTransposed(T.data(), T.ld(), r, x); },
          M.triangularView<Eigen::UnitUpper>().transpose().solve(b));
  }
}

TEST_CASE("the elimination of the equalities meets its definition", "[qp][kernels]") {
  std::mt19937 rng(12);
  // (n, rows of A, rows made dependent); dependent rows are combinations of earlier ones, placed
  // inside the first panel, at a panel's edge and last.
  struct Case {
    int n, ne;
    std::vector<int> dependent;
  };
  const std::vector<Case> cases = {{1, 1, {}},        {5, 3, {}},   {9, 9, {}},          {13, 7, {}},
                                   {40, 23, {}},      {60, 60, {}}, {8, 5, {2}},         {12, 9, {4, 8}},
                                   {20, 14, {1, 13}}, {6, 9, {}},   {10, 10, {3, 4, 5}}, {7, 4, {1, 2, 3}}};
  for (const Case& c : cases) {
    CAPTURE(c.n, c.ne, c.dependent.size());
    Eigen::MatrixXd A = randomNormal(rng, c.ne, c.n);
    for (int k : c.dependent) A.row(k) = 0.7 * A.row(0) - 1.3 * A.row(k - 1 >= 0 ? k - 1 : 0);
    const int rank = static_cast<int>(Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(A).rank());
    EqualityBasis basis;
    basis.allocate(c.n, c.ne);
    const Eigen::MatrixXd At = A.transpose();
    basis.compute(At, c.ne, 1e-10);
    CHECK(basis.rank() == rank);
    const int nr = basis.nullity();
    REQUIRE(nr == c.n - rank);
    // Z from its rows: A Z = 0 and Z has full column rank.
    Eigen::MatrixXd Z(c.n, nr);
    Eigen::VectorXd row(c.n);
    for (int j = 0; j < c.n; ++j) {
      basis.zRow(j, row);
      Z.row(j) = row.head(nr).transpose();
    }
    CHECK((A * Z).lpNorm<Eigen::Infinity>() <= 1e-10 * (1 + Z.lpNorm<Eigen::Infinity>()));
    if (nr > 0) CHECK(Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(Z).rank() == nr);
    // A consistent right-hand side is met exactly (dependent rows included).
    const Eigen::VectorXd x0 = randomNormal(rng, c.n, 1);
    const Eigen::VectorXd b = A * x0;
    Eigen::VectorXd xp(c.n);
    basis.particular(b, xp);
    CHECK((A * xp - b).lpNorm<Eigen::Infinity>() <= 1e-10 * (1 + b.lpNorm<Eigen::Infinity>()));
    // s in the range of A': the u returned satisfies A'u = s.
    const Eigen::VectorXd s = A.transpose() * randomNormal(rng, c.ne, 1);
    Eigen::VectorXd u(c.ne);
    basis.solveTransposed(s, u);
    CHECK((A.transpose() * u - s).lpNorm<Eigen::Infinity>() <= 1e-9 * (1 + s.lpNorm<Eigen::Infinity>()));
  }
}

TEST_CASE("every entry of H, A and C is checked", "[qp][kernels]") {
  // The copies check H's symmetry by tiles, its finiteness and C's by packets, with plain loops for
  // the edges: a bad entry anywhere must be named.
  std::mt19937 rng(13);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (int n : {1, 2, 3, 5, 6}) {
    const int ne = n > 1 ? n - 1 : 1, m = n + 2;
    dbm::test::QPData p = dbm::test::randomProblem(rng, n, ne, m, n);
    dbm::QPSolver s(n, ne, m);
    auto solve = [&](const dbm::test::QPData& q) { s.solve(q, dbm::QPChange::All); };
    REQUIRE_NOTHROW(solve(p));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        CAPTURE(n, i, j);
        for (double bad : {nan, inf}) {
          dbm::test::QPData q = p;
          q.H(i, j) = bad;
          CHECK_THROWS_AS(solve(q), std::invalid_argument);
        }
        if (i != j) {
          dbm::test::QPData q = p;
          q.H(i, j) += 1e-3;
          CHECK_THROWS_WITH(solve(q), Catch::Contains("symmetric"));
        }
      }
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) {
        CAPTURE(n, i, j);
        dbm::test::QPData q = p;
        q.C(i, j) = (i + j) % 2 ? nan : -inf;
        CHECK_THROWS_AS(solve(q), std::invalid_argument);
      }
    for (int i = 0; i < ne; ++i)
      for (int j = 0; j < n; ++j) {
        dbm::test::QPData q = p;
        q.A(i, j) = nan;
        CHECK_THROWS_AS(solve(q), std::invalid_argument);
      }
    REQUIRE_NOTHROW(solve(p));  // and the solver is still usable
  }
}
