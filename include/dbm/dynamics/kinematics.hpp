#pragma once
// Forward kinematics and frame quantities: placements, velocities, Jacobians and the
// acceleration bias J̇q̇ of any model frame.
#include <Eigen/Core>

#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>

namespace dbm {

/// Axes in which a frame quantity is expressed; the origin is always the frame's origin.
enum class Reference {
  WorldAligned,  ///< world axes (Pinocchio's LOCAL_WORLD_ALIGNED)
  Local,         ///< the frame's own axes (Pinocchio's LOCAL)
};

/// The pass every other algorithm starts from: joint placements and the world motion subspaces
/// data.J at configuration q.
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);
/// As above, plus spatial velocities and the accelerations produced by v alone (q̈ = 0).
void forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& v);

// The get* functions below only read the last forwardKinematics pass (or computeAllTerms): run
// the pass once per tick, then read as many frames as needed. Each throws std::invalid_argument
// if the pass it needs (with v for velocities and accelerations) has not run.

/// Placement of a frame in the world.
Transform getFramePlacement(const Model& model, const Data& data, int frame);
/// Spatial velocity [linear velocity of the frame origin; angular velocity].
Vector6d getFrameVelocity(const Model& model, const Data& data, int frame, Reference reference);
/// 6 x nv Jacobian with rows [linear; angular]: getFrameVelocity = J v. Writes every entry of J.
void getFrameJacobian(const Model& model, const Data& data, int frame, Reference reference,
                      Eigen::Ref<Eigen::MatrixXd> J);
/// J̇ v: the classical acceleration [linear acceleration of the origin; angular acceleration]
/// the frame has when q̈ = 0, so that its acceleration is J q̈ + getFrameAccelerationBias.
Vector6d getFrameAccelerationBias(const Model& model, const Data& data, int frame, Reference reference);

}  // namespace dbm
