// The whole-body controller's full tick (dynamics, composite DBM, levels, solves) along a 1 kHz
// closed-loop trajectory (warm: each tick starts from the previous one's active sets), on the
// standing humanoid of examples/standing_humanoid.hpp, and a naive cascade of the project's own
// QPSolver on the very levels the controller exports (hierarchy()), for comparison.
//
// The issue's case is m = 8, 2 feet + 2 point hands, six levels: BM_ControlTick/m:8/feet:2/hands:2/levels:6.
// Variants: m = 4 and 12; 1-4 contacts (1: the left sole alone, the legs leaning over it);
// 2-6 levels (the first k of torque limits, stability, CoM, hand, trunk, posture).
//
// Every benchmark iteration is one tick (manual time: the tick alone, not the integration);
// the counters give the median, p99 and max of the ticks in microseconds.
#include "../examples/standing_humanoid.hpp"

#include <benchmark/benchmark.h>
#include <dbm/qp/solver.hpp>

#include <algorithm>
#include <chrono>
#include <map>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace {

namespace ctl = dbm::control;
constexpr int kTicks = 2000;  // 2 s at 1 kHz
constexpr double kDt = 1e-3;

const dbm::Model& humanoid() {
  static const dbm::Model model = dbm::Model::humanoid();
  return model;
}

standing::Scene sceneOf(const benchmark::State& state) {
  standing::Scene scene;
  scene.faces = static_cast<int>(state.range(0));
  scene.feet = static_cast<int>(state.range(1));
  scene.hands = static_cast<int>(state.range(2));
  scene.levels = static_cast<int>(state.range(3));
  return scene;
}

// The states of one closed loop of the scene with all six levels (fewer would let the robot
// fall: the variants with fewer levels are timed on these states): kTicks ticks of the CoM sway,
// integrated.
struct Trajectory {
  std::vector<Eigen::VectorXd> q, v;
  Eigen::Vector3d com_center;
  std::string error;  ///< why the loop could not be recorded (it diverged), if it could not
};

const Trajectory& trajectory(standing::Scene scene) {
  scene.levels = 6;
  static std::map<std::tuple<int, int, int>, Trajectory> cache;
  const auto key = std::make_tuple(scene.faces, scene.feet, scene.hands);
  auto found = cache.find(key);
  if (found != cache.end()) return found->second;
  const dbm::Model& model = humanoid();
  Trajectory t;
  Eigen::VectorXd q = standing::configuration(model, scene), v = Eigen::VectorXd::Zero(model.nv);
  ctl::WholeBodyController ctrl = standing::controller(model, q, scene);
  dbm::Data data(model);
  t.com_center = dbm::computeCenterOfMass(model, data, q);
  const standing::ComSway sway{t.com_center, 0.03, 0.5};
  standing::Integrator integrator(model, kDt);
  for (int k = 0; k < kTicks && t.error.empty(); ++k) {
    t.q.push_back(q);
    t.v.push_back(v);
    sway.apply(k * kDt, ctrl.task<ctl::ComTask>("com"));
    try {
      integrator.step(ctrl.compute(q, v).qdd, q, v);
    } catch (const std::exception& e) {
      t.error = "the closed loop diverged at tick " + std::to_string(k) + ": " + e.what();
    }
  }
  return cache.emplace(key, std::move(t)).first->second;
}

