// MotionChecker::check on two stances: flat double support (2 feet) and the slope-and-ledge stance
// of section 5.2 (2 feet + 2 hands), warm (consecutive ticks with a drifting CoM acceleration,
// the per-tick use), jumping (warm, but every tick a new random demand, so the previous active
// set rarely stays optimal and the LP is re-solved from it) and cold (every call from no active
// set). Also can-break and the CoM-offset QP.
#include <benchmark/benchmark.h>

#include <dbm/feasibility/motion_checker.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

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

enum class Start { Warm, Jumps, Cold };

void runCheck(benchmark::State& state, bool hands, Start start) {
  dbm::MotionChecker checker(hands ? feetAndHands() : twoFeet());
  dbm::MotionDemand d = demandFor(hands);
  checker.check(d);
  // 64 demands drawn once: accelerations within +-2 m/s^2 (vertical +-1), moments within +-5 N m.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> jumps(64);
  for (auto& j : jumps) {
    j.first = Eigen::Vector3d(2 * unit(rng), 2 * unit(rng), unit(rng));
    j.second = 5 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
  }
  int tick = 0;
  int feasible = 0;
  for (auto _ : state) {
    if (start == Start::Jumps) {
      const auto& j = jumps[static_cast<std::size_t>(tick++ % 64)];
      d.com_acceleration = j.first;
      d.angular_momentum_rate = j.second;
    } else {
      // A small periodic drift of the demanded acceleration, as between control ticks.
      d.com_acceleration.x() = 0.2 * std::sin(0.01 * tick++);
    }
    if (start == Start::Cold) checker.resetWarmStart();
    const dbm::MotionCheck& c = checker.check(d);
    feasible += c.feasible;
    benchmark::DoNotOptimize(c.margin);
  }
  state.counters["feasible_share"] = static_cast<double>(feasible) / std::max(1, tick);
}

void BM_CheckTwoFeetWarm(benchmark::State& s) { runCheck(s, false, Start::Warm); }
void BM_CheckTwoFeetJumps(benchmark::State& s) { runCheck(s, false, Start::Jumps); }
void BM_CheckTwoFeetCold(benchmark::State& s) { runCheck(s, false, Start::Cold); }
void BM_CheckFeetAndHandsWarm(benchmark::State& s) { runCheck(s, true, Start::Warm); }
void BM_CheckFeetAndHandsJumps(benchmark::State& s) { runCheck(s, true, Start::Jumps); }
void BM_CheckFeetAndHandsCold(benchmark::State& s) { runCheck(s, true, Start::Cold); }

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
BENCHMARK(BM_CheckTwoFeetJumps)->Apply(configure);
BENCHMARK(BM_CheckTwoFeetCold)->Apply(configure);
BENCHMARK(BM_CheckFeetAndHandsWarm)->Apply(configure);
BENCHMARK(BM_CheckFeetAndHandsJumps)->Apply(configure);
BENCHMARK(BM_CheckFeetAndHandsCold)->Apply(configure);
BENCHMARK(BM_CanBreakFeetAndHands)->Apply(configure);
BENCHMARK(BM_ComOffsetTwoFeet)->Apply(configure);

BENCHMARK_MAIN();
