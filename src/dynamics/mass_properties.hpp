#pragma once
// Steps shared by CRBA, RNEA, the CoM and the centroidal quantities (internal). None of them
// checks inputs or allocates.
#include <dbm/data.hpp>
#include <dbm/model.hpp>

namespace dbm::detail {

/// data.oinertia from the placements of the last forward pass.
void placeBodyInertias(const Model& model, Data& data);
/// data.ocomposite: each body plus its subtree (needs placeBodyInertias); ocomposite[0] is the
/// whole moving robot (bodies welded to the world excluded).
void accumulateComposites(const Model& model, Data& data);

/// Column products of the composite inertias with the motion subspaces, feeding H, the CoM
/// Jacobian and the centroidal momentum matrix. Needs accumulateComposites.
void fillInertiaMatrix(const Model& model, Data& data);
void fillCenterOfMassJacobian(const Model& model, Data& data);       // also sets data.com
void fillCentroidalMomentumMatrix(const Model& model, Data& data);   // also sets data.com

/// Joint forces from per-joint accelerations (no gravity) and data.ov, gravity added here;
/// result in `tau`. Needs placeBodyInertias.
void backwardForces(const Model& model, Data& data, const std::vector<Vector6d>& accelerations,
                    Eigen::VectorXd& tau);

}  // namespace dbm::detail