// Median, p99 and max of the per-tick times, as counters in microseconds.
void reportTicks(benchmark::State& state, std::vector<double>& seconds) {
  std::sort(seconds.begin(), seconds.end());
  const auto at = [&](double share) {
    return 1e6 * seconds[std::min(seconds.size() - 1, static_cast<std::size_t>(share * seconds.size()))];
  };
  state.counters["median_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = 1e6 * seconds.back();
}

void BM_ControlTick(benchmark::State& state) {
  const standing::Scene scene = sceneOf(state);
  const Trajectory& t = trajectory(scene);
  if (!t.error.empty()) {
    state.SkipWithError(t.error.c_str());
    return;
  }
  const dbm::Model& model = humanoid();
  ctl::WholeBodyController ctrl = standing::controller(model, t.q[0], scene);
  const standing::ComSway sway{t.com_center, 0.03, 0.5};
  ctl::ComTask* com = scene.levels >= 3 ? &ctrl.task<ctl::ComTask>("com") : nullptr;
  ctrl.compute(t.q[0], t.v[0]);  // the first tick after setup sizes the workspaces (cold): not counted
  std::vector<double> seconds;
  seconds.reserve(kTicks);
  int k = 0, unsatisfied = 0;
  for (auto _ : state) {
    if (com) sway.apply(k * kDt, *com);
    const auto start = std::chrono::steady_clock::now();
    const ctl::ControlOutput& out = ctrl.compute(t.q[k], t.v[k]);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.SetIterationTime(elapsed);
    seconds.push_back(elapsed);
    unsatisfied += !out.levels[std::min<std::size_t>(1, out.levels.size() - 1)].satisfied;
    k = (k + 1) % kTicks;
  }
  reportTicks(state, seconds);
  state.counters["unstable_ticks"] = unsatisfied;  // ticks whose contact stability level was not met
  state.counters["x"] = ctrl.accelerationSize() + ctrl.torqueSize() + ctrl.wrenchSize();
}

// ---- a naive cascade of QPSolver solves on the exported levels -------------------------------
//
// Level k on z = [x; w] (w: one slack per inequality row of the level):
//   min |A_k x - b_k|^2 + |w|^2 + eps_k R(x)   (R(x) = |tau|^2 + force_weight |F_ext|^2, the
//                                               controller's tie-break, which makes it strictly
//                                               convex on level 0's solutions)
//   s.t. level 0, A_j x = A_j x_j* for every level j above (their optimal images),
//        the inequalities of the levels above widened by their optimal slacks,
//        lower_k - w <= C_k x <= upper_k + w, w >= 0,
// then min R(x) under all of them. One QPSolver per level, warm-started from its previous tick.
// This is Algorithm 1's cascade without its reductions: every QP is on all of x (plus slacks)
// with every equality of the levels above, where the controller works in level 0's null space,
// folds each level's directions into a basis, and solves no slack problem for inequalities that
// can hold.
class NaiveCascade {
 public:
  explicit NaiveCascade(double force_weight) : force_weight_(force_weight) {}

  // The cascade on one tick's levels; returns the residuals of the task levels.
  const std::vector<double>& solve(const std::vector<ctl::HierarchyLevel>& levels, int nv, int ntau) {
    const int n = static_cast<int>(levels[0].A.cols());
    if (solvers_.empty()) size(levels, n);
    Eigen::Index eq = levels[0].A.rows(), ineq = 0;
    eqA_.topRows(eq) = levels[0].A;
    eqb_.head(eq) = levels[0].b;
    residuals_.clear();
    for (std::size_t k = 1; k <= levels.size(); ++k) {
      const bool tie_break = k == levels.size();
      const ctl::HierarchyLevel* L = tie_break ? nullptr : &levels[k];
      const int nw = L ? static_cast<int>(L->C.rows()) : 0, nz = n + nw;
      const double a2 = L ? std::max(1.0, L->A.squaredNorm()) : 1.0;
      const double eps = tie_break ? 1.0 : 1e-9 * a2;
      Eigen::MatrixXd& H = H_[k - 1];
      Eigen::VectorXd& g = g_[k - 1];
      H.setZero();
      g.setZero();
      if (L && L->A.rows() > 0) {
        H.topLeftCorner(n, n).noalias() = 2.0 * L->A.transpose() * L->A;
        g.head(n).noalias() = -2.0 * L->A.transpose() * L->b;
      }
      H.diagonal().segment(nv, ntau).array() += 2.0 * eps;
      H.diagonal().segment(nv + ntau, n - nv - ntau).array() += 2.0 * eps * force_weight_;
      H.diagonal().tail(nw).array() += 2.0;
      // constraints on z: the levels above (slack columns zero), then this level's two sides
      Eigen::MatrixXd& A = A_[k - 1];
      Eigen::MatrixXd& C = C_[k - 1];
      A.setZero();
      C.setZero();
      A.topLeftCorner(eq, n) = eqA_.topRows(eq);
      C.topLeftCorner(ineq, n) = heldC_.topRows(ineq);
      Eigen::VectorXd& lo = lo_[k - 1];
      Eigen::VectorXd& up = up_[k - 1];
      lo.head(ineq) = heldLo_.head(ineq);
      up.head(ineq) = heldUp_.head(ineq);
      if (nw > 0) {
        C.block(ineq, 0, nw, n) = L->C;
        C.block(ineq, n, nw, nw).setIdentity();  // C x + w >= lower
        lo.segment(ineq, nw) = L->lower;
        up.segment(ineq, nw).setConstant(dbm::kInf);
        C.block(ineq + nw, 0, nw, n) = L->C;
        C.block(ineq + nw, n, nw, nw) = -Eigen::MatrixXd::Identity(nw, nw);  // C x - w <= upper
        lo.segment(ineq + nw, nw).setConstant(-dbm::kInf);
        up.segment(ineq + nw, nw) = L->upper;
      }
      Eigen::VectorXd& lb = lb_[k - 1];
      lb.head(n).setConstant(-dbm::kInf);
      lb.tail(nw).setZero();
      const Eigen::Index rows_in = ineq + 2 * nw;
      dbm::QPProblem& problem = problems_[k - 1];
      if (problem.variables() != nz || problem.equalities() != eq || problem.inequalities() != rows_in)
        problem = dbm::QPProblem(static_cast<int>(nz), static_cast<int>(eq), static_cast<int>(rows_in));
      problem.H = H.topLeftCorner(nz, nz);
      problem.g = g.head(nz);
      problem.A = A.topLeftCorner(eq, nz);
      problem.b = eqb_.head(eq);
      problem.C = C.topLeftCorner(rows_in, nz);
      problem.lower = lo.head(rows_in);
      problem.upper = up.head(rows_in);
      problem.lb = lb.head(nz);
      problem.ub = ub_[k - 1].head(nz);
      const dbm::QPResult& r = solvers_[k - 1].solve(problem, dbm::QPChange::All, dbm::QPStart::Warm);
      if (r.status != dbm::QPStatus::Optimal) throw std::runtime_error("naive cascade: a level's QP failed");
      if (tie_break) break;
      const Eigen::VectorXd x = r.x.head(n);
      const Eigen::VectorXd w = r.x.tail(nw);
      residuals_.push_back((L->A * x - L->b).squaredNorm() + w.squaredNorm());
      // hold this level: its image A x*, and its rows widened by the slacks
      const Eigen::Index na = L->A.rows();
      eqA_.middleRows(eq, na) = L->A;
      eqb_.segment(eq, na) = L->A * x;
      eq += na;
      heldC_.middleRows(ineq, nw) = L->C;
      const Eigen::VectorXd margin = 1e-9 * (Eigen::VectorXd::Ones(nw) + (L->C * x).cwiseAbs());
      heldLo_.segment(ineq, nw) = L->lower - w - margin;
      heldUp_.segment(ineq, nw) = L->upper + w + margin;
      ineq += nw;
    }
    return residuals_;
  }

 private:
  void size(const std::vector<ctl::HierarchyLevel>& levels, int n) {
    Eigen::Index eq = 0, ineq = 0;
    for (const auto& L : levels) eq += L.A.rows(), ineq += L.C.rows();
    eqA_.resize(eq, n);
    eqb_.resize(eq);
    heldC_.resize(ineq, n);
    heldLo_.resize(ineq);
    heldUp_.resize(ineq);
    Eigen::Index above_eq = levels[0].A.rows(), above_ineq = 0;
    for (std::size_t k = 1; k <= levels.size(); ++k) {
      const int nw = k < levels.size() ? static_cast<int>(levels[k].C.rows()) : 0, nz = n + nw;
      const Eigen::Index rows = above_ineq + 2 * nw;
      dbm::QPSettings settings;
      settings.least_violation = false;  // the slacks are explicit
      solvers_.emplace_back(nz, static_cast<int>(above_eq), static_cast<int>(rows), settings);
      problems_.emplace_back(nz, static_cast<int>(above_eq), static_cast<int>(rows));
      H_.emplace_back(nz, nz);
      g_.emplace_back(nz);
      A_.emplace_back(above_eq, nz);
      C_.emplace_back(rows, nz);
      lo_.emplace_back(rows);
      up_.emplace_back(rows);
      lb_.emplace_back(nz);
      ub_.emplace_back(Eigen::VectorXd::Constant(nz, dbm::kInf));
      if (k < levels.size()) above_eq += levels[k].A.rows(), above_ineq += nw;
    }
  }

  double force_weight_;
  std::vector<dbm::QPSolver> solvers_;
  std::vector<dbm::QPProblem> problems_;  // one per level, reshaped only when its rows change
  std::vector<Eigen::MatrixXd> H_, A_, C_;
  std::vector<Eigen::VectorXd> g_, lo_, up_, lb_, ub_;
  Eigen::MatrixXd eqA_, heldC_;
  Eigen::VectorXd eqb_, heldLo_, heldUp_;
  std::vector<double> residuals_;
};

void BM_OwnQpCascade(benchmark::State& state) {
  const standing::Scene scene = sceneOf(state);
  const Trajectory& t = trajectory(scene);
  if (!t.error.empty()) {
    state.SkipWithError(t.error.c_str());
    return;
  }
  const dbm::Model& model = humanoid();
  ctl::WholeBodyController ctrl = standing::controller(model, t.q[0], scene);
  const standing::ComSway sway{t.com_center, 0.03, 0.5};
  ctl::ComTask* com = scene.levels >= 3 ? &ctrl.task<ctl::ComTask>("com") : nullptr;
  NaiveCascade cascade(ctrl.settings().force_weight);
  cascade.solve(ctrl.hierarchy(t.q[0], t.v[0]), ctrl.accelerationSize(), ctrl.torqueSize());  // sizes it: not counted
  std::vector<double> seconds;
  seconds.reserve(kTicks);
  double worst_gap = 0.0;  // the cascade's residuals against the controller's, relative
  int k = 0;
  for (auto _ : state) {
    if (com) sway.apply(k * kDt, *com);
    const std::vector<ctl::HierarchyLevel> levels = ctrl.hierarchy(t.q[k], t.v[k]);  // not timed
    const auto start = std::chrono::steady_clock::now();
    const std::vector<double>& residuals = cascade.solve(levels, ctrl.accelerationSize(), ctrl.torqueSize());
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.SetIterationTime(elapsed);
    seconds.push_back(elapsed);
    if (k % 100 == 0) {  // now and then, the controller's own answer on the same tick (not timed)
      const ctl::ControlOutput& out = ctrl.compute(t.q[k], t.v[k]);
      for (std::size_t i = 0; i < residuals.size(); ++i)
        worst_gap = std::max(worst_gap,
                             std::abs(residuals[i] - out.levels[i].residual) / std::max(1.0, out.levels[i].residual));
    }
    k = (k + 1) % kTicks;
  }
  reportTicks(state, seconds);
  state.counters["residual_gap"] = worst_gap;
}

void issueCase(benchmark::internal::Benchmark* b) {
  b->ArgNames({"m", "feet", "hands", "levels"})->UseManualTime()->Iterations(kTicks)->Unit(benchmark::kMicrosecond);
}

void variants(benchmark::internal::Benchmark* b) {
  issueCase(b);
  b->Args({8, 2, 2, 6});                                          // the issue's case
  b->Args({4, 2, 2, 6})->Args({12, 2, 2, 6});                     // pyramid faces
  b->Args({8, 1, 0, 6})->Args({8, 2, 0, 6})->Args({8, 2, 1, 6});  // 1, 2, 3 contacts (4: above)
  for (int levels = 2; levels <= 5; ++levels) b->Args({8, 2, 2, levels});
}

}  // namespace

BENCHMARK(BM_ControlTick)->Apply(variants);
BENCHMARK(BM_OwnQpCascade)->Apply(issueCase)->Args({8, 2, 2, 6})->Args({4, 2, 2, 6});

BENCHMARK_MAIN();
