// Joint-space inertia by the composite rigid body algorithm (world-frame variant).
#include <dbm/dynamics/inertia_matrix.hpp>

#include "checks.hpp"
#include "forward_pass.hpp"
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
  detail::checkData(model, data);
  checkConfiguration(model, q);
  data.level = KinematicsLevel::None;
  detail::placeJoints(model, data, q);
  data.level = KinematicsLevel::Positions;
  return computeInertiaMatrix(model, data);
}

}  // namespace dbm
