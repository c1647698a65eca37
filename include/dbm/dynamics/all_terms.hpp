#pragma once
// Everything one control tick needs from the model, from a single forward pass.
#include <Eigen/Core>

#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>

namespace dbm {

/// One forwardKinematics(q, v) pass, then from it: H, h0 (data.nle), the CoM, its velocity,
/// Jacobian and acceleration bias, and the centroidal momentum and its matrix. The pass stays in
/// data, so getFrameJacobian, getFrameAccelerationBias, ... can read any frame afterwards.
void computeAllTerms(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace dbm
