// The rigid-body algorithms against independent checks: finite differences, energy, the
// identity RNEA = H a + h0, and a pendulum solved by hand.
#include <catch2/catch.hpp>

#include <dbm/dynamics/all_terms.hpp>
#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/inertia_matrix.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/dynamics/kinematics.hpp>

#include <Eigen/Cholesky>

#include "dynamics_test_helpers.hpp"

using namespace dbm;
using dbm::test::humanoidModel;
using dbm::test::randomVelocity;
using dbm::test::relativeError;

namespace {

const std::vector<std::string> kContactFrames = {"left_sole", "right_sole", "left_hand_contact", "right_hand_contact"};
constexpr double kStep = 1e-6;

Transform placementAt(const Model& model, Data& data, const Eigen::VectorXd& q, int frame) {
  forwardKinematics(model, data, q);
  return getFramePlacement(model, data, frame);
}

}  // namespace

TEST_CASE("frame Jacobians match finite differences of frame placements", "[dynamics][kinematics]") {
  const Model& model = humanoidModel();
  Data data(model);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const Eigen::VectorXd q = randomConfiguration(model, seed);
    for (const auto& name : kContactFrames) {
      INFO(name << " seed " << seed);
      const int frame = model.frameId(name);
      forwardKinematics(model, data, q);
      Eigen::MatrixXd J(6, model.nv), J_local(6, model.nv);
      getFrameJacobian(model, data, frame, Reference::WorldAligned, J);
      getFrameJacobian(model, data, frame, Reference::Local, J_local);
      const Transform at = getFramePlacement(model, data, frame);
      Eigen::MatrixXd numeric(6, model.nv);
      for (int k = 0; k < model.nv; ++k) {
        const Eigen::VectorXd step = Eigen::VectorXd::Unit(model.nv, k) * kStep;
        const Transform plus = placementAt(model, data, integrate(model, q, step), frame);
        const Transform minus = placementAt(model, data, integrate(model, q, -step), frame);
        numeric.col(k).head<3>() = (plus.translation - minus.translation) / (2 * kStep);
        numeric.col(k).tail<3>() = dbm::test::rotationVector(plus.rotation * minus.rotation.transpose()) / (2 * kStep);
      }
      CHECK(relativeError(J, numeric) < 1e-7);
      Eigen::MatrixXd rotated(6, model.nv);
      rotated << at.rotation.transpose() * J.topRows<3>(), at.rotation.transpose() * J.bottomRows<3>();
      CHECK(relativeError(J_local, rotated) < 1e-12);
    }
  }
}

TEST_CASE("frame velocity is J v and the acceleration bias is d/dt (J v)", "[dynamics][kinematics]") {
  const Model& model = humanoidModel();
  Data data(model);
  const Eigen::VectorXd q = randomConfiguration(model, 7);
  const Eigen::VectorXd v = randomVelocity(model, 7);
  Eigen::MatrixXd J(6, model.nv);
  auto jacobianTimesV = [&](const Eigen::VectorXd& at, int frame) {
    forwardKinematics(model, data, at);
    getFrameJacobian(model, data, frame, Reference::WorldAligned, J);
    return Eigen::VectorXd(J * v);
  };
  for (const auto& name : kContactFrames) {
    INFO(name);
    const int frame = model.frameId(name);
    forwardKinematics(model, data, q, v);
    const Vector6d velocity = getFrameVelocity(model, data, frame, Reference::WorldAligned);
    const Vector6d bias = getFrameAccelerationBias(model, data, frame, Reference::WorldAligned);
    const Vector6d bias_local = getFrameAccelerationBias(model, data, frame, Reference::Local);
    const Transform at = getFramePlacement(model, data, frame);
    CHECK(relativeError(velocity, jacobianTimesV(q, frame)) < 1e-12);
    // Along q(t) = q ⊕ t v the generalized velocity stays v, so d/dt (J v) = J̇ v.
    const Eigen::VectorXd numeric = (jacobianTimesV(integrate(model, q, kStep * v), frame) -
                                     jacobianTimesV(integrate(model, q, -kStep * v), frame)) /
                                    (2 * kStep);
    CHECK(relativeError(bias, numeric) < 1e-6);
    Vector6d rotated;
    rotated << at.rotation.transpose() * bias.head<3>(), at.rotation.transpose() * bias.tail<3>();
    CHECK(relativeError(bias_local, rotated) < 1e-12);
  }
}

