#pragma once
// Limb-by-limb contact sequences (paper section 5.2): move one limb at a time along a direction,
// asking the DBM before each lift whether the other contacts can hold the robot, and when they
// cannot, first moving the limb whose contact is to blame.
#include <dbm/dynamics/model.hpp>
#include <dbm/planning/contact_target.hpp>
#include <dbm/planning/posture_generator.hpp>
#include <dbm/planning/world.hpp>

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace dbm::planning {

struct PlannerOptions {
  /// World direction of travel (normalised; on each surface the limb moves along its projection
  /// onto the surface's plane). Zero: the robot's right, from the heading of the start's line and
  /// surface contacts (horizontal mean of their frames' x axes, turned -90 degrees about z).
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  /// Posture to stay close to (nq); empty: the start posture.
  Eigen::VectorXd reference;
  /// Posture of the start stance (nq); empty: solved by the posture generator from `reference`
  /// (or the neutral configuration when that is empty too).
  Eigen::VectorXd start_q;
  /// The paper's CoM task (its CoM follows a trajectory): when finite, each posture's CoM is drawn
  /// (cost posture.com_weight) to a target at the previous posture's CoM height: along the
  /// direction of travel d, the mean of the contacts that will hold the robot during the next lift
  /// (the weight shifts before each lift); across it (a = z x d, the robot's front when it walks
  /// to its right), the mean of all contacts; plus com_lean = (lean along a, lean along d), metres.
  /// NaN: the CoM is left free.
  Eigen::Vector2d com_lean = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// How far (m) a landing point may lie from a surface's plane, and outside its polygon.
  double landing_tolerance = 1e-3;
  /// Consecutive out-of-order moves allowed before the plan gives up (a guard against cycles).
  int max_reorders = 3;
  PostureOptions posture;

  /// Throws std::invalid_argument naming the bad field.
  void validate(const Model& model) const;
};

/// One limb move.
struct PlanStep {
  std::string limb;      ///< contact site that moved
  std::string surface;   ///< the surface it landed on
  ContactTarget target;  ///< where it landed (its contact takes the surface's mu)
  Eigen::VectorXd q;     ///< posture after the step (all contacts made)
  /// checkMotion margin of the other contacts at the posture before the lift (N; the limb could be
  /// lifted because it was >= 0; -inf when they could not produce the needed wrench at all).
  double margin_before = -kInf;
  bool reordered = false;  ///< the cycle's next limb could not be lifted, so this one moved first
  std::string reason;      ///< why the order changed (empty otherwise)
  PostureResult posture;   ///< the posture generator's full answer for the step
};

struct ContactPlan {
  std::vector<ContactTarget> start;
  Eigen::VectorXd start_q;
  std::vector<std::string> cycle;
  std::vector<PlanStep> steps;
  bool complete = false;   ///< all the steps asked for were planned
  std::string reason;      ///< why the plan stopped early (empty when complete)
  double plan_time = 0.0;  ///< seconds

  /// The plan as JSON (start, steps with their targets, postures and margins; numbers that are
  /// not finite written as null).
  std::string toJson() const;
  /// Writes toJson() to a file; throws std::invalid_argument when it cannot be written.
  void toJson(const std::string& path) const;
};

/// The §5.2 planner. Before lifting the cycle's next limb, canBreak at the current posture tells
/// whether the others can hold the robot. If they can, the limb moves `stride` metres along the
/// direction on its surface (onto whichever surface lies there, whose mu its contact then takes)
/// and the posture generator finds the new posture, warm-started from the current one. If they
/// cannot, the blocking contact is the other contact of lowest mu (ties: in cycle order after the
/// limb), among those of less than the world's largest mu, with which, raised to that mu, the
/// others could hold the robot; it moves first (reordered, with the reason) and the cycle resumes at the
/// blocked limb. The plan stops early, with the reason, when no contact is to blame, a limb has no
/// surface to land on, or a posture cannot be found.
///
/// Throws std::invalid_argument for bad input: start targets as in validateTargets, a cycle that
/// is empty or names a limb (contact site) that is not in the start, stride not finite and > 0,
/// steps < 0, bad options.
ContactPlan planContacts(const Model& model, const World& world, const std::vector<ContactTarget>& start,
                         const std::vector<std::string>& cycle, double stride, int steps,
                         const PlannerOptions& options = {});

/// A scripted plan: one step per stance of `phases` (each the whole stance after the step),
/// solved in order, warm-started from the previous posture. The step's limb is the first contact
/// site placed anew (moved or appearing), else the first whose contact changed in place, else the
/// first that went away; its surface the world surface under it (empty for a lift); its
/// margin_before that of the previous stance without the limb (a lift or a move) or whole (a new
/// contact), at the previous posture; its reason the phase's description. Stops early when a
/// posture cannot be found. Throws std::invalid_argument when a phase places (moves or adds) more
/// than one contact site: one limb moves per step.
struct Phase {
  std::string description;
  std::vector<ContactTarget> contacts;
};
ContactPlan planPhases(const Model& model, const World& world, const std::vector<ContactTarget>& start,
                       const std::vector<Phase>& phases, const PlannerOptions& options = {});

}  // namespace dbm::planning
