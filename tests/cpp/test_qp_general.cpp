// The QP solver outside the controller's shapes (issue 16): semi-definite LP-like problems
// (low-rank H, hundreds of variables), hundreds of rows on a few variables, and many variables
// with few active constraints. Every problem is planted: a primal-dual pair (x*, y*, z*, z_box*)
// with strict complementarity is drawn first and g, b and the bounds are set so that it satisfies
// the KKT conditions, with enough active constraints (and rank of H) that x* is the unique
// minimiser. x* is the oracle, independent of the solver; the solver's own multipliers are
// checked against the KKT conditions as well.
#include <dbm/qp/solver.hpp>

#include "test_qp_problem.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Planted {
  dbm::QPProblem problem;
  Eigen::VectorXd x;  // the unique minimiser
};

struct PlantedShape {
  int n, ne, m;
  int rankH;         // columns of H's factor
  double shift;      // H = F F' / max(rank, 1) + shift I
  int activeRows;    // rows of C active at x* (at a random side)
  int activeBounds;  // bounds active at x*
  // H diagonal instead: rankH entries U(0.5, 2) at random places, the others 0 (plus shift),
  // and C's entries nonzero with this probability (the PRIMAL* problems of Maros-Meszaros).
  bool diagonal = false;
  double density = 1.0;
};

// x* = N(0, I); A, C, F standard normal; active sides at x* with multipliers of magnitude
// U(0.5, 2) and the right signs; inactive sides U(0.1, 2) away (or infinite, one in four).
Planted planted(std::mt19937& rng, const PlantedShape& s) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> mag(0.5, 2.0), gap(0.1, 2.0), unit(0.0, 1.0);
  const int n = s.n, ne = s.ne, m = s.m;
  Planted out{dbm::QPProblem(n, ne, m), Eigen::VectorXd()};
  dbm::QPProblem& p = out.problem;
  if (s.diagonal) {
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    p.H.setZero();
    for (int k = 0; k < s.rankH; ++k) p.H(order[k], order[k]) = mag(rng);
  } else {
    const Eigen::MatrixXd F = dbm::test::randomNormal(rng, normal, n, std::max(s.rankH, 0));
    p.H = F * F.transpose() / std::max(s.rankH, 1);
  }
  p.H.diagonal().array() += s.shift;
  const Eigen::VectorXd x = dbm::test::randomNormal(rng, normal, n, 1);
  p.A = dbm::test::randomNormal(rng, normal, ne, n);
  p.b = p.A * x;
  const Eigen::VectorXd y = dbm::test::randomNormal(rng, normal, ne, 1);
  p.C = dbm::test::randomNormal(rng, normal, m, n);
  if (s.density < 1.0)
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j)
        if (!(unit(rng) < s.density) && j != i % n) p.C(i, j) = 0.0;  // (one entry kept per row)
  const Eigen::VectorXd cx = p.C * x;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(m), zBox = Eigen::VectorXd::Zero(n);
  std::vector<int> rows(m), vars(n);
  std::iota(rows.begin(), rows.end(), 0);
  std::iota(vars.begin(), vars.end(), 0);
  std::shuffle(rows.begin(), rows.end(), rng);
  std::shuffle(vars.begin(), vars.end(), rng);
  auto away = [&] { return unit(rng) < 0.25 ? kInf : gap(rng); };
  // The first `active` entries of `order` on a bound at their value (with a multiplier of the
  // right sign), the others strictly inside (or unbounded on a side).
  auto plant = [&](const std::vector<int>& order, int active, const Eigen::VectorXd& at, Eigen::VectorXd& lo,
                   Eigen::VectorXd& hi, Eigen::VectorXd& multiplier) {
    for (std::size_t k = 0; k < order.size(); ++k) {
      const int i = order[k];
      if (static_cast<int>(k) < active) {
        const bool atLower = unit(rng) < 0.5;
        lo(i) = atLower ? at(i) : at(i) - away();
        hi(i) = atLower ? at(i) + away() : at(i);
        multiplier(i) = atLower ? -mag(rng) : mag(rng);
      } else {
        lo(i) = at(i) - away();
        hi(i) = at(i) + away();
      }
    }
  };
  plant(rows, s.activeRows, cx, p.lower, p.upper, z);
  plant(vars, s.activeBounds, x, p.lb, p.ub, zBox);
  // H x + g + A'y + C'z + z_box = 0 at x*.
  p.g = -(p.H * x + p.A.transpose() * y + p.C.transpose() * z + zBox);
  out.x = x;
  return out;
}

