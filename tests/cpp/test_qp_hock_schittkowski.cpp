// The small Hock-Schittkowski problems of the Maros-Meszaros QP set, written from their published
// definitions, must reach the published optimal objective to 1e-6 (relative to max(1, |f*|)).
#include <catch2/catch.hpp>

#include <dbm/qp/solver.hpp>

#include "test_qp_problem.hpp"

#include <cmath>

using dbm::kInf;
using dbm::test::QPData;

namespace {

double solveObjective(const QPData& p) {
  dbm::QPSolver solver(p.n(), static_cast<int>(p.A.rows()), static_cast<int>(p.C.rows()));
  const dbm::QPResult& r = solver.solve(p, dbm::QPChange::All);
  REQUIRE(r.status == dbm::QPStatus::Optimal);
  CHECK(r.violation <= 1e-8);
  return r.objective + p.constant;
}

void requireOptimum(const QPData& p, double published) {
  const double f = solveObjective(p);
  INFO("objective " << f << ", published " << published);
  REQUIRE(std::abs(f - published) <= 1e-6 * std::max(1.0, std::abs(published)));
}

Eigen::MatrixXd rows(std::initializer_list<std::initializer_list<double>> r) {
  Eigen::MatrixXd m(static_cast<int>(r.size()), static_cast<int>(r.begin()->size()));
  int i = 0;
  for (const auto& row : r) {
    int j = 0;
    for (double v : row) m(i, j++) = v;
    ++i;
  }
  return m;
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<int>(v.size()));
  int i = 0;
  for (double x : v) out(i++) = x;
  return out;
}

// HS35: 9 - 8x1 - 6x2 - 4x3 + 2x1^2 + 2x2^2 + x3^2 + 2x1x2 + 2x1x3, x1 + x2 + 2x3 <= 3, x >= 0.
QPData hs35() {
  QPData p(3);
  p.H = rows({{4, 2, 2}, {2, 4, 0}, {2, 0, 2}});
  p.g = vec({-8, -6, -4});
  p.constant = 9;
  p.C = rows({{1, 1, 2}});
  p.lower = vec({-kInf});
  p.upper = vec({3});
  p.lb = Eigen::VectorXd::Zero(3);
  p.ub = Eigen::VectorXd::Constant(3, kInf);
  return p;
}

// HS51's objective and the equality matrix shared by HS51-53.
const Eigen::MatrixXd kHs51R = rows({{1, -1, 0, 0, 0}, {0, 1, 1, 0, 0}, {0, 0, 0, 1, 0}, {0, 0, 0, 0, 1}});
const Eigen::VectorXd kHs51c = vec({0, 2, 1, 1});
const Eigen::MatrixXd kHs51A = rows({{1, 3, 0, 0, 0}, {0, 0, 1, 1, -2}, {0, 1, 0, 0, -1}});

}  // namespace

TEST_CASE("HS21: 0.01 x1^2 + x2^2 - 100, 10x1 - x2 >= 10, box", "[qp][hs]") {
  QPData p(2);
  p.H = rows({{0.02, 0}, {0, 2}});
  p.constant = -100;
  p.C = rows({{10, -1}});
  p.lower = vec({10});
  p.upper = vec({kInf});
  p.lb = vec({2, -50});
  p.ub = vec({50, 50});
  requireOptimum(p, -99.96);
}

TEST_CASE("HS35 and HS35MOD (x2 fixed at 0.5)", "[qp][hs]") {
  QPData p = hs35();
  requireOptimum(p, 1.0 / 9.0);
  p.lb(1) = p.ub(1) = 0.5;
  requireOptimum(p, 0.25);
}

TEST_CASE("HS51: least squares with three equalities", "[qp][hs]") {
  QPData p(5);
  dbm::test::setLeastSquares(p, kHs51R, kHs51c);
  p.A = kHs51A;
  p.b = vec({4, 0, 0});
  requireOptimum(p, 0.0);
}

TEST_CASE("HS52: (4x1 - x2)^2 + ..., x1 + 3x2 = 0", "[qp][hs]") {
  QPData p(5);
  Eigen::MatrixXd R = kHs51R;
  R(0, 0) = 4;
  dbm::test::setLeastSquares(p, R, kHs51c);
  p.A = kHs51A;
  p.b = vec({0, 0, 0});
  requireOptimum(p, 1859.0 / 349.0);
}

TEST_CASE("HS53: HS51's objective, HS52's equalities, -10 <= x <= 10", "[qp][hs]") {
  QPData p(5);
  dbm::test::setLeastSquares(p, kHs51R, kHs51c);
  p.A = kHs51A;
  p.b = vec({0, 0, 0});
  p.lb = Eigen::VectorXd::Constant(5, -10);
  p.ub = Eigen::VectorXd::Constant(5, 10);
  requireOptimum(p, 176.0 / 43.0);
}

