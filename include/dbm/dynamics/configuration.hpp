#pragma once
// Operations on configurations: the floating base's quaternion makes q a manifold point, so
// q ⊕ v and q1 ⊖ q0 go through the SE(3) exponential and logarithm.
#include <Eigen/Core>
#include <cstdint>

#include <dbm/dynamics/model.hpp>

namespace dbm {

/// q ⊕ v: the configuration reached from q after moving with constant velocity v for unit time
/// (pass v * dt). For the free joint the base twist is constant in the base frame.
void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> q_out);
Eigen::VectorXd integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& v);

/// q1 ⊖ q0: the velocity v with integrate(q0, v) = q1.
void difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                const Eigen::Ref<const Eigen::VectorXd>& q1, Eigen::Ref<Eigen::VectorXd> v_out);
Eigen::VectorXd difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                           const Eigen::Ref<const Eigen::VectorXd>& q1);

/// Base at the origin with identity orientation, joints at 0 (clamped into their limits).
Eigen::VectorXd neutralConfiguration(const Model& model);

/// Uniform joint angles within limits (unbounded joints in [-pi, pi]), a uniformly random base
/// orientation and a base position in [-1, 1]^3. Deterministic for a given seed.
Eigen::VectorXd randomConfiguration(const Model& model, std::uint64_t seed);

/// Throws std::invalid_argument unless q has size nq, is finite and its quaternion has unit norm
/// (to 1e-6). `name` appears in the message.
void checkConfiguration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, const char* name = "q");

}  // namespace dbm
