#pragma once
// The two halves of forward kinematics, without input checks, for algorithms that have
// already checked their inputs (internal).
#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>

namespace dbm::detail {

/// data.oMi and data.J at q.
void placeJoints(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);
/// data.ov and data.oa (q̈ = 0, no gravity) from v; needs placeJoints first.
void propagateVelocities(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace dbm::detail