// The KKT conditions of p at the result: stationarity (relative to its largest term),
// feasibility, the multipliers' signs and complementarity.
void checkKkt(const dbm::QPProblem& p, const dbm::QPResult& r) {
  const Eigen::VectorXd hx = p.H * r.x, ay = p.A.transpose() * r.y, cz = p.C.transpose() * r.z;
  const double scale =
      std::max({1.0, hx.lpNorm<Eigen::Infinity>(), p.g.lpNorm<Eigen::Infinity>(), ay.lpNorm<Eigen::Infinity>(),
                cz.lpNorm<Eigen::Infinity>(), r.z_box.lpNorm<Eigen::Infinity>()});
  CHECK((hx + p.g + ay + cz + r.z_box).lpNorm<Eigen::Infinity>() <= 1e-7 * scale);
  CHECK(r.violation <= 1e-8);
  const Eigen::VectorXd cx = p.C * r.x;
  for (int i = 0; i < p.inequalities(); ++i) {
    if (r.z(i) < 0) CHECK(-r.z(i) * std::abs(cx(i) - p.lower(i)) <= 1e-7 * scale);  // at lower
    if (r.z(i) > 0) CHECK(r.z(i) * std::abs(cx(i) - p.upper(i)) <= 1e-7 * scale);   // at upper
  }
  for (int j = 0; j < p.variables(); ++j) {
    if (r.z_box(j) < 0) CHECK(-r.z_box(j) * std::abs(r.x(j) - p.lb(j)) <= 1e-7 * scale);
    if (r.z_box(j) > 0) CHECK(r.z_box(j) * std::abs(r.x(j) - p.ub(j)) <= 1e-7 * scale);
  }
}

double objective(const dbm::QPProblem& p, const Eigen::VectorXd& x) { return 0.5 * x.dot(p.H * x) + p.g.dot(x); }

void solveAndCheck(const Planted& t, const dbm::QPSettings& settings = dbm::QPSettings()) {
  const dbm::QPProblem& p = t.problem;
  dbm::QPSolver solver(p.variables(), p.equalities(), p.inequalities(), settings);
  const dbm::QPResult& r = solver.solve(p, dbm::QPChange::All);
  REQUIRE(r.status == dbm::QPStatus::Optimal);
  const double xScale = 1.0 + t.x.lpNorm<Eigen::Infinity>();
  CHECK((r.x - t.x).lpNorm<Eigen::Infinity>() <= 1e-6 * xScale);
  const double f = objective(p, t.x);
  CHECK(std::abs(r.objective - f) <= 1e-6 * (1.0 + std::abs(f)));
  checkKkt(p, r);
}

}  // namespace

TEST_CASE("semi-definite LP-like problems stop at the optimum", "[qp][general]") {
  std::mt19937 rng(1601);
  // rank(H) + n_eq + active >= n (x* unique), n_eq + active <= n (independent normals).
  const PlantedShape shapes[] = {
      {225, 10, 300, 18, 0.0, 120, 80},  // rank 18 of 225
      {300, 0, 200, 40, 0.0, 150, 120},  // rank 40 of 300, no equalities
      {120, 10, 150, 0, 0.0, 60, 50},    // a linear program at a vertex
  };
  for (const PlantedShape& s : shapes) {
    DYNAMIC_SECTION("n " << s.n << ", rank " << s.rankH) {
      for (int trial = 0; trial < 2; ++trial) solveAndCheck(planted(rng, s));
    }
  }
}

