#include <dbm/planning/contact_planner.hpp>

#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/configuration.hpp>
#include <dbm/feasibility/motion_checker.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "../common/validate.hpp"

namespace dbm::planning {

namespace {

std::string number(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

// The same contact (points, reference, pyramid faces and phase) with another friction coefficient.
Contact withMu(const Contact& contact, double mu) {
  const FrictionCone cone(mu, contact.cone().faces(), contact.cone().phase());
  const MatrixX2d& v = contact.vertices();
  switch (contact.kind()) {
    case ContactKind::Point: return Contact::point(cone, v.row(0).transpose(), contact.reference());
    case ContactKind::Line: return Contact::line(v.row(0).transpose(), v.row(1).transpose(), cone, contact.reference());
    case ContactKind::Surface: break;
  }
  return Contact::surface(v, cone, contact.reference());
}

// The smallest rotation taking unit vector a onto unit vector b.
Eigen::Matrix3d rotationBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

// The robot's right from the heading of its line and surface contacts.
Eigen::Vector3d rightOf(const std::vector<ContactTarget>& targets) {
  Eigen::Vector3d heading = Eigen::Vector3d::Zero();
  for (const ContactTarget& t : targets)
    if (t.contact.kind() != ContactKind::Point) heading += t.rotation.col(0);
  heading.z() = 0.0;
  if (heading.norm() < 1e-9)
    dbm::detail::fail(
        "direction is zero and the start has no line or surface contact whose heading gives the robot's right");
  return heading.normalized().cross(Eigen::Vector3d::UnitZ());
}

// Every contact point of a target on the surface's polygon (to tolerance).
bool fits(const Surface& surface, const ContactTarget& target, double tolerance) {
  const MatrixX2d& v = target.contact.vertices();
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const Eigen::Vector3d p = target.position + target.rotation * Eigen::Vector3d(v(i, 0), v(i, 1), 0.0);
    const Eigen::Vector3d local = surface.toLocal(p);
    if (std::abs(local.z()) > tolerance || !surface.containsLocal(local.head<2>(), tolerance)) return false;
  }
  return true;
}

// Same kind and same vertices. Sizes first: Eigen asserts (Debug) or reads past the smaller
// matrix (Release) when compared matrices differ in shape, as a sole and its edge do.
bool sameShape(const Contact& a, const Contact& b) {
  const auto& va = a.vertices();
  const auto& vb = b.vertices();
  return a.kind() == b.kind() && va.rows() == vb.rows() && va.cols() == vb.cols() && va == vb;
}

int indexOfSite(const std::vector<ContactTarget>& targets, const std::string& site) {
  for (std::size_t k = 0; k < targets.size(); ++k)
    if (targets[k].site == site) return static_cast<int>(k);
  return -1;
}

MotionDemand staticDemand(const Model& model, const Eigen::Vector3d& com) {
  MotionDemand demand;
  demand.mass = model.total_mass;
  demand.com = com;
  demand.gravity = model.gravity;
  return demand;
}

// The planner's state and its moves.
class Planner {
 public:
  // direction: of travel (unit; its horizontal part sets the CoM task's axes).
  Planner(const Model& model, const World& world, const PlannerOptions& options, const Eigen::Vector3d& direction)
      : model_(model), world_(world), options_(options), generator_(model, options.posture), data_(model) {
    const Eigen::Vector2d horizontal = direction.head<2>();
    direction_ = horizontal.norm() > 1e-9 ? Eigen::Vector2d(horizontal.normalized()) : Eigen::Vector2d(0.0, -1.0);
  }

  // Solves the start posture; false (with plan.reason) when there is none.
  bool start(const std::vector<ContactTarget>& targets, const std::string& firstLift, ContactPlan& plan) {
    targets_ = targets;
    if (options_.start_q.size() != 0) {
      q_ = options_.start_q;
    } else {
      PostureRequest request;
      request.contacts = targets_;
      request.reference = options_.reference;
      const PostureResult free = generator_.solve(request);
      if (!free.success) {
        plan.reason = "no posture for the start stance: " + free.reason;
        return false;
      }
      q_ = free.q;
      request.com_target = comTarget(targets_, firstLift);
      request.q_init = q_;
      const PostureResult r = request.com_target.size() ? generator_.solve(request) : free;
      if (!r.success) {
        plan.reason = "no posture for the start stance: " + r.reason;
        return false;
      }
      q_ = r.q;
    }
    reference_ = options_.reference.size() != 0 ? options_.reference : q_;
    plan.start_q = q_;
    return true;
  }

