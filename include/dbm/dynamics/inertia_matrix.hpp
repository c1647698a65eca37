#pragma once
// The joint-space inertia matrix H(q) by the composite rigid body algorithm.
#include <Eigen/Core>

#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>

namespace dbm {

/// Full symmetric H(q) in data.H; runs forwardKinematics(q) first (left in data).
const Eigen::MatrixXd& crba(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

/// H from the placements of the last forwardKinematics pass (no kinematics recomputed).
const Eigen::MatrixXd& computeInertiaMatrix(const Model& model, Data& data);

}  // namespace dbm
