// Centre of mass and centroidal momentum, from the per-body world inertias.
#include <dbm/dynamics/center_of_mass.hpp>

#include "checks.hpp"
#include "forward_pass.hpp"
#include "mass_properties.hpp"

namespace dbm {

double totalMass(const Model& model) { return model.total_mass; }

void computeCenterOfMassFromKinematics(const Model& model, Data& data) {
  detail::checkData(model, data);
  detail::requireLevel(data, KinematicsLevel::Positions, "computeCenterOfMassFromKinematics");
  detail::placeBodyInertias(model, data);
  const double mass = model.total_mass;
  const double inverse_mass = mass > 0.0 ? 1.0 / mass : 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  for (int i = 1; i < model.njoints; ++i) first_moment += data.oinertia[i].first_moment;
  data.com = inverse_mass * first_moment;
  if (data.level != KinematicsLevel::Velocities) return;
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
  for (int i = 1; i < model.njoints; ++i) {
    const WorldInertia& body = data.oinertia[i];
    momentum += body.mass * data.ov[i].head<3>() + data.ov[i].tail<3>().cross(body.first_moment);
  }
  data.com_velocity = inverse_mass * momentum;
}

void computeComAccelerationBiasFromKinematics(const Model& model, Data& data) {
  detail::requireLevel(data, KinematicsLevel::Velocities, "computeComAccelerationBiasFromKinematics");
  computeCenterOfMassFromKinematics(model, data);
  const double inverse_mass = model.total_mass > 0.0 ? 1.0 / model.total_mass : 0.0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 1; i < model.njoints; ++i) {
    const BodyInertia& body = model.inertias[i];
    if (body.mass == 0.0) continue;
    const Eigen::Vector3d c = data.oMi[i].act(body.com);
    const Eigen::Vector3d w = data.ov[i].tail<3>();
    const Eigen::Vector3d c_dot = data.ov[i].head<3>() + w.cross(c);
    sum += body.mass * (data.oa[i].head<3>() + data.oa[i].tail<3>().cross(c) + w.cross(c_dot));
  }
  data.com_acceleration_bias = inverse_mass * sum;
}

void computeCentroidalMomentumFromKinematics(const Model& model, Data& data) {
  detail::requireLevel(data, KinematicsLevel::Velocities, "computeCentroidalMomentumFromKinematics");
  computeCenterOfMassFromKinematics(model, data);
  Vector6d about_origin = Vector6d::Zero();
  for (int i = 1; i < model.njoints; ++i) about_origin += data.oinertia[i].momentum(data.ov[i]);
  data.centroidal_momentum.head<3>() = about_origin.head<3>();
  data.centroidal_momentum.tail<3>() = about_origin.tail<3>() - data.com.cross(about_origin.head<3>());
}

namespace {
void positionsOnly(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  detail::checkData(model, data);
  checkConfiguration(model, q);
  data.level = KinematicsLevel::None;
  detail::placeJoints(model, data, q);
  data.level = KinematicsLevel::Positions;
}
void withVelocities(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& v) {
  positionsOnly(model, data, q);
  detail::checkVelocity(model, v, "v");
  detail::propagateVelocities(model, data, v);
  data.level = KinematicsLevel::Velocities;
}
}  // namespace

const Eigen::Vector3d& centerOfMass(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  positionsOnly(model, data, q);
  computeCenterOfMassFromKinematics(model, data);
  return data.com;
}

const Eigen::Vector3d& centerOfMassVelocity(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Eigen::Ref<const Eigen::VectorXd>& v) {
  withVelocities(model, data, q, v);
  computeCenterOfMassFromKinematics(model, data);
  return data.com_velocity;
}

const Eigen::Matrix<double, 3, Eigen::Dynamic>& centerOfMassJacobian(const Model& model, Data& data,
                                                                     const Eigen::Ref<const Eigen::VectorXd>& q) {
  positionsOnly(model, data, q);
  detail::placeBodyInertias(model, data);
  detail::accumulateComposites(model, data);
  detail::fillCenterOfMassJacobian(model, data);
  return data.Jcom;
}

const Eigen::Vector3d& centerOfMassAccelerationBias(const Model& model, Data& data,
                                                    const Eigen::Ref<const Eigen::VectorXd>& q,
                                                    const Eigen::Ref<const Eigen::VectorXd>& v) {
  withVelocities(model, data, q, v);
  computeComAccelerationBiasFromKinematics(model, data);
  return data.com_acceleration_bias;
}

const Vector6d& centroidalMomentum(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& v) {
  withVelocities(model, data, q, v);
  computeCentroidalMomentumFromKinematics(model, data);
  return data.centroidal_momentum;
}

const Eigen::Matrix<double, 6, Eigen::Dynamic>& centroidalMomentumMatrix(const Model& model, Data& data,
                                                                         const Eigen::Ref<const Eigen::VectorXd>& q) {
  positionsOnly(model, data, q);
  detail::placeBodyInertias(model, data);
  detail::accumulateComposites(model, data);
  detail::fillCentroidalMomentumMatrix(model, data);
  return data.Ag;
}

}  // namespace dbm