  Eigen::Vector3d com() { return computeCenterOfMass(model_, data_, q_); }

  // The margin of the contacts other than `limb` at the current posture (-inf: hopeless).
  double marginWithout(const std::vector<ContactTarget>& targets, int limb) {
    MotionChecker checker(makeStance(targets));
    return checker.checkWithout(limb, staticDemand(model_, com())).margin;
  }
  double margin(const std::vector<ContactTarget>& targets) {
    return checkMotion(makeStance(targets), staticDemand(model_, com())).margin;
  }
  bool canBreak(const std::vector<ContactTarget>& targets, int limb) {
    MotionChecker checker(makeStance(targets));
    return checker.canBreak(limb, staticDemand(model_, com()));
  }

  // Where limb k lands after a stride: its surface, its new target, or why it cannot.
  bool landing(int k, double stride, const Eigen::Vector3d& direction, ContactTarget& out, std::string& surfaceName,
               std::string& why) const {
    const ContactTarget& t = targets_[static_cast<std::size_t>(k)];
    const std::optional<std::size_t> on = world_.surfaceAt(t.referencePoint(), options_.landing_tolerance);
    Eigen::Vector3d step = direction;
    if (on) {
      const Eigen::Vector3d n = world_.surfaces()[*on].normal();
      step -= step.dot(n) * n;  // along the surface the limb stands on
    }
    if (step.norm() < 1e-9) {
      why = t.site + " cannot move: the direction is normal to its surface";
      return false;
    }
    const Eigen::Vector3d position = t.position + stride * step.normalized();
    const Eigen::Vector3d point = t.referencePoint() + (position - t.position);
    const std::optional<std::size_t> to = world_.surfaceAt(point, options_.landing_tolerance);
    if (!to) {
      why = "no surface under " + t.site + " at [" + number(point.x()) + ", " + number(point.y()) + ", " +
            number(point.z()) + "]";
      return false;
    }
    const Surface& s = world_.surfaces()[*to];
    // Same heading, turned onto the new surface when its normal differs.
    const Eigen::Matrix3d rotation = rotationBetween(t.rotation.col(2), s.normal()) * t.rotation;
    out = ContactTarget(t.site, withMu(t.contact, s.mu), rotation, position);
    if (!fits(s, out, options_.landing_tolerance)) {
      why = t.site + " would not fit on surface '" + s.name + "'";
      return false;
    }
    surfaceName = s.name;
    return true;
  }

  // The posture after moving limb k to `target`; false (with why) when none is found.
  bool move(int k, const ContactTarget& target, const std::string& nextLift, PostureResult& result, std::string& why) {
    std::vector<ContactTarget> next = targets_;
    next[static_cast<std::size_t>(k)] = target;
    PostureRequest request;
    request.contacts = next;
    request.reference = reference_;
    request.q_init = q_;
    request.com_target = comTarget(next, nextLift);
    result = generator_.solve(request);
    if (!result.success) {
      why = "no posture with " + target.site + " on its new target: " + result.reason;
      return false;
    }
    targets_ = next;
    q_ = result.q;
    return true;
  }

  // Shifts the weight for lifting limb k (the current stance re-solved with the CoM target of that
  // lift); false when no such posture is found (the posture then stays).
  bool prepare(int k) {
    PostureRequest request;
    request.contacts = targets_;
    request.reference = reference_;
    request.q_init = q_;
    request.com_target = comTarget(targets_, targets_[static_cast<std::size_t>(k)].site);
    if (request.com_target.size() == 0) return true;
    const PostureResult r = generator_.solve(request);
    if (r.success) q_ = r.q;
    return r.success;
  }

