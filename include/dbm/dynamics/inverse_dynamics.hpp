#pragma once
// Inverse dynamics by the recursive Newton-Euler algorithm, in world coordinates. Each function
// runs forwardKinematics(q, v) first and leaves it in data.
#include <Eigen/Core>

#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>

namespace dbm {

/// Joint forces tau = H(q) a + h0(q, v) in data.tau (the free joint's part is the base wrench
/// in the base frame).
const Eigen::VectorXd& rnea(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& a);

/// h0(q, v) = C(q, v) v + g(q) in data.nle: rnea with a = 0.
const Eigen::VectorXd& nonlinearEffects(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v);

/// Gravity alone, g(q), in data.tau. The pass left in data is the one of (q, v = 0).
const Eigen::VectorXd& gravityTorques(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace dbm
