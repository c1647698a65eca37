// dbm::QPSolver against qpOASES 3.2 (the solver of the DBM paper) on bench_qp's sequences whose
// H, A, C, g and bounds all change every tick: cold (dbm: QPStart::Cold; qpOASES: a full init of
// each problem, redoing everything) and warm (dbm: QPStart::Warm; qpOASES: SQProblem::hotstart
// with the new matrices), interleaved size by size so that both see the same machine load.
// Before timing, main() checks that qpOASES reaches dbm's optimum on every problem timed.
// Built only when qpOASES is found (see benchmarks/CMakeLists.txt).
#include "qp_problems.hpp"

#include <qpOASES.hpp>

#include <cmath>
#include <cstdio>

namespace {

using dbm::bench::kControllerSizes;
using dbm::bench::kSequenceLength;
using Problem = dbm::QPProblem;

// qpOASES's form: lb <= x <= ub, lbA <= A x <= ubA, dense matrices row-major; dbm's equalities
// A x = b become the first rows of A, with lbA = ubA.
struct OasesProblem {
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> H, A;
  Eigen::VectorXd g, lb, ub, lbA, ubA;
};

// The same sequence as dbm's, converted before timing: only the solvers are timed.
std::vector<OasesProblem> toOases(const std::vector<Problem>& seq) {
  std::vector<OasesProblem> out;
  for (const Problem& p : seq) {
    const Eigen::Index n = p.H.rows(), ne = p.A.rows(), m = p.C.rows();
    OasesProblem q{p.H, Eigen::MatrixXd(ne + m, n), p.g, p.lb, p.ub, Eigen::VectorXd(ne + m), Eigen::VectorXd(ne + m)};
    q.A << p.A, p.C;
    q.lbA << p.b, p.lower;
    q.ubA << p.b, p.upper;
    out.push_back(q);
  }
  return out;
}

// qpOASES's MPC preset (= setToFast: no ramping, flipping bounds or drift correction, and the
// homotopy starts with every bound inactive instead of at its lower end). It reaches dbm's
// optimum to 1e-12 on all these problems (checked in main()); setToDefault and setToReliable,
// no more accurate here, take 5-26 times longer cold (3-7 times as many working-set changes)
// and 1.1-2.3 times longer to hotstart.
qpOASES::Options oasesOptions() {
  qpOASES::Options options;
  options.setToMPC();
  options.printLevel = qpOASES::PL_NONE;
  return options;
}

// One SQProblem (it can both init and hotstart with new matrices); H is known to be definite.
class Oases {
 public:
  Oases(int n, int nc) : qp_(n, nc, qpOASES::HST_POSDEF) { qp_.setOptions(oasesOptions()); }

  // Working-set changes of a solve (init resets and starts from scratch; hotstart from the last
  // solution and working set), or -1 on failure.
  int solve(const OasesProblem& p, bool hotstart) {
    int nWSR = 10000;  // a cap never reached here
    const qpOASES::returnValue r = hotstart ? qp_.hotstart(p.H.data(), p.g.data(), p.A.data(), p.lb.data(), p.ub.data(),
                                                           p.lbA.data(), p.ubA.data(), nWSR)
                                            : qp_.init(p.H.data(), p.g.data(), p.A.data(), p.lb.data(), p.ub.data(),
                                                       p.lbA.data(), p.ubA.data(), nWSR);
    return r == qpOASES::SUCCESSFUL_RETURN ? nWSR : -1;
  }
  double objective() const { return qp_.getObjVal(); }

 private:
  qpOASES::SQProblem qp_;
};

// As dbm::bench::solveSequence: one solve of the first problem, then the sequence round and round.
void oasesSequence(benchmark::State& state, bool hotstart) {
  const int n = static_cast<int>(state.range(0)), ne = static_cast<int>(state.range(1)),
            m = static_cast<int>(state.range(2));
  const std::vector<OasesProblem> seq = toOases(dbm::bench::makeSequence(n, ne, m, kSequenceLength, true));
  Oases solver(n, ne + m);
  solver.solve(seq.front(), false);
  std::size_t k = 0;
  long iterations = 0, solves = 0;
  for (auto _ : state) {
    const int it = solver.solve(seq[k], hotstart);
    k = (k + 1) % seq.size();
    if (it < 0) state.SkipWithError("qpOASES failed");
    benchmark::DoNotOptimize(it);
    iterations += it;
    ++solves;
  }
  state.counters["iterations"] = static_cast<double>(iterations) / std::max(1L, solves);
}

// Timings compare like with like only if qpOASES, cold and along the hotstart chain (twice
// round, as the benchmarks cycle), reaches dbm's objective to 1e-6 relative on every problem.
bool sameOptima() {
  for (const auto& s : kControllerSizes) {
    const int n = s[0], ne = s[1], m = s[2];
    const std::vector<Problem> seq = dbm::bench::makeSequence(n, ne, m, kSequenceLength, true);
    const std::vector<OasesProblem> oseq = toOases(seq);
    dbm::QPSolver ours(n, ne, m);
    Oases cold(n, ne + m), hot(n, ne + m);
    hot.solve(oseq.front(), false);
    double coldGap = 0, hotGap = 0;
    for (int k = 0; k < 2 * kSequenceLength; ++k) {
      const Problem& p = seq[k % kSequenceLength];
      const OasesProblem& q = oseq[k % kSequenceLength];
      const dbm::QPResult& r = ours.solve(p, dbm::QPChange::All);
      const double scale = std::max(1.0, std::abs(r.objective));
      const bool solved = r.status == dbm::QPStatus::Optimal && cold.solve(q, false) >= 0 && hot.solve(q, true) >= 0;
      coldGap = solved ? std::max(coldGap, std::abs(cold.objective() - r.objective) / scale) : INFINITY;
      hotGap = solved ? std::max(hotGap, std::abs(hot.objective() - r.objective) / scale) : INFINITY;
    }
    std::printf(
        "qpOASES vs dbm, n=%d n_eq=%d n_ineq=%d: largest relative objective difference %.1e cold, "
        "%.1e hotstart\n",
        n, ne, m, coldGap, hotGap);
    if (!(std::max(coldGap, hotGap) <= 1e-6)) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!sameOptima()) {
    std::printf("qpOASES does not reach dbm's optima: no timings\n");
    return 1;
  }
  for (const auto& s : kControllerSizes) {
    const auto add = [&](const char* name, void (*fn)(benchmark::State&)) {
      benchmark::RegisterBenchmark(name, fn)->Args({s[0], s[1], s[2]})->Apply(dbm::bench::reportSettings);
    };
    add("BM_QPColdNewMatrices", [](benchmark::State& st) { dbm::bench::solveSequence(st, false, true); });
    add("BM_qpOASESColdNewMatrices", [](benchmark::State& st) { oasesSequence(st, false); });
    add("BM_QPWarmNewMatrices", [](benchmark::State& st) { dbm::bench::solveSequence(st, true, true); });
    add("BM_qpOASESHotstartNewMatrices", [](benchmark::State& st) { oasesSequence(st, true); });
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
