// Per-tick calls must not touch the heap once Data exists (dbm::test::AllocationScope counts
// operator new and, outside sanitizer builds, malloc, which Eigen uses).
#include <catch2/catch.hpp>

#include <dbm/dynamics/all_terms.hpp>
#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/inertia_matrix.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/dynamics/kinematics.hpp>

#include <atomic>
#include <cstddef>

#include "alloc_counter.hpp"
#include "dynamics_test_helpers.hpp"

using namespace dbm;

TEST_CASE("the malloc counter sees Eigen's allocations, also inside libdbm", "[dynamics][allocation]") {
  if (!dbm::test::mallocCounted()) return;
  const Model& model = dbm::test::humanoidModel();
  const Eigen::VectorXd q = neutralConfiguration(model);
  dbm::test::AllocationScope scope;
  Eigen::VectorXd grown(1000);
  grown.setZero();
  CHECK(scope.count() == 1);
  const Eigen::VectorXd returned = integrate(model, q, Eigen::VectorXd::Zero(model.nv));  // allocates in the library
  CHECK(scope.count() >= 3);
}

TEST_CASE("per-tick dynamics calls do not allocate", "[dynamics][allocation]") {
  const Model& model = dbm::test::humanoidModel();
  Data data(model);
  const Eigen::VectorXd q = randomConfiguration(model, 1);
  const Eigen::VectorXd v = dbm::test::randomVelocity(model, 1);
  const Eigen::VectorXd a = dbm::test::randomVelocity(model, 2);
  Eigen::VectorXd q_next(model.nq), v_diff(model.nv);
  Eigen::MatrixXd J(6, model.nv);
  int frames[4];
  const char* names[4] = {"left_sole", "right_sole", "left_hand_contact", "right_hand_contact"};
  for (int k = 0; k < 4; ++k) frames[k] = model.frameId(names[k]);
  Vector6d sink = Vector6d::Zero();
  double scalar_sink = 0.0;

  auto tick = [&] {
    computeAllTerms(model, data, q, v);
    for (int frame : frames) {
      getFrameJacobian(model, data, frame, Reference::WorldAligned, J);
      getFrameJacobian(model, data, frame, Reference::Local, J);
      sink += getFrameAccelerationBias(model, data, frame, Reference::WorldAligned);
      sink += getFrameVelocity(model, data, frame, Reference::Local);
      scalar_sink += getFramePlacement(model, data, frame).translation.x();
    }
    forwardKinematics(model, data, q);
    forwardKinematics(model, data, q, v);
    scalar_sink += crba(model, data, q)(0, 0);
    scalar_sink += computeInertiaMatrix(model, data)(0, 0);
    scalar_sink += rnea(model, data, q, v, a)[0];
    scalar_sink += nonlinearEffects(model, data, q, v)[0];
    scalar_sink += gravityTorques(model, data, q)[0];
    scalar_sink += computeCenterOfMass(model, data, q).x();
    scalar_sink += computeCenterOfMassVelocity(model, data, q, v).x();
    scalar_sink += computeCenterOfMassJacobian(model, data, q)(0, 0);
    scalar_sink += computeCenterOfMassAccelerationBias(model, data, q, v).x();
    scalar_sink += computeCentroidalMomentum(model, data, q, v)[0];
    scalar_sink += computeCentroidalMomentumMatrix(model, data, q)(0, 0);
    forwardKinematics(model, data, q, v);  // the forms that reuse the last pass
    scalar_sink += computeCenterOfMass(model, data).x();
    scalar_sink += computeCenterOfMassJacobian(model, data)(0, 0);
    scalar_sink += computeCenterOfMassAccelerationBias(model, data).x();
    scalar_sink += computeCentroidalMomentum(model, data)[0];
    scalar_sink += computeCentroidalMomentumMatrix(model, data)(0, 0);
    integrate(model, q, v, q_next);
    difference(model, q, q_next, v_diff);
    scalar_sink += totalMass(model);
  };
  tick();  // warm-up: anything lazily initialised happens here, outside the counted scope
  dbm::test::AllocationScope scope;
  for (int i = 0; i < 3; ++i) tick();
  CHECK(scope.count() == 0);
  CHECK(std::isfinite(sink.sum() + scalar_sink));
}
