// Data: every buffer sized once, for its model.
#include <dbm/dynamics/data.hpp>

#include "../common/validate.hpp"

namespace dbm {

namespace {
const Model& requireFinalized(const Model& model) {
  if (!model.finalized)
    detail::fail("model has joints or inertias added after finalize(); call model.finalize() first");
  return model;
}
}  // namespace

Data::Data(const Model& model)
    : oMi(requireFinalized(model).njoints),
      ov(model.njoints, Vector6d::Zero()),
      oa(model.njoints, Vector6d::Zero()),
      oa_rnea(model.njoints, Vector6d::Zero()),
      of(model.njoints, Vector6d::Zero()),
      oinertia(model.njoints),
      ocomposite(model.njoints),
      J(Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, model.nv)),
      H(Eigen::MatrixXd::Zero(model.nv, model.nv)),
      tau(Eigen::VectorXd::Zero(model.nv)),
      nle(Eigen::VectorXd::Zero(model.nv)),
      Jcom(Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, model.nv)),
      Ag(Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, model.nv)),
      model_nq(model.nq),
      model_nv(model.nv),
      model_njoints(model.njoints) {}

}  // namespace dbm
