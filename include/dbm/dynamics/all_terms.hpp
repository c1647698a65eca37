#pragma once
// Everything one control tick needs from the model, from a single forward pass.
#include <Eigen/Core>

#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>

namespace dbm {

/// Fills data with: placements, velocities and q̈ = 0 accelerations (so frameJacobian and
/// frameAccelerationBias can be read for any frame afterwards), H, h0 (data.nle), the CoM,
/// its velocity, Jacobian and acceleration bias, and the centroidal momentum and its matrix.
void computeAllTerms(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace dbm