TEST_CASE("H is symmetric positive definite and gives the kinetic energy", "[dynamics][crba]") {
  const Model& model = humanoidModel();
  Data data(model);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::VectorXd q = randomConfiguration(model, seed);
    const Eigen::VectorXd v = randomVelocity(model, seed);
    const Eigen::MatrixXd H = crba(model, data, q);
    CHECK((H - H.transpose()).norm() == 0.0);
    CHECK(H.llt().info() == Eigen::Success);
    CHECK(H(0, 0) == Approx(model.total_mass));  // base translation carries the whole mass
    forwardKinematics(model, data, q, v);
    computeInertiaMatrix(model, data);
    double energy = 0.0;  // sum over bodies of ½ v_i · (I_i v_i), world coordinates
    for (int i = 1; i < model.njoints; ++i) energy += 0.5 * data.ov[i].dot(data.oinertia[i].momentum(data.ov[i]));
    CHECK(0.5 * v.dot(H * v) == Approx(energy).epsilon(1e-12));
  }
}

TEST_CASE("RNEA is H a + h0 and h0 is RNEA at zero acceleration", "[dynamics][rnea]") {
  const Model& model = humanoidModel();
  Data data(model);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::VectorXd q = randomConfiguration(model, seed);
    const Eigen::VectorXd v = randomVelocity(model, seed), a = randomVelocity(model, seed + 100);
    const Eigen::VectorXd tau = rnea(model, data, q, v, a);
    const Eigen::MatrixXd H = crba(model, data, q);
    const Eigen::VectorXd h0 = nonlinearEffects(model, data, q, v);
    CHECK(relativeError(tau, H * a + h0) < 1e-12);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv);
    CHECK(relativeError(rnea(model, data, q, v, zero), h0) < 1e-14);
    const Eigen::VectorXd g = gravityTorques(model, data, q);
    CHECK(relativeError(g, rnea(model, data, q, zero, zero)) < 1e-14);
    // Gravity pulls the base down with the full weight (base frame z is not world z in general).
    const Eigen::Vector3d base_force_world = data.oMi[1].rotation * g.head<3>();
    CHECK(base_force_world.z() == Approx(model.total_mass * 9.81));
  }
}

TEST_CASE("CoM Jacobian and J̇_C v match finite differences", "[dynamics][com]") {
  const Model& model = humanoidModel();
  Data data(model);
  const Eigen::VectorXd q = randomConfiguration(model, 11);
  const Eigen::VectorXd v = randomVelocity(model, 11);
  const Eigen::MatrixXd Jc = computeCenterOfMassJacobian(model, data, q);
  Eigen::MatrixXd numeric(3, model.nv);
  for (int k = 0; k < model.nv; ++k) {
    const Eigen::VectorXd step = Eigen::VectorXd::Unit(model.nv, k) * kStep;
    const Eigen::Vector3d plus = computeCenterOfMass(model, data, integrate(model, q, step));
    const Eigen::Vector3d minus = computeCenterOfMass(model, data, integrate(model, q, -step));
    numeric.col(k) = (plus - minus) / (2 * kStep);
  }
  CHECK(relativeError(Jc, numeric) < 1e-7);
  CHECK(relativeError(computeCenterOfMassVelocity(model, data, q, v), Jc * v) < 1e-12);
  auto jcTimesV = [&](const Eigen::VectorXd& at) {
    return Eigen::Vector3d(computeCenterOfMassJacobian(model, data, at) * v);
  };
  const Eigen::Vector3d numeric_bias =
      (jcTimesV(integrate(model, q, kStep * v)) - jcTimesV(integrate(model, q, -kStep * v))) / (2 * kStep);
  CHECK(relativeError(computeCenterOfMassAccelerationBias(model, data, q, v), numeric_bias) < 1e-6);
}

TEST_CASE("centroidal momentum", "[dynamics][com]") {
  const Model& model = humanoidModel();
  Data data(model);
  const Eigen::VectorXd q = randomConfiguration(model, 5);
  const Eigen::VectorXd v = randomVelocity(model, 5);
  const Eigen::MatrixXd Ag = computeCentroidalMomentumMatrix(model, data, q);
  const Vector6d h = computeCentroidalMomentum(model, data, q, v);
  CHECK(relativeError(Ag * v, h) < 1e-12);
  CHECK(relativeError(h.head<3>(), model.total_mass * computeCenterOfMassVelocity(model, data, q, v)) < 1e-12);
}

TEST_CASE("computeAllTerms agrees with the separate algorithms", "[dynamics][all_terms]") {
  const Model& model = humanoidModel();
  Data all(model), single(model);
  const Eigen::VectorXd q = randomConfiguration(model, 21);
  const Eigen::VectorXd v = randomVelocity(model, 21);
  computeAllTerms(model, all, q, v);
  CHECK(relativeError(all.H, crba(model, single, q)) < 1e-14);
  CHECK(relativeError(all.nle, nonlinearEffects(model, single, q, v)) < 1e-14);
  CHECK(relativeError(all.Jcom, computeCenterOfMassJacobian(model, single, q)) < 1e-14);
  CHECK(relativeError(all.com, computeCenterOfMass(model, single, q)) < 1e-14);
  CHECK(relativeError(all.com_acceleration_bias, computeCenterOfMassAccelerationBias(model, single, q, v)) < 1e-14);
  CHECK(relativeError(all.Ag, computeCentroidalMomentumMatrix(model, single, q)) < 1e-14);
  forwardKinematics(model, single, q, v);
  const int frame = model.frameId("left_sole");
  CHECK(relativeError(getFrameAccelerationBias(model, all, frame, Reference::Local),
                      getFrameAccelerationBias(model, single, frame, Reference::Local)) < 1e-14);
}

