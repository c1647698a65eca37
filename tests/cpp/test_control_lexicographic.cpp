// Lexicographic optimality: every level's residual equals that of a naive cascade built on
// hierarchy()'s matrices alone (level 0's solutions from an SVD, explicit slacks for every
// inequality row, one QP per level solved from scratch by proximal-point steps, the levels above
// held at their optimum), and a lower level never changes a higher one.
#include <catch2/catch.hpp>

#include <dbm/control.hpp>
#include <dbm/qp/solver.hpp>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>

#include "control_test_helpers.hpp"

using namespace dbm;
using dbm::control::HierarchyLevel;
using dbm::control::WholeBodyController;

namespace {

double levelResidual(const HierarchyLevel& level, const Eigen::VectorXd& x) {
  const Eigen::VectorXd cx = level.C * x;
  const Eigen::ArrayXd over = (cx - level.upper).cwiseMax(0.0), under = (level.lower - cx).cwiseMax(0.0);
  return (level.A * x - level.b).squaredNorm() + over.square().sum() + under.square().sum();
}

// Level 0's solutions x = x0 + N z, from an SVD of its matrix (not the controller's QR).
struct LevelZeroBasis {
  Eigen::VectorXd x0;
  Eigen::MatrixXd N;
};

LevelZeroBasis levelZeroBasis(const HierarchyLevel& level) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(level.A, Eigen::ComputeThinU | Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  int rank = 0;
  while (rank < s.size() && s[rank] > 1e-10 * s[0]) ++rank;
  const int nx = static_cast<int>(level.A.cols());
  return {svd.solve(level.b), svd.matrixV().rightCols(nx - rank)};
}

// One level's QP over [z; w]: min |Az z - bz|^2 + |w|^2 with Cz z - w <= uz, Cz z + w >= lz,
// w >= 0 and the held rows. The objective is only semi-definite in z: proximal-point steps
// min f + rho/2 |z - z_c|^2, z_c the previous step's z, each strictly convex, with rho falling
// tenfold per step from 1e-3 to 1e-10 of the objective's scale (robust first steps, exact last
// ones), until Az z and w (all the residual depends on) stop moving. Returns [z; w].
Eigen::VectorXd proximalLevel(const Eigen::MatrixXd& Az, const Eigen::VectorXd& bz, const Eigen::MatrixXd& Cz,
                              const Eigen::VectorXd& lz, const Eigen::VectorXd& uz, const Eigen::MatrixXd& heldA,
                              const Eigen::VectorXd& heldB, const Eigen::MatrixXd& heldC,
                              const Eigen::VectorXd& heldLower, const Eigen::VectorXd& heldUpper,
                              const Eigen::VectorXd& start, const std::string& name) {
  const int nz = static_cast<int>(Az.cols()), m = static_cast<int>(Cz.rows()), n = nz + m;
  const int hc = static_cast<int>(heldC.rows());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  H.topLeftCorner(nz, nz) = Az.transpose() * Az;
  H.bottomRightCorner(m, m).setIdentity();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  g.head(nz) = -Az.transpose() * bz;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(heldA.rows(), n);
  A.leftCols(nz) = heldA;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(hc + 2 * m, n);
  Eigen::VectorXd lower(hc + 2 * m), upper(hc + 2 * m);
  C.topLeftCorner(hc, nz) = heldC;
  lower.head(hc) = heldLower;
  upper.head(hc) = heldUpper;
  C.block(hc, 0, m, nz) = Cz;
  C.block(hc, nz, m, m) = -Eigen::MatrixXd::Identity(m, m);
  lower.segment(hc, m).setConstant(-kInf);
  upper.segment(hc, m) = uz;
  C.block(hc + m, 0, m, nz) = Cz;
  C.block(hc + m, nz, m, m).setIdentity();
  lower.tail(m) = lz;
  upper.tail(m).setConstant(kInf);
  Eigen::VectorXd lb = Eigen::VectorXd::Constant(n, -kInf), ub = Eigen::VectorXd::Constant(n, kInf);
  lb.tail(m).setZero();

  QPProblem problem(n, static_cast<int>(A.rows()), static_cast<int>(C.rows()));
  problem.A = A;
  problem.b = heldB;
  problem.C = C;
  problem.lower = lower;
  problem.upper = upper;
  problem.lb = lb;
  problem.ub = ub;
  const double scaleH = std::max(1.0, H.diagonal().maxCoeff());
  QPSettings settings;
  settings.least_violation = false;
  QPSolver solver(n, static_cast<int>(A.rows()), static_cast<int>(C.rows()), settings);
  Eigen::VectorXd centre = start, slack = Eigen::VectorXd::Zero(m), gk = g, answer;
  Eigen::MatrixXd Hk = H;
  double rho = 1e-3 * scaleH, floor = 1e-10 * scaleH;
  for (int step = 0; step < 3000; ++step) {
    Hk.topLeftCorner(nz, nz) = H.topLeftCorner(nz, nz);
    Hk.topLeftCorner(nz, nz).diagonal().array() += rho;
    gk.head(nz) = g.head(nz) - rho * centre;
    problem.H = Hk;
    problem.g = gk;
    const QPResult* r = &solver.solve(problem, QPChange::All, step == 0 ? QPStart::Cold : QPStart::Warm);
    if (r->status == QPStatus::Infeasible) {
      // The solver can misjudge these degenerate problems (many rows tight) infeasible when rho
      // is small: try once more from scratch, else go on with a larger rho (slower, as exact).
      solver = QPSolver(n, static_cast<int>(A.rows()), static_cast<int>(C.rows()), settings);
      r = &solver.solve(problem, QPChange::All);
      if (r->status == QPStatus::Infeasible) {  // and from the rows tight at the last feasible point
        Eigen::VectorXd z0(n);
        z0.head(nz) = centre;
        z0.tail(m) = (Cz * centre - uz).cwiseMax(lz - Cz * centre).cwiseMax(0.0);
        solver.setInitialPoint(z0, problem);
        r = &solver.solve(problem, QPChange::All, QPStart::Warm);
      }
      if (r->status == QPStatus::Infeasible && rho < scaleH) {
        floor = rho = 10.0 * rho;
        continue;
      }
    }
    if (r->status != QPStatus::Optimal)
      FAIL("naive cascade, level " << name << ", proximal step " << step << ": " << toString(r->status));
    answer = r->x;
    const Eigen::VectorXd moved = answer.head(nz) - centre;
    const double slackMoved = (answer.tail(m) - slack).norm();
    centre = answer.head(nz);
    slack = answer.tail(m);
    const double scale = (Az * centre).norm() + bz.norm() + slack.norm();
    if (rho <= floor && ((Az * moved).norm() + slackMoved <= 1e-12 * scale || !(scale > 0.0))) break;
    rho = std::max(0.1 * rho, floor);
  }
  return answer;
}

// Level k: min residual_k over the answers that keep level 0 and every level above at their
// optimum: A_j x = A_j x_j* and C_j x within its bounds widened by the optimal slack w_j*.
std::vector<double> naiveCascade(const std::vector<HierarchyLevel>& levels) {
  const LevelZeroBasis basis = levelZeroBasis(levels[0]);
  const Eigen::MatrixXd& N = basis.N;
  const int nz = static_cast<int>(N.cols());
  Eigen::MatrixXd heldA(0, nz), heldC(0, nz);
  Eigen::VectorXd heldB(0), heldLower(0), heldUpper(0), z = Eigen::VectorXd::Zero(nz);
  std::vector<double> residuals;
  for (std::size_t k = 1; k < levels.size(); ++k) {
    const HierarchyLevel& L = levels[k];
    const Eigen::MatrixXd Az = L.A * N, Cz = L.C * N;
    const Eigen::VectorXd bz = L.b - L.A * basis.x0, cx0 = L.C * basis.x0;
    const Eigen::VectorXd lz = L.lower - cx0, uz = L.upper - cx0;
    const Eigen::VectorXd answer =
        proximalLevel(Az, bz, Cz, lz, uz, heldA, heldB, heldC, heldLower, heldUpper, z, L.name);
    z = answer.head(nz);
    residuals.push_back(levelResidual(L, basis.x0 + N * z));
    // Hold this level at its optimum from now on: Az z = Az z*, the held rows kept as an
    // orthonormal basis of their span (a task that level 0 already decides, such as a contact
    // frame's acceleration, would otherwise repeat rows), and its rows widened by the optimal
    // slack and, against rounding, by 2e-9 (the solver holds rows to 1e-9).
    Eigen::MatrixXd stacked(heldA.rows() + Az.rows(), nz);
    stacked << heldA, Az;
    if (stacked.rows() > 0) {
      Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(stacked.transpose());
      qr.setThreshold(1e-12);
      heldA = Eigen::MatrixXd(qr.householderQ()).leftCols(qr.rank()).transpose();
      heldB = heldA * z;
    }
    Eigen::VectorXd w = answer.tail(Cz.rows());
    for (Eigen::Index i = 0; i < w.size(); ++i) w[i] = (w[i] > 1e-9 ? w[i] : 0.0) + 2e-9;
    const Eigen::MatrixXd C2 = heldC;
    const Eigen::VectorXd l2 = heldLower, u2 = heldUpper;
    heldC.resize(C2.rows() + Cz.rows(), nz);
    heldC << C2, Cz;
    heldLower.resize(heldC.rows());
    heldUpper.resize(heldC.rows());
    heldLower << l2, lz - w;
    heldUpper << u2, uz + w;
  }
  return residuals;
}

// Random targets around the benchmark's levels; some saturate the torques, some make the
// torque limits themselves unattainable.
std::vector<control::Level> randomTasks(const Model& model, std::mt19937& rng, int variant) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<control::Level> levels = test::benchmarkTasks(model);
  auto& torque = std::get<control::TorqueLimits>(levels[0].tasks[0]);
  auto& com = std::get<control::ComTask>(levels[2].tasks[0]);
  auto& hand = std::get<control::FrameTask>(levels[3].tasks[0]);
  auto& posture = std::get<control::PostureTask>(levels[5].tasks[0]);
  const double reach = variant == 1 ? 6.0 : 2.0;  // 6 m/s^2 saturates the torques
  com.acceleration = reach * Eigen::Vector3d(u(rng), u(rng), u(rng));
  hand.acceleration = reach * Eigen::Vector3d(u(rng), u(rng), u(rng));
  for (int i = 7; i < model.nq; ++i) posture.target[i] += 0.3 * u(rng);
  if (variant == 2) torque.limit = 0.3 * model.effort_limit.tail(model.nv - 6);
  if (variant == 3) torque.limit = Eigen::VectorXd::Constant(model.nv - 6, 8.0);  // below gravity's needs
  return levels;
}

