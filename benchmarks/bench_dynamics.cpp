// What one control tick needs from the model of the built-in 33-DoF humanoid with four contact
// frames: H, h0, the 4 frame Jacobians with their J̇v, the CoM Jacobian and J̇_C v. Compare
// with benchmarks/compare_dynamics_pinocchio.py, which times Pinocchio on the same inputs.
#include <benchmark/benchmark.h>

#include <dbm/dynamics/all_terms.hpp>
#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/inertia_matrix.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/dynamics/kinematics.hpp>
#include <dbm/dynamics/model.hpp>

#include <random>
#include <vector>

namespace {

constexpr int kSamples = 64;  // configurations cycled through, so no single one stays in cache

struct Fixture {
  dbm::Model model = dbm::Model::humanoid();
  dbm::Data data{model};
  std::vector<Eigen::VectorXd> qs, vs, as;
  std::vector<int> frames;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, model.nv);
  Fixture() {
    std::mt19937 engine(42);
    std::normal_distribution<double> gaussian;
    for (int i = 0; i < kSamples; ++i) {
      qs.push_back(dbm::randomConfiguration(model, i));
      Eigen::VectorXd v(model.nv), a(model.nv);
      for (int k = 0; k < model.nv; ++k) {
        v[k] = gaussian(engine);
        a[k] = gaussian(engine);
      }
      vs.push_back(v);
      as.push_back(a);
    }
    for (const char* name : {"left_sole", "right_sole", "left_hand_contact", "right_hand_contact"})
      frames.push_back(model.frameId(name));
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_Tick(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    const int s = i++ % kSamples;
    dbm::computeAllTerms(f.model, f.data, f.qs[s], f.vs[s]);
    for (int frame : f.frames) {
      dbm::getFrameJacobian(f.model, f.data, frame, dbm::Reference::WorldAligned, f.J);
      benchmark::DoNotOptimize(f.J.data());
      dbm::Vector6d bias = dbm::getFrameAccelerationBias(f.model, f.data, frame, dbm::Reference::WorldAligned);
      benchmark::DoNotOptimize(bias);
    }
    benchmark::DoNotOptimize(f.data.H.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Tick);

void BM_ComputeAllTerms(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    const int s = i++ % kSamples;
    dbm::computeAllTerms(f.model, f.data, f.qs[s], f.vs[s]);
    benchmark::DoNotOptimize(f.data.H.data());
  }
}
BENCHMARK(BM_ComputeAllTerms);

void BM_Crba(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(dbm::crba(f.model, f.data, f.qs[i++ % kSamples]).data());
}
BENCHMARK(BM_Crba);

void BM_NonlinearEffects(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    const int s = i++ % kSamples;
    benchmark::DoNotOptimize(dbm::nonlinearEffects(f.model, f.data, f.qs[s], f.vs[s]).data());
  }
}
BENCHMARK(BM_NonlinearEffects);

void BM_Rnea(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    const int s = i++ % kSamples;
    benchmark::DoNotOptimize(dbm::rnea(f.model, f.data, f.qs[s], f.vs[s], f.as[s]).data());
  }
}
BENCHMARK(BM_Rnea);

void BM_ForwardKinematicsWithVelocity(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    const int s = i++ % kSamples;
    dbm::forwardKinematics(f.model, f.data, f.qs[s], f.vs[s]);
    benchmark::DoNotOptimize(f.data.oMi.data());
  }
}
BENCHMARK(BM_ForwardKinematicsWithVelocity);

void BM_CenterOfMassJacobian(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(dbm::computeCenterOfMassJacobian(f.model, f.data, f.qs[i++ % kSamples]).data());
}
BENCHMARK(BM_CenterOfMassJacobian);

}  // namespace

BENCHMARK_MAIN();
