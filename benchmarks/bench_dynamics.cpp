// What one control tick needs from the model of the built-in 33-DoF humanoid with four contact
// frames (H, h0, the 4 frame Jacobians with their J̇v, the CoM Jacobian and J̇_C v), and the
// algorithms it is made of. bench_dynamics_pinocchio.cpp times Pinocchio on the same operations
// and inputs under the same names; benchmarks/compare_dynamics_pinocchio.py runs both.
#include <benchmark/benchmark.h>

#include <dbm/dynamics/all_terms.hpp>
#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/inertia_matrix.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/dynamics/kinematics.hpp>
#include <dbm/dynamics/model.hpp>

#include <vector>

#include "dynamics_samples.hpp"

namespace {

using dbm::bench::kDynamicsSamples;

struct Fixture {
  dbm::Model model = dbm::Model::humanoid();
  dbm::Data data{model};
  dbm::bench::DynamicsSamples samples =
      dbm::bench::drawDynamicsSamples(model.lower_position_limit, model.upper_position_limit, model.nv);
  std::vector<int> frames;
  std::vector<Eigen::MatrixXd> J;  // one per frame, as the controller keeps them
  Fixture() {
    for (const char* name : dbm::bench::kContactFrames) {
      frames.push_back(model.frameId(name));
      J.push_back(Eigen::MatrixXd::Zero(6, model.nv));
    }
  }
  const Eigen::VectorXd& q(int i) const { return samples.qs[i % kDynamicsSamples]; }
  const Eigen::VectorXd& v(int i) const { return samples.vs[i % kDynamicsSamples]; }
  const Eigen::VectorXd& a(int i) const { return samples.as[i % kDynamicsSamples]; }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

// computeAllTerms has H, h0, J_C and J̇_C v; the frames are read from its pass.
void BM_Tick(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    dbm::computeAllTerms(f.model, f.data, f.q(i), f.v(i));
    ++i;
    for (std::size_t k = 0; k < f.frames.size(); ++k) {
      dbm::getFrameJacobian(f.model, f.data, f.frames[k], dbm::Reference::WorldAligned, f.J[k]);
      benchmark::DoNotOptimize(f.J[k].data());
      dbm::Vector6d bias = dbm::getFrameAccelerationBias(f.model, f.data, f.frames[k], dbm::Reference::WorldAligned);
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
    dbm::computeAllTerms(f.model, f.data, f.q(i), f.v(i));
    ++i;
    benchmark::DoNotOptimize(f.data.H.data());
  }
}
BENCHMARK(BM_ComputeAllTerms);

void BM_Crba(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(dbm::crba(f.model, f.data, f.q(i++)).data());
}
BENCHMARK(BM_Crba);

void BM_NonlinearEffects(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(dbm::nonlinearEffects(f.model, f.data, f.q(i), f.v(i)).data());
    ++i;
  }
}
BENCHMARK(BM_NonlinearEffects);

void BM_Rnea(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(dbm::rnea(f.model, f.data, f.q(i), f.v(i), f.a(i)).data());
    ++i;
  }
}
BENCHMARK(BM_Rnea);

void BM_ForwardKinematicsWithVelocity(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    dbm::forwardKinematics(f.model, f.data, f.q(i), f.v(i));
    ++i;
    benchmark::DoNotOptimize(f.data.oMi.data());
  }
}
BENCHMARK(BM_ForwardKinematicsWithVelocity);

// One pass at q, then the 4 contact-frame Jacobians read from it.
void BM_FrameJacobians(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    dbm::forwardKinematics(f.model, f.data, f.q(i++));
    for (std::size_t k = 0; k < f.frames.size(); ++k) {
      dbm::getFrameJacobian(f.model, f.data, f.frames[k], dbm::Reference::WorldAligned, f.J[k]);
      benchmark::DoNotOptimize(f.J[k].data());
    }
  }
}
BENCHMARK(BM_FrameJacobians);

void BM_CenterOfMassJacobian(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(dbm::computeCenterOfMassJacobian(f.model, f.data, f.q(i++)).data());
}
BENCHMARK(BM_CenterOfMassJacobian);

}  // namespace

BENCHMARK_MAIN();