void compareWithNaiveCascade(int ticks, unsigned seed) {
  const Model& model = test::humanoidModel();
  std::mt19937 rng(seed);
  for (int t = 0; t < ticks; ++t) {
    const int contacts = 2 + t % 3, variant = t % 4;
    WholeBodyController ctrl(model);
    test::addStandardContacts(ctrl, contacts, 4);
    ctrl.setTasks(randomTasks(model, rng, variant));
    Eigen::VectorXd q, v;
    test::randomStandingState(model, rng, 0.1, q, v);
    const control::ControlOutput& out = ctrl.compute(q, v);
    const auto levels = ctrl.hierarchy(q, v);
    REQUIRE(levels.size() == out.levels.size() + 1);
    INFO("tick " << t << ", " << contacts << " contacts, variant " << variant);
    const std::vector<double> naive = naiveCascade(levels);
    for (std::size_t k = 0; k < naive.size(); ++k) {
      INFO("level " << out.levels[k].name << ": controller " << out.levels[k].residual << ", naive " << naive[k]
                    << ", difference " << out.levels[k].residual - naive[k]);
      CHECK(out.levels[k].residual == Approx(levelResidual(levels[k + 1], out.x)).epsilon(1e-12).margin(1e-15));
      CHECK(std::abs(out.levels[k].residual - naive[k]) <= 1e-6 * std::max(out.levels[k].residual, naive[k]) + 1e-9);
    }
  }
}

}  // namespace

TEST_CASE("every level's residual equals the naive cascade's", "[control][lexicographic]") {
  compareWithNaiveCascade(4, 77);
}

TEST_CASE("every level's residual equals the naive cascade's, many ticks", "[control][lexicographic][slow]") {
  compareWithNaiveCascade(40, 1313);
}
