// One forward pass and one backward pass serve every quantity of a control tick.
#include <dbm/dynamics/all_terms.hpp>

#include "checks.hpp"
#include "forward_pass.hpp"
#include "mass_properties.hpp"

namespace dbm {

void computeAllTerms(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v) {
  detail::checkData(model, data);
  checkConfiguration(model, q);
  detail::checkVelocity(model, v, "v");
  data.level = KinematicsLevel::None;
  detail::placeJoints(model, data, q);
  detail::propagateVelocities(model, data, v);
  data.level = KinematicsLevel::Velocities;
  detail::placeBodyInertias(model, data);
  detail::accumulateComposites(model, data);
  detail::fillCompositeProducts(model, data, {true, true, true});
  detail::backwardForces(model, data, data.oa, data.nle);
  detail::comVelocityTermsFromBodies(model, data, true);
}

}  // namespace dbm