  // The contact whose low friction keeps `limb` from being lifted, or -1.
  int blocker(int limb, const std::vector<std::string>& cycle, std::size_t pointer, std::string& why) {
    const double best = world_.largestMu();
    const std::size_t n = cycle.size();
    std::vector<int> order;
    for (std::size_t s = 1; s <= n; ++s) order.push_back(indexOfSite(targets_, cycle[(pointer + s) % n]));
    for (std::size_t k = 0; k < targets_.size(); ++k)
      if (std::find(order.begin(), order.end(), static_cast<int>(k)) == order.end())
        order.push_back(static_cast<int>(k));
    // The most slippery first (a hand on a low-friction patch before a foot on the slope).
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      if (a < 0 || b < 0) return b < 0 && a >= 0;
      return targets_[static_cast<std::size_t>(a)].contact.cone().mu() <
             targets_[static_cast<std::size_t>(b)].contact.cone().mu();
    });
    for (int k : order) {
      if (k == limb || k < 0) continue;
      const ContactTarget& t = targets_[static_cast<std::size_t>(k)];
      if (!(t.contact.cone().mu() < best)) continue;
      std::vector<ContactTarget> better = targets_;
      better[static_cast<std::size_t>(k)].contact = withMu(t.contact, best);
      if (!canBreak(better, limb)) continue;
      const std::optional<std::size_t> on = world_.surfaceAt(t.referencePoint(), options_.landing_tolerance);
      why = targets_[static_cast<std::size_t>(limb)].site +
            " cannot be lifted: the other contacts cannot hold the robot (margin " +
            number(marginWithout(targets_, limb)) + " N), because " + t.site +
            (on ? " on '" + world_.surfaces()[*on].name + "'" : "") + " (mu = " + number(t.contact.cone().mu()) +
            ") would slide; with mu = " + number(best) + " they could, so " + t.site + " moves first";
      return k;
    }
    return -1;
  }

  // The CoM task: along the direction of travel, the mean of the contacts that will hold the robot
  // during the next lift (`lifted`: a site, or none); across it, the mean of all contacts; plus
  // the lean; at the current height. Empty when the CoM is free.
  Eigen::VectorXd comTarget(const std::vector<ContactTarget>& targets, const std::string& lifted) {
    if (!options_.com_lean.allFinite()) return Eigen::VectorXd();
    Eigen::Vector3d all = Eigen::Vector3d::Zero(), support = Eigen::Vector3d::Zero();
    int count = 0;
    for (const ContactTarget& t : targets) {
      all += t.referencePoint() / static_cast<double>(targets.size());
      if (t.site != lifted || targets.size() == 1) {
        support += t.referencePoint();
        ++count;
      }
    }
    support /= count;
    const Eigen::Vector3d along(direction_.x(), direction_.y(), 0.0);
    const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(along);
    const Eigen::Vector3d c = all + along.dot(support - all) * along + options_.com_lean.x() * across +
                              options_.com_lean.y() * along;
    Eigen::VectorXd target(3);
    target << c.x(), c.y(), com().z();
    return target;
  }

  const std::vector<ContactTarget>& targets() const { return targets_; }
  const Eigen::VectorXd& q() const { return q_; }
  PostureGenerator& generator() { return generator_; }
  const Eigen::VectorXd& reference() const { return reference_; }
  void setState(const std::vector<ContactTarget>& targets, const Eigen::VectorXd& q) {
    targets_ = targets;
    q_ = q;
  }

 private:
  const Model& model_;
  const World& world_;
  const PlannerOptions& options_;
  PostureGenerator generator_;
  Data data_;
  std::vector<ContactTarget> targets_;
  Eigen::VectorXd q_, reference_;
  Eigen::Vector2d direction_;
};

}  // namespace