TEST_CASE("the compute* forms without q read the last forward pass", "[dynamics][com]") {
  const Model& model = humanoidModel();
  Data reused(model), fresh(model);
  const Eigen::VectorXd q = randomConfiguration(model, 23);
  const Eigen::VectorXd v = randomVelocity(model, 23);
  forwardKinematics(model, reused, q, v);
  CHECK(computeCenterOfMass(model, reused) == computeCenterOfMass(model, fresh, q));
  CHECK(reused.com_velocity == computeCenterOfMassVelocity(model, fresh, q, v));
  CHECK(computeCenterOfMassJacobian(model, reused) == computeCenterOfMassJacobian(model, fresh, q));
  CHECK(computeCenterOfMassAccelerationBias(model, reused) == computeCenterOfMassAccelerationBias(model, fresh, q, v));
  CHECK(computeCentroidalMomentum(model, reused) == computeCentroidalMomentum(model, fresh, q, v));
  CHECK(computeCentroidalMomentumMatrix(model, reused) == computeCentroidalMomentumMatrix(model, fresh, q));
  CHECK(computeInertiaMatrix(model, reused) == crba(model, fresh, q));
  // None of them ran the kinematics again: the pass with v is still there to read.
  CHECK(reused.level == KinematicsLevel::Velocities);
  const int frame = model.frameId("right_sole");
  forwardKinematics(model, fresh, q, v);
  CHECK(getFrameVelocity(model, reused, frame, Reference::Local) ==
        getFrameVelocity(model, fresh, frame, Reference::Local));
}

TEST_CASE("a pendulum built by hand matches its textbook equations", "[dynamics][model]") {
  // A point-ish mass m on a massless rod of length l about the world y axis; q = 0 hangs down.
  const double m = 2.0, l = 0.7, inertia = 0.01, g = 9.81;
  Model model;
  model.addJoint(0, JointType::Revolute, "swing", Transform(), Eigen::Vector3d::UnitY());
  BodyInertia bob;
  bob.mass = m;
  bob.com << 0.0, 0.0, -l;
  bob.inertia = Eigen::Matrix3d::Identity() * inertia;
  model.appendBodyInertia(1, bob);
  model.frames.push_back(
      Frame{"bob", 1, Transform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -l)), FrameKind::User});
  model.finalize();
  Data data(model);
  const double theta = 0.4, omega = 1.3, alpha = -0.6;
  Eigen::VectorXd q(1), v(1), a(1);
  q << theta;
  v << omega;
  a << alpha;
  CHECK(crba(model, data, q)(0, 0) == Approx(m * l * l + inertia));
  // Rotating about +y by theta swings the bob towards -x... and lifts it: torque m g l sin(theta).
  CHECK(nonlinearEffects(model, data, q, v)[0] == Approx(m * g * l * std::sin(theta)));
  CHECK(rnea(model, data, q, v, a)[0] == Approx((m * l * l + inertia) * alpha + m * g * l * std::sin(theta)));
  forwardKinematics(model, data, q, v);
  const Vector6d bias = getFrameAccelerationBias(model, data, 0, Reference::WorldAligned);
  CHECK(bias.head<3>().norm() == Approx(omega * omega * l));  // centripetal
  CHECK(computeCenterOfMass(model, data, q).z() == Approx(-l * std::cos(theta)));
}

TEST_CASE("integrate and difference are inverse, neutral and random respect limits", "[dynamics][configuration]") {
  const Model& model = humanoidModel();
  const Eigen::VectorXd q0 = randomConfiguration(model, 3);
  const Eigen::VectorXd v = randomVelocity(model, 3);
  const Eigen::VectorXd q1 = integrate(model, q0, v);
  CHECK(relativeError(difference(model, q0, q1), v) < 1e-12);
  CHECK(difference(model, q0, q0).norm() < 1e-15);
  CHECK(std::abs(q1.segment<4>(3).norm() - 1.0) < 1e-14);
  const Eigen::VectorXd neutral = neutralConfiguration(model);
  CHECK(neutral[6] == 1.0);
  for (unsigned seed = 0; seed < 20; ++seed) {
    const Eigen::VectorXd q = randomConfiguration(model, seed);
    for (int i = 7; i < model.nq; ++i) {
      CHECK(q[i] >= model.lower_position_limit[i]);
      CHECK(q[i] <= model.upper_position_limit[i]);
    }
    CHECK(std::abs(q.segment<4>(3).norm() - 1.0) < 1e-14);
  }
  CHECK(randomConfiguration(model, 5) == randomConfiguration(model, 5));
}