TEST_CASE("a converging proximal run is not cut by max_proximal_iterations", "[qp][general]") {
  // The cap counts iterations that do not lower the residual: a small cap still lets a run
  // whose residual keeps falling reach the optimum.
  std::mt19937 rng(1602);
  dbm::QPSettings settings;
  settings.max_proximal_iterations = 3;
  solveAndCheck(planted(rng, {225, 10, 300, 18, 0.0, 120, 80}), settings);
}

TEST_CASE("hundreds of rows on a few variables", "[qp][general]") {
  std::mt19937 rng(1603);
  const PlantedShape shapes[] = {
      {8, 0, 500, 8, 0.1, 3, 0},  // definite H, 3 of 500 rows active
      {8, 1, 500, 0, 0.0, 7, 0},  // a linear program: 7 rows and the equality at a vertex
      {8, 0, 500, 2, 0.0, 6, 0},  // rank 2: 6 active rows pin the rest
  };
  for (const PlantedShape& s : shapes) {
    DYNAMIC_SECTION("rank " << s.rankH << ", " << s.activeRows << " active") {
      for (int trial = 0; trial < 3; ++trial) solveAndCheck(planted(rng, s));
    }
  }
}

TEST_CASE("many variables, few active constraints", "[qp][general]") {
  std::mt19937 rng(1604);
  const PlantedShape shapes[] = {
      {500, 0, 30, 50, 1.0, 5, 3},
      {400, 10, 20, 40, 0.5, 4, 2},
  };
  for (const PlantedShape& s : shapes) {
    DYNAMIC_SECTION("n " << s.n << ", n_eq " << s.ne) { solveAndCheck(planted(rng, s)); }
  }
}

TEST_CASE("the least-violation workspace is built at the first infeasible solve", "[qp][general]") {
  // Two rows that cannot both hold: x0 + x1 >= 2 and x0 + x1 <= 0, with x in [-5, 5]. The least
  // violation splits the gap: x0 + x1 = 1, and among those points the objective |x|^2 / 2 picks
  // (0.5, 0.5).
  dbm::QPProblem p(2, 0, 2);
  p.H.setIdentity();
  p.C << 1, 1, 1, 1;
  p.lower << 2, -kInf;
  p.upper << kInf, 0;
  p.lb.setConstant(-5);
  p.ub.setConstant(5);
  dbm::QPSettings off;
  off.least_violation = false;
  dbm::QPSolver lazy(2, 0, 2);
  dbm::QPSolver switched(2, 0, 2, off);
  CHECK(switched.solve(p, dbm::QPChange::All).status == dbm::QPStatus::Infeasible);
  switched.setSettings(dbm::QPSettings());  // least violation on after construction
  for (dbm::QPSolver* s : {&lazy, &switched}) {
    const dbm::QPResult& r = s->solve(p, dbm::QPChange::All);
    REQUIRE(r.status == dbm::QPStatus::LeastViolation);
    CHECK(std::abs(r.x(0) - 0.5) <= 1e-8);
    CHECK(std::abs(r.x(1) - 0.5) <= 1e-8);
  }
}

TEST_CASE("a run stalled at the rounding floor ends optimal when its residual is", "[qp][general]") {
  // A proximal tolerance no arithmetic can meet (1e-15 relative): the residual stalls at the floor
  // rounding leaves, the stall test evaluates it explicitly and accepts the iterate (it is within
  // the stall tolerance, 1e-8 of its terms), so the answer is Optimal and is the planted optimum,
  // not MaxIterations.
  std::mt19937 rng(1605);
  dbm::QPSettings settings;
  settings.proximal_tolerance = 1e-15;
  solveAndCheck(planted(rng, {120, 10, 150, 0, 0.0, 60, 50}), settings);
  solveAndCheck(planted(rng, {8, 1, 500, 0, 0.0, 7, 0}), settings);
  solveAndCheck(planted(rng, {225, 10, 300, 18, 0.0, 120, 80}), settings);
}

