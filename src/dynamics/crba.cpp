// Joint-space inertia by the composite rigid body algorithm (world-frame variant).
#include <dbm/dynamics/inertia_matrix.hpp>

#include <dbm/dynamics/kinematics.hpp>

#include "checks.hpp"
#include "mass_properties.hpp"

namespace dbm {

const Eigen::MatrixXd& computeInertiaMatrix(const Model& model, Data& data) {
  detail::checkData(model, data);
  detail::requireLevel(data, KinematicsLevel::Positions, "computeInertiaMatrix");
  detail::placeBodyInertias(model, data);
  detail::accumulateComposites(model, data);
  detail::fillCompositeProducts(model, data, {true, false, false});
  return data.H;
}

const Eigen::MatrixXd& crba(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  forwardKinematics(model, data, q);
  return computeInertiaMatrix(model, data);
}

}  // namespace dbm
