// Pinocchio's C++ on the operations of bench_dynamics.cpp, same robot (the built-in humanoid's
// URDF, parsed by Pinocchio), same inputs (dynamics_samples.hpp), same benchmark names, so that
// benchmarks/compare_dynamics_pinocchio.py can pair them. Pinocchio's algorithms are compiled
// here from its headers, with the flags of dbm's own build; only its URDF parser is linked.
#include <benchmark/benchmark.h>

#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/compute-all-terms.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "dynamics_samples.hpp"

namespace {

using dbm::bench::kDynamicsSamples;
constexpr auto kWorldAligned = pinocchio::LOCAL_WORLD_ALIGNED;

std::string humanoidUrdf() {
  const char* path = std::getenv("DBM_HUMANOID_URDF");  // the first place dbm's humanoidUrdfPath() looks
  return path ? path : DBM_HUMANOID_URDF_SOURCE;
}

struct Fixture {
  pinocchio::Model model;
  pinocchio::Data data;
  dbm::bench::DynamicsSamples samples;
  std::vector<pinocchio::FrameIndex> frames;
  // One Jacobian per frame, zeroed once: Pinocchio writes only the columns of the frame's
  // ancestors, the same ones at every call (dbm writes all, zeros included).
  std::vector<pinocchio::Data::Matrix6x> J;
  Fixture() {
    pinocchio::urdf::buildModel(humanoidUrdf(), pinocchio::JointModelFreeFlyer(), model);
    data = pinocchio::Data(model);
    samples = dbm::bench::drawDynamicsSamples(model.lowerPositionLimit, model.upperPositionLimit, model.nv);
    for (const char* name : dbm::bench::kContactFrames) {
      if (!model.existFrame(name)) throw std::invalid_argument(humanoidUrdf() + " has no frame '" + name + "'");
      frames.push_back(model.getFrameId(name));
      J.push_back(pinocchio::Data::Matrix6x::Zero(6, model.nv));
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

// H, h0, J_C and J̇_C v, and the Jacobian and J̇v of the 4 contact frames: computeAllTerms has
// all but J̇_C v, which centerOfMass adds from the pass's accelerations (q̈ = 0).
void BM_Tick(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    pinocchio::computeAllTerms(f.model, f.data, f.q(i), f.v(i));
    ++i;
    for (std::size_t k = 0; k < f.frames.size(); ++k) {
      pinocchio::getFrameJacobian(f.model, f.data, f.frames[k], kWorldAligned, f.J[k]);
      benchmark::DoNotOptimize(f.J[k].data());
      pinocchio::Motion bias = pinocchio::getFrameClassicalAcceleration(f.model, f.data, f.frames[k], kWorldAligned);
      benchmark::DoNotOptimize(bias);
    }
    pinocchio::centerOfMass(f.model, f.data, pinocchio::ACCELERATION, false);
    benchmark::DoNotOptimize(f.data.acom[0].data());
    benchmark::DoNotOptimize(f.data.M.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Tick);

void BM_ComputeAllTerms(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    pinocchio::computeAllTerms(f.model, f.data, f.q(i), f.v(i));
    ++i;
    benchmark::DoNotOptimize(f.data.M.data());
  }
}
BENCHMARK(BM_ComputeAllTerms);

// Upper triangle only (Pinocchio's convention); dbm fills both.
void BM_Crba(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(pinocchio::crba(f.model, f.data, f.q(i++)).data());
}
BENCHMARK(BM_Crba);

void BM_NonlinearEffects(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pinocchio::nonLinearEffects(f.model, f.data, f.q(i), f.v(i)).data());
    ++i;
  }
}
BENCHMARK(BM_NonlinearEffects);

void BM_Rnea(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pinocchio::rnea(f.model, f.data, f.q(i), f.v(i), f.a(i)).data());
    ++i;
  }
}
BENCHMARK(BM_Rnea);

// With a = 0, so that it also leaves the q̈ = 0 accelerations, as dbm's forwardKinematics(q, v).
void BM_ForwardKinematicsWithVelocity(benchmark::State& state) {
  Fixture& f = fixture();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(f.model.nv);
  int i = 0;
  for (auto _ : state) {
    pinocchio::forwardKinematics(f.model, f.data, f.q(i), f.v(i), zero);
    ++i;
    benchmark::DoNotOptimize(f.data.oMi.data());
  }
}
BENCHMARK(BM_ForwardKinematicsWithVelocity);

// The pass the frame Jacobians read (placements and joint Jacobians), then the 4 of them.
void BM_FrameJacobians(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state) {
    pinocchio::computeJointJacobians(f.model, f.data, f.q(i++));
    for (std::size_t k = 0; k < f.frames.size(); ++k) {
      pinocchio::getFrameJacobian(f.model, f.data, f.frames[k], kWorldAligned, f.J[k]);
      benchmark::DoNotOptimize(f.J[k].data());
    }
  }
}
BENCHMARK(BM_FrameJacobians);

void BM_CenterOfMassJacobian(benchmark::State& state) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(pinocchio::jacobianCenterOfMass(f.model, f.data, f.q(i++), false).data());
}
BENCHMARK(BM_CenterOfMassJacobian);

}  // namespace

BENCHMARK_MAIN();
