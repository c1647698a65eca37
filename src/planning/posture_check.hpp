#pragma once
// The after-the-solve check of a posture (internal to dbm::planning): every constraint of the
// posture problem recomputed with the library's public kinematics and dynamics (frame
// placements and Jacobians, gravityTorques, centerOfMass, the stance's G_C and Zbar, checkMotion),
// none of the solver's own evaluations, against the tolerances of posture_generator.hpp.
#include <dbm/dynamics/data.hpp>
#include <dbm/dynamics/model.hpp>
#include <dbm/geometry/stance.hpp>
#include <dbm/planning/posture_generator.hpp>

namespace dbm::planning::detail {

/// Fills result's q (joints clamped into their limits when outside by <= 1e-9), wrenches, torques,
/// contact_errors, com, margin, success and reason. `stance` holds the contacts at their targets.
void checkPosture(const Model& model, Data& data, const PostureRequest& request, const Stance& stance,
                  const Eigen::VectorXd& q, const Eigen::VectorXd& wrenches, PostureResult& result);

}  // namespace dbm::planning::detail