void PlannerOptions::validate(const Model& model) const {
  using dbm::detail::fail;
  dbm::detail::requireFinite(direction, "direction");
  if (reference.size() != 0) checkConfiguration(model, reference, "reference");
  if (start_q.size() != 0) checkConfiguration(model, start_q, "start_q");
  if (std::isnan(com_lean.x()) != std::isnan(com_lean.y()) || std::isinf(com_lean.x()) || std::isinf(com_lean.y()))
    fail("com_lean must be two finite numbers, or NaN for a free CoM, got (" + dbm::detail::show(com_lean.x()) + ", " +
         dbm::detail::show(com_lean.y()) + ")");
  if (!std::isfinite(landing_tolerance) || !(landing_tolerance > 0.0))
    fail("landing_tolerance must be finite and > 0, got " + dbm::detail::show(landing_tolerance));
  if (max_reorders < 0) fail("max_reorders must be >= 0, got " + dbm::detail::show(max_reorders));
  posture.validate();
}

ContactPlan planContacts(const Model& model, const World& world, const std::vector<ContactTarget>& start,
                         const std::vector<std::string>& cycle, double stride, int steps,
                         const PlannerOptions& options) {
  using dbm::detail::fail;
  const auto begin = std::chrono::steady_clock::now();
  options.validate(model);
  if (start.empty()) fail("start must not be empty");
  validateTargets(model, start, "start");
  if (cycle.empty()) fail("cycle must not be empty: it names the limbs to move, in order");
  for (const std::string& limb : cycle)
    if (indexOfSite(start, limb) < 0) {
      std::string known;
      for (const ContactTarget& t : start) known += (known.empty() ? "" : ", ") + t.site;
      fail("cycle names limb '" + limb + "', which is not a contact of the start (" + known + ")");
    }
  if (!std::isfinite(stride) || !(stride > 0.0))
    fail("stride must be finite and > 0, got " + dbm::detail::show(stride));
  if (steps < 0) fail("steps must be >= 0, got " + dbm::detail::show(steps));
  const Eigen::Vector3d direction = options.direction.norm() > 0.0 ? options.direction.normalized() : rightOf(start);

  ContactPlan plan;
  plan.start = start;
  plan.cycle = cycle;
  Planner planner(model, world, options, direction);
  if (!planner.start(start, cycle.front(), plan)) {
    plan.plan_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    return plan;
  }
  std::size_t pointer = 0;
  int reorders = 0;
  while (static_cast<int>(plan.steps.size()) < steps) {
    const int next = indexOfSite(planner.targets(), cycle[pointer]);
    int limb = next;
    std::string reason;
    if (!planner.canBreak(planner.targets(), next)) {
      limb = planner.blocker(next, cycle, pointer, reason);
      if (limb < 0) {
        plan.reason = cycle[pointer] + " cannot be lifted: the other contacts cannot hold the robot (margin " +
                      number(planner.marginWithout(planner.targets(), next)) +
                      " N) and no contact on a low-friction surface is to blame";
        break;
      }
      if (++reorders > options.max_reorders) {
        plan.reason = "more than " + std::to_string(options.max_reorders) + " moves out of order in a row";
        break;
      }
      // The current posture was made ready for the blocked limb: shift the weight for this one.
      if (!planner.prepare(limb) || !planner.canBreak(planner.targets(), limb)) {
        plan.reason = reason + ", but " + planner.targets()[static_cast<std::size_t>(limb)].site +
                      " cannot be lifted either";
        break;
      }
    }
    const double marginBefore = planner.marginWithout(planner.targets(), limb);
    ContactTarget target = planner.targets()[static_cast<std::size_t>(limb)];
    std::string surface, why;
    if (!planner.landing(limb, stride, direction, target, surface, why)) {
      plan.reason = why;
      break;
    }
    // The posture after the move gets ready for the cycle's next lift (the blocked limb again
    // after an out-of-order move).
    const std::string nextLift = limb == next ? cycle[(pointer + 1) % cycle.size()] : cycle[pointer];
    PostureResult posture;
    if (!planner.move(limb, target, nextLift, posture, why)) {
      plan.reason = why;
      break;
    }
    PlanStep step{target.site, surface, target, planner.q(), marginBefore, limb != next, reason, posture};
    plan.steps.push_back(std::move(step));
    if (limb == next) {
      pointer = (pointer + 1) % cycle.size();
      reorders = 0;
    }
  }
  plan.complete = static_cast<int>(plan.steps.size()) == steps;
  plan.plan_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return plan;
}

