// The posture generator on the stances of section 5 (the ramp's seven phases, the slope's start
// and first step), cold (from the reference moved onto the targets) and warm (from the previous
// stance's posture, as along a plan), with Ipopt's iterations as a counter; and the section 5.2
// planner: a whole plan of 8 steps, and its time per step.
//   build/release/benchmarks/bench_planning --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The SLSQP peer on the same problems is benchmarks/compare_planning.py.
#include <benchmark/benchmark.h>

#include <dbm/planning.hpp>

#include <string>
#include <vector>

namespace {

using dbm::planning::PostureGenerator;
using dbm::planning::PostureRequest;
using dbm::planning::PostureResult;

const dbm::Model& humanoid() {
  static const dbm::Model model = dbm::Model::humanoid();
  return model;
}

// A stance of section 5 and the one before it (for warm starts).
struct Case {
  std::string name;
  std::vector<dbm::planning::ContactTarget> before, stance;
  Eigen::VectorXd reference;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  const auto ramp = dbm::planning::rampScene(humanoid());
  auto before = ramp.start;
  for (std::size_t i = 0; i < ramp.phases.size(); ++i) {
    out.push_back({"ramp" + std::to_string(i + 1), before, ramp.phases[i].contacts, ramp.options.reference});
    before = ramp.phases[i].contacts;
  }
  const auto slope = dbm::planning::slopeScene(humanoid(), 0.2);
  auto step = slope.start;
  step[3].position.y() -= slope.stride;  // the first step: the right hand onto the patch
  out.push_back({"slope_start", slope.start, slope.start, slope.options.reference});
  out.push_back({"slope_step", slope.start, step, slope.options.reference});
  return out;
}

void report(benchmark::State& state, const PostureResult& r) {
  state.counters["iterations"] = r.iterations;
  if (!r.success) state.SkipWithError(("no posture: " + r.reason).c_str());
}

void BM_PostureCold(benchmark::State& state, const Case& c) {
  PostureGenerator generator(humanoid());
  PostureRequest request;
  request.contacts = c.stance;
  request.reference = c.reference;
  PostureResult r;
  for (auto _ : state) r = generator.solve(request);
  report(state, r);
}

void BM_PostureWarm(benchmark::State& state, const Case& c) {
  PostureGenerator generator(humanoid());
  PostureRequest previous;
  previous.contacts = c.before;
  previous.reference = c.reference;
  const PostureResult start = generator.solve(previous);
  if (!start.success) {
    state.SkipWithError("no posture for the previous stance");
    return;
  }
  previous.q_init = start.q;
  PostureRequest request;
  request.contacts = c.stance;
  request.reference = c.reference;
  request.q_init = start.q;
  PostureResult r;
  for (auto _ : state) {
    // Untimed: the previous stance solved again from its own posture, so that the timed solve
    // starts, as along a plan, from it (and from its multipliers when the layout is the same).
    state.PauseTiming();
    generator.solve(previous);
    state.ResumeTiming();
    r = generator.solve(request);
  }
  report(state, r);
}

void BM_SlopePlan(benchmark::State& state) {
  auto scene = dbm::planning::slopeScene(humanoid(), 0.2);
  scene.steps = static_cast<int>(state.range(0));
  dbm::planning::ContactPlan plan;
  for (auto _ : state) plan = scene.plan(humanoid());
  if (!plan.complete) state.SkipWithError(("incomplete plan: " + plan.reason).c_str());
  state.counters["per_step"] =
      benchmark::Counter(static_cast<double>(plan.steps.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

const bool registered = [] {
  for (const Case& c : cases()) {
    benchmark::RegisterBenchmark(("BM_PostureCold/" + c.name).c_str(), BM_PostureCold, c)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_PostureWarm/" + c.name).c_str(), BM_PostureWarm, c)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("BM_SlopePlan", BM_SlopePlan)->Arg(8)->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
