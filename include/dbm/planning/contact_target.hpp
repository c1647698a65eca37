#pragma once
// Where a limb should touch the world: a contact site of the model, the contact it makes there
// (its polygon and friction pyramid, in the site's frame) and the placement that frame must take.
#include <dbm/dynamics/model.hpp>
#include <dbm/geometry/contact.hpp>
#include <dbm/geometry/stance.hpp>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace dbm::planning {

/// A contact the posture generator must make. Surface and line contacts fix the whole placement
/// of the site's frame (rotation: its axes in world coordinates; position: its origin), so the
/// sole lies flat on its surface; a point contact fixes only where its point is
/// (position + rotation * (location, 0)); its rotation orients the friction pyramid (z: the
/// surface normal, pointing into the robot).
struct ContactTarget {
  std::string site;  ///< a contact site of the model, or the name of any of its frames
  Contact contact;   ///< in the site frame; e.g. Contact::fromSite(site, cone) or a partial() of it
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();

  ContactTarget(std::string site_name, Contact contact_in_site, const Eigen::Matrix3d& rotation_in_world,
                const Eigen::Vector3d& position_in_world)
      : site(std::move(site_name)),
        contact(std::move(contact_in_site)),
        rotation(rotation_in_world),
        position(position_in_world) {}

  /// World point the contact's wrench refers to (as PlacedContact::referencePoint).
  Eigen::Vector3d referencePoint() const;
};

/// The model frame of a target's site: the site's frame for a contact site, else the frame of
/// that name. Throws std::invalid_argument naming the site and listing the model's contact sites.
int targetFrame(const Model& model, const std::string& site);

/// Throws std::invalid_argument naming the bad field: an unknown site, two targets on the same
/// site, a rotation that is not one, a non-finite position; `what` prefixes the message.
void validateTargets(const Model& model, const std::vector<ContactTarget>& targets, const char* what = "contacts");

/// The stance the targets make: one contact per target, named by its site, in the given order,
/// placed where the target says (so F_ext follows that order).
Stance makeStance(const std::vector<ContactTarget>& targets, HullBackend backend = HullBackend::Qhull);

}  // namespace dbm::planning
