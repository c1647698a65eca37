// Bad input to the dynamics entry points throws std::invalid_argument naming what is wrong.
#include <catch2/catch.hpp>

#include <dbm/dynamics/all_terms.hpp>
#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/dynamics/inertia_matrix.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>
#include <dbm/dynamics/kinematics.hpp>

#include <limits>

#include "dynamics_test_helpers.hpp"

using namespace dbm;
using Catch::Contains;

TEST_CASE("configurations and velocities are checked", "[dynamics][input]") {
  const Model& model = dbm::test::humanoidModel();
  Data data(model);
  const Eigen::VectorXd q = neutralConfiguration(model);
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv);

  CHECK_THROWS_WITH(crba(model, data, Eigen::VectorXd::Zero(5)), Contains("q must have size nq = 34, got 5"));
  Eigen::VectorXd nan_q = q;
  nan_q[10] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(crba(model, data, nan_q), Contains("q must be finite"));
  Eigen::VectorXd bad_quaternion = q;
  bad_quaternion[6] = 2.0;
  CHECK_THROWS_WITH(forwardKinematics(model, data, bad_quaternion), Contains("unit norm"));
  CHECK_THROWS_WITH(nonlinearEffects(model, data, q, Eigen::VectorXd::Zero(3)), Contains("v must have size nv = 33"));
  Eigen::VectorXd inf_v = v;
  inf_v[0] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(rnea(model, data, q, v, inf_v), Contains("a must be finite"));
  CHECK_THROWS_AS(computeAllTerms(model, data, q, inf_v), std::invalid_argument);
  // Rejected input leaves the last pass in data: rnea checks a before it runs forwardKinematics.
  forwardKinematics(model, data, q);
  const Transform before = getFramePlacement(model, data, 0);
  CHECK_THROWS_WITH(rnea(model, data, randomConfiguration(model, 3), v, inf_v), Contains("a must be finite"));
  CHECK(getFramePlacement(model, data, 0).translation == before.translation);
  CHECK(data.level == KinematicsLevel::Positions);
  Eigen::VectorXd out(3);
  CHECK_THROWS_WITH(integrate(model, q, v, out), Contains("q_out must have size"));
}

TEST_CASE("frames, Jacobian shapes and data are checked", "[dynamics][input]") {
  const Model& model = dbm::test::humanoidModel();
  Data data(model);
  const Eigen::VectorXd q = neutralConfiguration(model);
  Eigen::MatrixXd J(6, model.nv), wrong(3, model.nv);
  CHECK_THROWS_WITH(getFramePlacement(model, data, 0), Contains("needs forwardKinematics"));
  forwardKinematics(model, data, q);
  CHECK_THROWS_WITH(getFrameAccelerationBias(model, data, 0, Reference::Local),
                    Contains("forwardKinematics(model, data, q, v)"));
  CHECK_THROWS_WITH(getFrameJacobian(model, data, 9999, Reference::Local, J), Contains("frame index 9999"));
  CHECK_THROWS_WITH(getFrameJacobian(model, data, -1, Reference::Local, J), Contains("frame index -1"));
  CHECK_THROWS_WITH(getFrameJacobian(model, data, 0, Reference::Local, wrong),
                    Contains("J must be 6 x 33, got 3 x 33"));
  CHECK_THROWS_WITH(computeCentroidalMomentum(model, data), Contains("forwardKinematics(model, data, q, v)"));
  CHECK_THROWS_WITH(computeCenterOfMassAccelerationBias(model, data), Contains("forwardKinematics(model, data, q, v)"));
  Data fresh(model);
  CHECK_THROWS_WITH(computeCenterOfMass(model, fresh), Contains("computeCenterOfMass needs forwardKinematics"));
  CHECK_THROWS_WITH(computeCenterOfMassJacobian(model, fresh), Contains("needs forwardKinematics"));
  CHECK_THROWS_WITH(computeCentroidalMomentumMatrix(model, fresh), Contains("needs forwardKinematics"));
  CHECK_THROWS_WITH(computeInertiaMatrix(model, fresh), Contains("needs forwardKinematics"));

  Model pendulum;
  pendulum.addJoint(0, JointType::Revolute, "swing", Transform());
  CHECK_THROWS_WITH(Data(pendulum), Contains("call model.finalize() first"));
  pendulum.finalize();
  Data other(pendulum);
  CHECK_THROWS_WITH(crba(model, other, q), Contains("data was created for another model"));
  CHECK_THROWS_WITH(pendulum.addJoint(0, JointType::Revolute, "swing", Transform()), Contains("'swing' is used twice"));
  CHECK_THROWS_WITH(pendulum.addJoint(5, JointType::Revolute, "x", Transform()), Contains("parent joint index 5"));
  CHECK_THROWS_WITH(pendulum.addJoint(0, JointType::Revolute, "y", Transform(), Eigen::Vector3d::Zero()),
                    Contains("joint 'y' has a zero"));
}
