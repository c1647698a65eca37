// Centre of mass and centroidal momentum, from the per-body world inertias of the last
// forwardKinematics pass (the forms taking q call forwardKinematics first).
#include <dbm/dynamics/center_of_mass.hpp>

#include <dbm/dynamics/kinematics.hpp>

#include "checks.hpp"
#include "mass_properties.hpp"

namespace dbm {

double totalMass(const Model& model) { return model.total_mass; }

namespace detail {

void comVelocityTermsFromBodies(const Model& model, Data& data, bool with_acceleration_bias) {
  const double inverse_mass = model.total_mass > 0.0 ? 1.0 / model.total_mass : 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  Vector6d momentum = Vector6d::Zero();  // about the world origin
  Eigen::Vector3d weighted_acceleration = Eigen::Vector3d::Zero();
  for (int i = 1; i < model.njoints; ++i) {
    const WorldInertia& body = data.oinertia[i];
    if (body.mass == 0.0) continue;
    first_moment += body.first_moment;
    momentum += body.momentum(data.ov[i]);
    if (!with_acceleration_bias) continue;
    // Acceleration of the body's centre of mass when q̈ = 0, from the spatial quantities.
    const Eigen::Vector3d c = body.first_moment / body.mass;
    const Eigen::Vector3d w = data.ov[i].tail<3>();
    const Eigen::Vector3d c_dot = data.ov[i].head<3>() + w.cross(c);
    weighted_acceleration += body.mass * (data.oa[i].head<3>() + data.oa[i].tail<3>().cross(c) + w.cross(c_dot));
  }
  data.com = inverse_mass * first_moment;
  data.com_velocity = inverse_mass * momentum.head<3>();
  data.centroidal_momentum.head<3>() = momentum.head<3>();
  data.centroidal_momentum.tail<3>() = momentum.tail<3>() - data.com.cross(momentum.head<3>());
  if (with_acceleration_bias) data.com_acceleration_bias = inverse_mass * weighted_acceleration;
}

}  // namespace detail

// ---- from the last forward pass ----

const Eigen::Vector3d& computeCenterOfMass(const Model& model, Data& data) {
  detail::checkData(model, data);
  detail::requireLevel(data, KinematicsLevel::Positions, "computeCenterOfMass");
  detail::placeBodyInertias(model, data);
  if (data.level == KinematicsLevel::Velocities) {
    detail::comVelocityTermsFromBodies(model, data, false);  // the velocities come at no extra pass
    return data.com;
  }
  const double inverse_mass = model.total_mass > 0.0 ? 1.0 / model.total_mass : 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  for (int i = 1; i < model.njoints; ++i) first_moment += data.oinertia[i].first_moment;
  data.com = inverse_mass * first_moment;
  return data.com;
}

const Eigen::Matrix<double, 3, Eigen::Dynamic>& computeCenterOfMassJacobian(const Model& model, Data& data) {
  detail::checkData(model, data);
  detail::requireLevel(data, KinematicsLevel::Positions, "computeCenterOfMassJacobian");
  detail::placeBodyInertias(model, data);
  detail::accumulateComposites(model, data);
  detail::fillCompositeProducts(model, data, {false, true, false});
  return data.Jcom;
}

const Eigen::Vector3d& computeCenterOfMassAccelerationBias(const Model& model, Data& data) {
  detail::checkData(model, data);
  detail::requireLevel(data, KinematicsLevel::Velocities, "computeCenterOfMassAccelerationBias");
  detail::placeBodyInertias(model, data);
  detail::comVelocityTermsFromBodies(model, data, true);
  return data.com_acceleration_bias;
}

const Vector6d& computeCentroidalMomentum(const Model& model, Data& data) {
  detail::checkData(model, data);
  detail::requireLevel(data, KinematicsLevel::Velocities, "computeCentroidalMomentum");
  detail::placeBodyInertias(model, data);
  detail::comVelocityTermsFromBodies(model, data, false);
  return data.centroidal_momentum;
}

const Eigen::Matrix<double, 6, Eigen::Dynamic>& computeCentroidalMomentumMatrix(const Model& model, Data& data) {
  detail::checkData(model, data);
  detail::requireLevel(data, KinematicsLevel::Positions, "computeCentroidalMomentumMatrix");
  detail::placeBodyInertias(model, data);
  detail::accumulateComposites(model, data);
  detail::fillCompositeProducts(model, data, {false, false, true});
  return data.Ag;
}

// ---- forwardKinematics first (it checks q and v), then the same ----

const Eigen::Vector3d& computeCenterOfMass(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  forwardKinematics(model, data, q);
  return computeCenterOfMass(model, data);
}

const Eigen::Vector3d& computeCenterOfMassVelocity(const Model& model, Data& data,
                                                   const Eigen::Ref<const Eigen::VectorXd>& q,
                                                   const Eigen::Ref<const Eigen::VectorXd>& v) {
  forwardKinematics(model, data, q, v);
  computeCenterOfMass(model, data);
  return data.com_velocity;
}

const Eigen::Matrix<double, 3, Eigen::Dynamic>& computeCenterOfMassJacobian(
    const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  forwardKinematics(model, data, q);
  return computeCenterOfMassJacobian(model, data);
}

const Eigen::Vector3d& computeCenterOfMassAccelerationBias(const Model& model, Data& data,
                                                           const Eigen::Ref<const Eigen::VectorXd>& q,
                                                           const Eigen::Ref<const Eigen::VectorXd>& v) {
  forwardKinematics(model, data, q, v);
  return computeCenterOfMassAccelerationBias(model, data);
}

const Vector6d& computeCentroidalMomentum(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                          const Eigen::Ref<const Eigen::VectorXd>& v) {
  forwardKinematics(model, data, q, v);
  return computeCentroidalMomentum(model, data);
}

const Eigen::Matrix<double, 6, Eigen::Dynamic>& computeCentroidalMomentumMatrix(
    const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  forwardKinematics(model, data, q);
  return computeCentroidalMomentumMatrix(model, data);
}

}  // namespace dbm