TEST_CASE("HS76: four variables, three inequalities", "[qp][hs]") {
  QPData p(4);
  p.H = rows({{2, 0, -1, 0}, {0, 1, 0, 0}, {-1, 0, 2, 1}, {0, 0, 1, 1}});
  p.g = vec({-1, -3, 1, -1});
  p.C = rows({{1, 2, 1, 1}, {3, 1, 2, -1}, {0, 1, 4, 0}});
  p.lower = vec({-kInf, -kInf, 1.5});
  p.upper = vec({5, 4, kInf});
  p.lb = Eigen::VectorXd::Zero(4);
  p.ub = Eigen::VectorXd::Constant(4, kInf);
  requireOptimum(p, -4.681818181);
}

TEST_CASE("HS118: 15 variables, ramping constraints", "[qp][hs]") {
  QPData p(15);
  const double linear[3] = {2.3, 1.7, 2.2}, quadratic[3] = {1e-4, 1e-4, 1.5e-4};
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 3; ++j) {
      p.H(3 * k + j, 3 * k + j) = 2 * quadratic[j];
      p.g(3 * k + j) = linear[j];
    }
  p.C = Eigen::MatrixXd::Zero(17, 15);
  p.lower.resize(17);
  p.upper.resize(17);
  const double ramp[3] = {13, 14, 13};
  int row = 0;
  for (int j = 1; j <= 4; ++j)
    for (int t = 0; t < 3; ++t, ++row) {  // 0 <= x_{3j+t} - x_{3(j-1)+t} + 7 <= ramp
      p.C(row, 3 * j + t) = 1;
      p.C(row, 3 * (j - 1) + t) = -1;
      p.lower(row) = -7;
      p.upper(row) = ramp[t] - 7;
    }
  const double demand[5] = {60, 50, 70, 85, 100};
  for (int k = 0; k < 5; ++k, ++row) {
    p.C.block(row, 3 * k, 1, 3).setOnes();
    p.lower(row) = demand[k];
    p.upper(row) = kInf;
  }
  p.lb = Eigen::VectorXd::Zero(15);
  p.ub.resize(15);
  p.lb.head(3) = vec({8, 43, 3});
  p.ub.head(3) = vec({21, 57, 16});
  for (int k = 1; k < 5; ++k) p.ub.segment(3 * k, 3) = vec({90, 120, 60});
  requireOptimum(p, 664.82045);
}

TEST_CASE("HS268: |D x - d|^2 with five inequalities", "[qp][hs]") {
  QPData p(5);
  const Eigen::MatrixXd D = rows(
      {{-74, 80, 18, -11, -4}, {14, -69, 21, 28, 0}, {66, -72, -5, 7, 1}, {-12, 66, -30, -23, 3}, {3, 8, -7, -4, 1}});
  dbm::test::setLeastSquares(p, D, vec({51, -61, -56, 69, 10}));
  p.C = rows({{-1, -1, -1, -1, -1}, {10, 10, -3, 5, 4}, {-8, 1, -2, -5, 3}, {8, -1, 2, 5, -3}, {-4, -2, 3, -5, 1}});
  p.lower = vec({-5, 20, -40, 11, -30});
  p.upper = Eigen::VectorXd::Constant(5, kInf);
  // Published optimum 0 (x = (1, 2, -1, 3, -4)); the objective is a difference of numbers of
  // order 1e4, so compare to 1e-6 of that scale.
  const double f = solveObjective(p);
  REQUIRE(std::abs(f) <= 1e-6 * 1e4);
}

TEST_CASE("GENHS28: sum (x_i + x_{i+1})^2, eight equalities", "[qp][hs]") {
  QPData p(10);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(9, 10);
  for (int i = 0; i < 9; ++i) R(i, i) = R(i, i + 1) = 1;
  dbm::test::setLeastSquares(p, R, Eigen::VectorXd::Zero(9));
  p.A = Eigen::MatrixXd::Zero(8, 10);
  for (int i = 0; i < 8; ++i) p.A.block(i, i, 1, 3) = rows({{1, 2, 3}});
  p.b = Eigen::VectorXd::Ones(8);
  requireOptimum(p, 0.92717369);
}

TEST_CASE("TAME: (x - y)^2, x + y = 1, x, y >= 0 (singular H)", "[qp][hs]") {
  QPData p(2);
  p.H = rows({{2, -2}, {-2, 2}});
  p.A = rows({{1, 1}});
  p.b = vec({1});
  p.lb = Eigen::VectorXd::Zero(2);
  p.ub = Eigen::VectorXd::Constant(2, kInf);
  requireOptimum(p, 0.0);
}

TEST_CASE("ZECEVIC2: -2x1 - 3x2 + 2x2^2 (singular H)", "[qp][hs]") {
  QPData p(2);
  p.H = rows({{0, 0}, {0, 4}});
  p.g = vec({-2, -3});
  p.C = rows({{1, 1}, {1, 4}});
  p.lower = vec({-kInf, -kInf});
  p.upper = vec({2, 4});
  p.lb = Eigen::VectorXd::Zero(2);
  p.ub = Eigen::VectorXd::Constant(2, 10);
  requireOptimum(p, -4.125);
}
