#pragma once
// Centre of mass, its Jacobian and acceleration bias, and the centroidal momentum. Each one
// comes in two forms (see dbm/dynamics.hpp): compute*(model, data, q[, v]) runs
// forwardKinematics first; compute*(model, data) starts from the last forwardKinematics pass.
// Both write data and return a reference to the member they filled.
#include <Eigen/Core>

#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>

namespace dbm {

/// Total mass of the bodies that move with the joints (same as model.total_mass).
double totalMass(const Model& model);

// ---- from the last forward pass (forwardKinematics with or without v, as each one needs) ----

/// data.com; also data.com_velocity and data.centroidal_momentum when the pass had v.
const Eigen::Vector3d& computeCenterOfMass(const Model& model, Data& data);
/// 3 x nv CoM Jacobian (data.Jcom); also sets data.com.
const Eigen::Matrix<double, 3, Eigen::Dynamic>& computeCenterOfMassJacobian(const Model& model, Data& data);
/// J̇_C v: the CoM acceleration when q̈ = 0 (data.com_acceleration_bias); also sets com,
/// com_velocity and centroidal_momentum. Needs v in the pass.
const Eigen::Vector3d& computeCenterOfMassAccelerationBias(const Model& model, Data& data);
/// Centroidal momentum [linear; angular about the CoM] in world axes (data.centroidal_momentum);
/// also sets com and com_velocity. Needs v in the pass.
const Vector6d& computeCentroidalMomentum(const Model& model, Data& data);
/// 6 x nv centroidal momentum matrix A_G with centroidal momentum = A_G v (data.Ag); also sets com.
const Eigen::Matrix<double, 6, Eigen::Dynamic>& computeCentroidalMomentumMatrix(const Model& model, Data& data);

// ---- running forwardKinematics(q[, v]) first, then the function above ----

const Eigen::Vector3d& computeCenterOfMass(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);
/// data.com_velocity (and data.com).
const Eigen::Vector3d& computeCenterOfMassVelocity(const Model& model, Data& data,
                                                   const Eigen::Ref<const Eigen::VectorXd>& q,
                                                   const Eigen::Ref<const Eigen::VectorXd>& v);
const Eigen::Matrix<double, 3, Eigen::Dynamic>& computeCenterOfMassJacobian(const Model& model, Data& data,
                                                                            const Eigen::Ref<const Eigen::VectorXd>& q);
const Eigen::Vector3d& computeCenterOfMassAccelerationBias(const Model& model, Data& data,
                                                           const Eigen::Ref<const Eigen::VectorXd>& q,
                                                           const Eigen::Ref<const Eigen::VectorXd>& v);
const Vector6d& computeCentroidalMomentum(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                          const Eigen::Ref<const Eigen::VectorXd>& v);
const Eigen::Matrix<double, 6, Eigen::Dynamic>& computeCentroidalMomentumMatrix(
    const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace dbm
