#pragma once
// Centre of mass, its Jacobian and acceleration bias, and the centroidal momentum.
#include <Eigen/Core>

#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>

namespace dbm {

/// Total mass of the bodies that move with the joints (same as model.total_mass).
double totalMass(const Model& model);

/// CoM position in the world (data.com).
const Eigen::Vector3d& centerOfMass(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);
/// CoM velocity (data.com_velocity); also sets data.com.
const Eigen::Vector3d& centerOfMassVelocity(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Eigen::Ref<const Eigen::VectorXd>& v);
/// 3 x nv CoM Jacobian (data.Jcom); also sets data.com.
const Eigen::Matrix<double, 3, Eigen::Dynamic>& centerOfMassJacobian(const Model& model, Data& data,
                                                                     const Eigen::Ref<const Eigen::VectorXd>& q);
/// J̇_C v: the CoM acceleration when q̈ = 0 (data.com_acceleration_bias); also sets com and com_velocity.
const Eigen::Vector3d& centerOfMassAccelerationBias(const Model& model, Data& data,
                                                    const Eigen::Ref<const Eigen::VectorXd>& q,
                                                    const Eigen::Ref<const Eigen::VectorXd>& v);

/// Centroidal momentum [linear; angular about the CoM] in world axes (data.centroidal_momentum).
const Vector6d& centroidalMomentum(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& v);
/// 6 x nv centroidal momentum matrix A_G with centroidal momentum = A_G v (data.Ag).
const Eigen::Matrix<double, 6, Eigen::Dynamic>& centroidalMomentumMatrix(const Model& model, Data& data,
                                                                         const Eigen::Ref<const Eigen::VectorXd>& q);

// Reusing the last forward pass (forwardKinematics with or without v, as each one needs):
void computeCenterOfMassFromKinematics(const Model& model, Data& data);      // com (+ com_velocity if v known)
void computeComAccelerationBiasFromKinematics(const Model& model, Data& data);  // needs v
void computeCentroidalMomentumFromKinematics(const Model& model, Data& data);   // needs v

}  // namespace dbm