TEST_CASE("diagonal H with many variables: the range-space mode", "[qp][general]") {
  // The PRIMAL* shapes of Maros-Meszaros: a diagonal H of rank n - 1 (proximal iterations on
  // D = H + rho I), sparse rows active (PRIMAL1-3) or nearly every bound active (PRIMALC*); a
  // definite diagonal H (the dual method alone); and, on the null-space mode, a diagonal H below
  // the range-space dimension and one with equalities.
  std::mt19937 rng(1606);
  PlantedShape shapes[] = {
      {300, 0, 60, 299, 0.0, 45, 0},   // PRIMAL-like
      {240, 0, 8, 239, 0.0, 3, 220},   // PRIMALC-like
      {200, 0, 40, 200, 0.5, 20, 30},  // definite
      {100, 0, 30, 99, 0.0, 20, 10},   // n below the range-space dimension
      {200, 5, 40, 199, 0.0, 30, 20},  // equalities: eliminated, null-space mode
  };
  const double densities[] = {0.2, 1.0, 0.5, 0.3, 0.5};
  for (int k = 0; k < 5; ++k) {
    PlantedShape& s = shapes[k];
    s.diagonal = true;
    s.density = densities[k];
    DYNAMIC_SECTION("n " << s.n << ", n_eq " << s.ne << ", rank " << s.rankH) {
      for (int trial = 0; trial < 2; ++trial) solveAndCheck(planted(rng, s));
    }
  }
}

TEST_CASE("range-space mode: warm and hot starts agree with cold solves", "[qp][general]") {
  std::mt19937 rng(1607);
  std::normal_distribution<double> normal;
  for (const double shift : {0.0, 0.5}) {  // proximal, definite
    DYNAMIC_SECTION("shift " << shift) {
      PlantedShape s{260, 0, 50, shift > 0 ? 260 : 259, shift, 35, 10};
      s.diagonal = true;
      s.density = 0.3;
      Planted t = planted(rng, s);
      dbm::QPProblem& p = t.problem;
      dbm::QPSolver solver(p.variables(), 0, p.inequalities());
      REQUIRE(solver.solve(p, dbm::QPChange::All).status == dbm::QPStatus::Optimal);
      // New g (hot: the active set's factor is kept), then new bounds too, then a new H (warm).
      for (int round = 0; round < 3; ++round) {
        dbm::QPChange changed = dbm::QPChange::G;
        for (int i = 0; i < p.variables(); ++i) p.g(i) += 1e-2 * normal(rng);
        if (round >= 1) {
          p.upper.array() += 0.01;
          changed = changed | dbm::QPChange::Bounds;
        }
        if (round == 2) {
          p.H.diagonal().array() *= 1.1;
          changed = changed | dbm::QPChange::H;
        }
        const dbm::QPResult& warm = solver.solve(p, changed, dbm::QPStart::Warm);
        REQUIRE(warm.status == dbm::QPStatus::Optimal);
        dbm::QPSolver fresh(p.variables(), 0, p.inequalities());
        const dbm::QPResult& cold = fresh.solve(p, dbm::QPChange::All);
        REQUIRE(cold.status == dbm::QPStatus::Optimal);
        const double f = objective(p, cold.x);
        CHECK(std::abs(warm.objective - f) <= 1e-8 * (1.0 + std::abs(f)));
        if (shift > 0)
          CHECK((warm.x - cold.x).lpNorm<Eigen::Infinity>() <= 1e-7 * (1.0 + cold.x.lpNorm<Eigen::Infinity>()));
        checkKkt(p, warm);
      }
    }
  }
}

