// One forward pass and one backward pass serve every quantity of a control tick.
#include <dbm/dynamics/all_terms.hpp>

#include <dbm/dynamics/kinematics.hpp>

#include "mass_properties.hpp"

namespace dbm {

void computeAllTerms(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v) {
  forwardKinematics(model, data, q, v);  // the only kinematics pass (it checks the inputs)
  detail::placeBodyInertias(model, data);
  detail::accumulateComposites(model, data);
  detail::fillCompositeProducts(model, data, {true, true, true});
  detail::backwardForces(model, data, data.oa, data.nle);
  detail::comVelocityTermsFromBodies(model, data, true);
}

}  // namespace dbm
