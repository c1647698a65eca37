// MotionChecker::check on two stances: flat double support (2 feet) and the slope-and-ledge stance
// of section 5.2 (2 feet + 2 hands), warm (consecutive ticks with a drifting CoM acceleration,
// the per-tick use) and cold (every call from the equalities alone). Also the CoM-offset QP.
#include <benchmark/benchmark.h>

#include <dbm/feasibility.hpp>

#include <Eigen/Geometry>
#include <cmath>

namespace {

dbm::Contact sole(double mu) {
  dbm::MatrixX2d corners(4, 2);
  corners << 0.11, 0.05, -0.11, 0.05, -0.11, -0.05, 0.11, -0.05;
  return dbm::Contact::surface(corners, dbm::FrictionCone::typeA(mu, 4));
}

dbm::Stance twoFeet() {
  dbm::Stance s;
  const dbm::Contact foot = sole(0.5);
  s.add("left_foot", foot, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0.1, 0));
  s.add("right_foot", foot, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, -0.1, 0));
  return s;
}

// As in tests/cpp/test_feasibility.cpp: feet on a 45-degree slope (mu 0.8), hands on a ledge.
dbm::Stance feetAndHands() {
  dbm::Stance s;
  const dbm::Contact foot = sole(0.8);
  const Eigen::Matrix3d onSlope = Eigen::AngleAxisd(-M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  s.add("left_foot", foot, onSlope, Eigen::Vector3d(0, 0.1, 0));
  s.add("right_foot", foot, onSlope, Eigen::Vector3d(0, -0.1, 0));
  s.add("left_hand", dbm::Contact::point(dbm::FrictionCone::typeA(1.0, 4)), Eigen::Matrix3d::Identity(),
        Eigen::Vector3d(0.45, 0.3, 0.9));
  s.add("right_hand", dbm::Contact::point(dbm::FrictionCone::typeA(0.2, 4)), Eigen::Matrix3d::Identity(),
        Eigen::Vector3d(0.45, -0.3, 0.9));
  return s;
}

dbm::MotionDemand demandFor(bool hands) {
  dbm::MotionDemand d;
  d.mass = 70.0;
  d.com = hands ? Eigen::Vector3d(0.15, 0, 0.75) : Eigen::Vector3d(0, 0, 0.9);
  return d;
}

void runCheck(benchmark::State& state, bool hands, bool warm) {
  dbm::MotionChecker checker(hands ? feetAndHands() : twoFeet());
  dbm::MotionDemand d = demandFor(hands);
  checker.check(d);
  int tick = 0;
  int feasible = 0;
  for (auto _ : state) {
    // A small periodic drift of the demanded acceleration, as between control ticks.
    d.comAcceleration.x() = 0.2 * std::sin(0.01 * tick++);
    if (!warm) checker.resetWarmStart();
    const dbm::MotionCheck& c = checker.check(d);
    feasible += c.feasible;
    benchmark::DoNotOptimize(c.margin);
  }
  state.counters["feasible_share"] = static_cast<double>(feasible) / std::max(1, tick);
}

void BM_CheckTwoFeetWarm(benchmark::State& s) { runCheck(s, false, true); }
void BM_CheckTwoFeetCold(benchmark::State& s) { runCheck(s, false, false); }
void BM_CheckFeetAndHandsWarm(benchmark::State& s) { runCheck(s, true, true); }
void BM_CheckFeetAndHandsCold(benchmark::State& s) { runCheck(s, true, false); }

void BM_CanBreakFeetAndHands(benchmark::State& state) {
  dbm::MotionChecker checker(feetAndHands());
  const dbm::MotionDemand d = demandFor(true);
  bool result = false;
  for (auto _ : state) {
    result = checker.canBreak(3, d);
    benchmark::DoNotOptimize(result);
  }
}

void BM_ComOffsetTwoFeet(benchmark::State& state) {
  dbm::MotionChecker checker(twoFeet());
  dbm::MotionDemand d = demandFor(false);
  d.com.y() = 0.4;  // beside the feet: a shift is needed
  for (auto _ : state) benchmark::DoNotOptimize(checker.comOffset(d).delta.data());
}

void configure(benchmark::internal::Benchmark* b) {
  b->Repetitions(5)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);
}

}  // namespace

BENCHMARK(BM_CheckTwoFeetWarm)->Apply(configure);
BENCHMARK(BM_CheckTwoFeetCold)->Apply(configure);
BENCHMARK(BM_CheckFeetAndHandsWarm)->Apply(configure);
BENCHMARK(BM_CheckFeetAndHandsCold)->Apply(configure);
BENCHMARK(BM_CanBreakFeetAndHands)->Apply(configure);
BENCHMARK(BM_ComOffsetTwoFeet)->Apply(configure);

BENCHMARK_MAIN();