TEST_CASE("range-space mode: an infeasible problem gets its least-violation point", "[qp][general]") {
  // x0 + x1 >= 2 and x0 + x1 <= 0 (plus 20 rows that hold) with H = I on 150 variables: the
  // least violation splits the gap, x0 + x1 = 1, and |x - c|^2 / 2 then picks x0 = x1 = 0.5 + (c0 -
  // c1) / 2 ... with c = 0: (0.5, 0.5, 0, ...). Without least violation the verdict is Infeasible
  // (the range-space mode hands it to the null-space mode, whose verdict it is).
  const int n = 150, m = 22;
  dbm::QPProblem p(n, 0, m);
  p.H.setIdentity();
  p.C.setZero();
  p.C(0, 0) = p.C(0, 1) = p.C(1, 0) = p.C(1, 1) = 1.0;
  p.lower(0) = 2.0;
  p.upper(1) = 0.0;
  for (int i = 2; i < m; ++i) {
    p.C(i, i) = 1.0;
    p.lower(i) = -1.0;
    p.upper(i) = 1.0;
  }
  p.lb.setConstant(-5);
  p.ub.setConstant(5);
  dbm::QPSolver solver(n, 0, m);
  const dbm::QPResult& r = solver.solve(p, dbm::QPChange::All);
  REQUIRE(r.status == dbm::QPStatus::LeastViolation);
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(n);
  expected(0) = expected(1) = 0.5;
  CHECK((r.x - expected).lpNorm<Eigen::Infinity>() <= 1e-8);
  dbm::QPSettings off;
  off.least_violation = false;
  dbm::QPSolver strict(n, 0, m, off);
  CHECK(strict.solve(p, dbm::QPChange::All).status == dbm::QPStatus::Infeasible);
  // A feasible problem after it on the same solver (the null-space mode it fell back to).
  p.lower(0) = 0.5;
  p.upper(1) = kInf;
  const dbm::QPResult& after = strict.solve(p, dbm::QPChange::Bounds);
  REQUIRE(after.status == dbm::QPStatus::Optimal);
  CHECK(std::abs(after.x(0) - 0.25) <= 1e-9);
  CHECK(std::abs(after.x(1) - 0.25) <= 1e-9);
}

TEST_CASE("a solver built on recycled memory answers as one built on fresh memory", "[qp][general]") {
  // Construction allocates its work matrices without writing them: nothing they held before may
  // reach an answer. Matrices of NaNs of the solver's sizes, freed just before its construction,
  // are what the allocator hands back to it; its answers must be bit for bit those of a solver
  // built beforehand (cold, warm on changed matrices, proximal, eliminated, range-space mode).
  std::mt19937 rng(1608);
  PlantedShape diagonal{200, 0, 30, 199, 0.0, 20, 10};
  diagonal.diagonal = true;
  diagonal.density = 0.4;
  const PlantedShape shapes[] = {
      {60, 10, 80, 60, 0.1, 20, 10},    // definite, eliminated
      {150, 10, 120, 18, 0.0, 80, 50},  // semi-definite: proximal
      diagonal,                         // range-space mode
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const PlantedShape& s : shapes) {
    DYNAMIC_SECTION("n " << s.n << ", n_eq " << s.ne) {
      Planted t = planted(rng, s);
      dbm::QPProblem& p = t.problem;
      dbm::QPSolver fresh(p.variables(), p.equalities(), p.inequalities());
      {
        std::vector<Eigen::MatrixXd> junk;
        for (int k = 0; k < 40; ++k) junk.emplace_back(Eigen::MatrixXd::Constant(s.n, s.n, nan));
        for (int k = 0; k < 4; ++k) junk.emplace_back(Eigen::MatrixXd::Constant(s.m, s.n, nan));
      }
      dbm::QPSolver recycled(p.variables(), p.equalities(), p.inequalities());
      for (int round = 0; round < 3; ++round) {
        const dbm::QPChange changed = round == 0 ? dbm::QPChange::All : dbm::QPChange::H | dbm::QPChange::G;
        const dbm::QPStart start = round == 0 ? dbm::QPStart::Cold : dbm::QPStart::Warm;
        const dbm::QPResult a = fresh.solve(p, changed, start);
        const dbm::QPResult& b = recycled.solve(p, changed, start);
        REQUIRE(a.status == dbm::QPStatus::Optimal);
        CHECK(b.status == a.status);
        CHECK(b.iterations == a.iterations);
        CHECK(b.x == a.x);
        CHECK(b.z == a.z);
        CHECK(b.active_set == a.active_set);
        p.H *= 1.01;  // a small change: the warm solves try the warm-set shortcut
        p.g *= 0.99;
      }
    }
  }
}
