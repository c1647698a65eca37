// DBM construction per backend (rectangular and pentagonal foot, m = 4..12) and composite
// assembly for two feet and two hands.
//   build/release/benchmarks/bench_dbm --benchmark_filter=Qhull
#include <benchmark/benchmark.h>
#include <dbm/dbm.hpp>

#include <Eigen/Geometry>

namespace {

dbm::MatrixX2d foot(bool pentagon) {
  dbm::MatrixX2d v(pentagon ? 5 : 4, 2);
  if (pentagon)
    v << 0.13, 0.02, 0.09, 0.055, -0.10, 0.04, -0.11, -0.035, 0.08, -0.05;  // dynbal.feet.PENTAGON
  else
    v << 0.11, 0.05, -0.11, 0.05, -0.11, -0.05, 0.11, -0.05;  // dynbal.feet.RECTANGLE
  return v;
}

void construct(benchmark::State& state, dbm::HullBackend backend) {
  const bool pentagon = state.range(0) == 1;
  const int faces = static_cast<int>(state.range(1));
  const dbm::Contact contact = dbm::Contact::surface(foot(pentagon), dbm::FrictionCone::typeA(0.5, faces));
  Eigen::Index rows = 0;
  for (auto _ : state) {
    dbm::BalanceMatrix d = dbm::balanceMatrix(contact, backend);
    rows = d.Z.rows();
    benchmark::DoNotOptimize(d.Z.data());
  }
  state.counters["rows"] = static_cast<double>(rows);
  state.SetLabel(pentagon ? "pentagon" : "rectangle");
}

void BM_DbmQhull(benchmark::State& state) { construct(state, dbm::HullBackend::Qhull); }
void BM_DbmCgal(benchmark::State& state) { construct(state, dbm::HullBackend::Cgal); }

void footAndFaces(benchmark::internal::Benchmark* b) {
  for (int shape : {0, 1})
    for (int m = 4; m <= 12; ++m) b->Args({shape, m});
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_DbmQhull)->Apply(footAndFaces);
BENCHMARK(BM_DbmCgal)->Apply(footAndFaces)->Iterations(3);

void BM_CompositeTwoFeetTwoHands(benchmark::State& state) {
  const dbm::FrictionCone cone = dbm::FrictionCone::typeA(0.8, 4);
  const dbm::Contact sole = dbm::Contact::surface(foot(false), cone);
  const dbm::BalanceMatrix soleDbm = dbm::balanceMatrix(sole);
  const Eigen::Matrix3d slope = Eigen::AngleAxisd(0.785398, Eigen::Vector3d::UnitY()).toRotationMatrix();
  dbm::Stance stance;
  stance.add("left_foot", sole, soleDbm, slope, {0.0, 0.1, 0.0});
  stance.add("right_foot", sole, soleDbm, slope, {0.0, -0.1, 0.0});
  stance.add("left_hand", dbm::Contact::point(cone), Eigen::Matrix3d::Identity(), {0.5, 0.3, 1.0});
  stance.add("right_hand", dbm::Contact::point(cone), Eigen::Matrix3d::Identity(), {0.5, -0.3, 1.0});
  Eigen::MatrixXd Z(stance.inequalityCount(), stance.wrenchSize()), E(stance.equalityCount(), stance.wrenchSize());
  Eigen::MatrixXd G(6, stance.wrenchSize());
  const Eigen::Vector3d com(0.1, 0.0, 0.9);
  for (auto _ : state) {
    stance.compositeMatrix(Z, E);
    stance.contactMatrix(com, G);
    benchmark::DoNotOptimize(Z.data());
    benchmark::DoNotOptimize(G.data());
  }
  state.counters["rows"] = static_cast<double>(Z.rows());
}
BENCHMARK(BM_CompositeTwoFeetTwoHands)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