ContactPlan planPhases(const Model& model, const World& world, const std::vector<ContactTarget>& start,
                       const std::vector<Phase>& phases, const PlannerOptions& options) {
  using dbm::detail::fail;
  const auto begin = std::chrono::steady_clock::now();
  options.validate(model);
  if (start.empty()) fail("start must not be empty");
  validateTargets(model, start, "start");
  if (phases.empty()) fail("phases must not be empty");
  for (std::size_t i = 0; i < phases.size(); ++i) {
    if (phases[i].contacts.empty())
      fail("phase " + std::to_string(i) + " ('" + phases[i].description + "') has no contacts");
    validateTargets(model, phases[i].contacts, ("phase " + std::to_string(i)).c_str());
    // A step moves one limb: a phase placing two (e.g. both hands at once) would be executed as
    // the first one's move, with the second limb's contact never made.
    const std::vector<ContactTarget>& before = i == 0 ? start : phases[i - 1].contacts;
    std::string placed;
    for (const ContactTarget& t : phases[i].contacts) {
      const int k = indexOfSite(before, t.site);
      const ContactTarget* was = k >= 0 ? &before[static_cast<std::size_t>(k)] : nullptr;
      if (was && was->position == t.position && was->rotation == t.rotation) continue;
      if (!placed.empty())
        fail("phase " + std::to_string(i) + " ('" + phases[i].description + "') places both " + placed + " and " +
             t.site + ": one limb per phase");
      placed = t.site;
    }
  }
  ContactPlan plan;
  plan.start = start;
  const Eigen::Vector3d direction = options.direction.norm() > 0.0 ? options.direction.normalized() : rightOf(start);
  Planner planner(model, world, options, direction);
  if (!planner.start(start, std::string(), plan)) {
    plan.plan_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    return plan;
  }
  std::vector<ContactTarget> previous = start;
  for (const Phase& phase : phases) {
    // The limb: the first site placed anew (moved or appearing), else the first whose contact
    // changed in place (e.g. a sole reduced to its edge), else the first that went away.
    const ContactTarget* changed = nullptr;
    for (int pass = 0; pass < 2 && !changed; ++pass)
      for (const ContactTarget& t : phase.contacts) {
        const int k = indexOfSite(previous, t.site);
        const ContactTarget* before = k >= 0 ? &previous[static_cast<std::size_t>(k)] : nullptr;
        const bool moved = !before || before->position != t.position || before->rotation != t.rotation;
        const bool reshaped = before && !sameShape(before->contact, t.contact);
        if (pass == 0 ? moved : reshaped) {
          changed = &t;
          break;
        }
      }
    if (!changed)
      for (const ContactTarget& t : previous)
        if (indexOfSite(phase.contacts, t.site) < 0) {
          changed = &t;
          break;
        }
    if (!changed) changed = &phase.contacts.front();
    PostureRequest request;
    request.contacts = phase.contacts;
    request.reference = planner.reference();
    request.q_init = planner.q();
    request.com_target = planner.comTarget(phase.contacts, std::string());
    const PostureResult posture = planner.generator().solve(request);
    if (!posture.success) {
      plan.reason = "no posture for phase '" + phase.description + "': " + posture.reason;
      break;
    }
    // Before the step: the margin of the previous stance without the limb when it was in it (a
    // lift), else of the whole previous stance; at the previous posture.
    const int k = indexOfSite(previous, changed->site);
    const double marginBefore = k >= 0 && previous.size() > 1 ? planner.marginWithout(previous, k)
                                                              : planner.margin(previous);
    const std::optional<std::size_t> on = world.surfaceAt(changed->referencePoint(), options.landing_tolerance);
    const bool present = indexOfSite(phase.contacts, changed->site) >= 0;
    PlanStep step{changed->site,     on && present ? world.surfaces()[*on].name : std::string(),
                  *changed,          posture.q,
                  marginBefore,      false,
                  phase.description, posture};
    plan.steps.push_back(std::move(step));
    planner.setState(phase.contacts, posture.q);
    previous = phase.contacts;
  }
  plan.complete = plan.steps.size() == phases.size();
  plan.plan_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return plan;
}

}  // namespace dbm::planning
