#pragma once
// The two scenes of the paper's section 5, as data for the built-in humanoid: their worlds, start
// stances and motions (a limb cycle, or the paper's phases), each able to plan itself.
#include <dbm/dynamics/model.hpp>
#include <dbm/planning/contact_planner.hpp>

#include <string>
#include <vector>

namespace dbm::planning {

struct Scene {
  std::string name;
  std::string description;
  World world;
  std::vector<ContactTarget> start;
  /// A cycle scene: limbs moved in this order by planContacts, `stride` metres at a time.
  std::vector<std::string> cycle;
  double stride = 0.0;
  int steps = 0;
  /// A scripted scene: the paper's stances, planned by planPhases.
  std::vector<Phase> phases;
  /// Direction, reference posture and posture settings of the plan.
  PlannerOptions options;

  /// The paper's motion as a plan: planContacts on the cycle, or planPhases on the phases.
  ContactPlan plan(const Model& model) const;
};

/// Section 5.2, walking sideways on a 45-degree slope. World (metres; x forward, y left, z up):
///  - "slope": the plane through the origin descending along +x at 45 degrees (normal
///    (1, 0, 1)/sqrt 2), 2 m down and up the slope and 6 m wide (y in [-3, 3]), mu = 0.8;
///  - "ledge": a horizontal surface at z = 0.65, x in [0.45, 0.80], y in [-3, 3], mu = 0.8: the
///    hands' support ahead of the robot, at about the height of its hips;
///  - "patch": a strip of the ledge, y in [-0.35, -0.25] (0.10 m wide, less than a stride), mu =
///    patch_mu (laid on the ledge, so it wins where both are).
/// The robot faces down the slope (+x), feet at (0, +-0.13, 0) on it (soles along the slope,
/// ankles extended), hands at (0.63, +-0.17, 0.65) on the ledge: on the slope alone it would
/// slide (mu = 0.8 < tan 45), the hands' friction holds it back. It moves to its right (-y):
/// cycle right hand, left hand, right foot, left foot; stride 0.15 m; 14 steps, enough for both
/// events of the paper: the right hand lands on the patch (step 1), so the left hand cannot be
/// lifted and the right hand moves off it first (step 2); the left hand lands on it (step 11), the
/// right foot may still move (12), the left foot may not until the left hand has left it (13).
/// Contacts use the paper's 4-faced pyramid (eq. 6, type A). The CoM task (options.com_lean):
/// the weight shifts onto the next lift's support, leaning 8 cm towards the ledge and 4 cm
/// towards the direction of travel. The reference posture is a crouch facing down the slope.
/// Throws std::invalid_argument when the model lacks the humanoid's sites or joints, or for
/// patch_mu not finite and > 0.
Scene slopeScene(const Model& model, double patch_mu = 0.2);

/// Section 5.1, climbing a 45-degree ramp with the help of handlebars. World (metres; x forward):
///  - "ground": z = 0 for x in [-1, 0.3], y in [-1, 1];
///  - "ramp": rising along +x at 45 degrees from (0.3, 0, 0) to (0.6, 0, 0.3), y in [-1, 1];
///  - "top": z = 0.3 for x in [0.6, 1.5];
///  - "handlebars": a bar at x = 0.7, z = 0.7, y in [-0.4, 0.4]; the fingers push against its
///    forward-facing side, so the hands are point contacts whose normal is +x (they pull the
///    robot forward; friction carries weight);
///  all with mu = 0.8 and the paper's 4-faced pyramid (type A).
/// The robot starts standing on the ground, feet at (0, +-0.1, 0), facing the ramp. Phases (the
/// paper's, with the single supports of the swings made explicit): the left foot lifted (single
/// support); the left foot on the ramp, 0.15 m up it; the left hand, then the right hand, on the
/// handlebars at (0.7, +-0.2, 0.7) (one limb per step); the right foot lifted; the right foot on
/// top at (0.75, -0.1, 0.3) with the left foot reduced to its front-edge line contact (its two
/// front corners); the left foot lifted; the left foot on top at (0.75, 0.1, 0.3). The reference
/// posture is a slight crouch. Throws std::invalid_argument when the model lacks the humanoid's sites or joints.
Scene rampScene(const Model& model);

}  // namespace dbm::planning
