// Inverse dynamics by recursive Newton-Euler in world coordinates: velocities and
// accelerations go down the tree, body forces come back up.
#include <dbm/dynamics/inverse_dynamics.hpp>

#include <dbm/dynamics/kinematics.hpp>

#include "checks.hpp"
#include "mass_properties.hpp"

namespace dbm {

const Eigen::VectorXd& rnea(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::Ref<const Eigen::VectorXd>& a) {
  detail::checkVelocity(model, a, "a");  // before the pass, so that bad input leaves data as it was
  forwardKinematics(model, data, q, v);  // checks data, q and v
  // The q̈ = 0 accelerations in data.oa plus what a adds: S a carried down the tree.
  data.oa_rnea[0].setZero();
  for (int i = 1; i < model.njoints; ++i) {
    const int iv = model.idx_v[i], n = model.nv_joint[i];
    data.oa_rnea[i] = data.oa_rnea[model.parents[i]] + data.J.middleCols(iv, n) * a.segment(iv, n);
  }
  for (int i = 1; i < model.njoints; ++i) data.oa_rnea[i] += data.oa[i];
  detail::placeBodyInertias(model, data);
  detail::backwardForces(model, data, data.oa_rnea, data.tau);
  return data.tau;
}

const Eigen::VectorXd& nonlinearEffects(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v) {
  forwardKinematics(model, data, q, v);  // checks the inputs, places joints, propagates velocities
  detail::placeBodyInertias(model, data);
  detail::backwardForces(model, data, data.oa, data.nle);
  return data.nle;
}

const Eigen::VectorXd& gravityTorques(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  forwardKinematics(model, data, q);  // checks data and q
  for (int i = 0; i < model.njoints; ++i) {
    data.ov[i].setZero();
    data.oa_rnea[i].setZero();
  }
  data.level = KinematicsLevel::Velocities;  // at rest: v = 0
  for (int i = 0; i < model.njoints; ++i) data.oa[i].setZero();
  detail::placeBodyInertias(model, data);
  detail::backwardForces(model, data, data.oa_rnea, data.tau);
  return data.tau;
}

}  // namespace dbm
