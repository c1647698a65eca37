#pragma once
// Steps shared by CRBA, RNEA, the CoM and the centroidal quantities (internal). None of them
// checks inputs or allocates.
#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>

namespace dbm::detail {

/// data.oinertia from the placements of the last forward pass.
void placeBodyInertias(const Model& model, Data& data);
/// data.ocomposite: each body plus its subtree (needs placeBodyInertias); ocomposite[0] is the
/// whole moving robot (bodies welded to the world excluded).
void accumulateComposites(const Model& model, Data& data);

/// What fillCompositeProducts writes.
struct CompositeOutputs {
  bool inertia_matrix = false;     ///< data.H
  bool com_jacobian = false;       ///< data.Jcom
  bool centroidal_matrix = false;  ///< data.Ag
};

/// Products of the composite inertias with the motion subspaces, I_c S_c (the momentum of a
/// subtree moving with one velocity column): projected on the ancestors' subspaces they give H,
/// their linear part over the mass the CoM Jacobian, moved to the CoM the centroidal momentum
/// matrix. Also sets data.com. Needs accumulateComposites.
void fillCompositeProducts(const Model& model, Data& data, CompositeOutputs outputs);

/// From data.oinertia, data.ov and data.oa: com, com_velocity, centroidal_momentum and, if asked,
/// com_acceleration_bias, in one loop over the bodies.
void comVelocityTermsFromBodies(const Model& model, Data& data, bool with_acceleration_bias);

/// Joint forces from per-joint accelerations (no gravity) and data.ov, gravity added here;
/// result in `tau`. Needs placeBodyInertias.
void backwardForces(const Model& model, Data& data, const std::vector<Vector6d>& accelerations, Eigen::VectorXd& tau);

}  // namespace dbm::detail
