#include <dbm/planning/contact_target.hpp>

#include <Eigen/LU>

#include "../common/validate.hpp"

namespace dbm::planning {

Eigen::Vector3d ContactTarget::referencePoint() const {
  // As PlacedContact::referencePoint: a point contact's force acts at its location.
  if (contact.kind() == ContactKind::Point)
    return position + rotation * Eigen::Vector3d(contact.vertices()(0, 0), contact.vertices()(0, 1), 0.0);
  return position + rotation * contact.reference();
}

int targetFrame(const Model& model, const std::string& site) {
  for (const ContactSite& s : model.contact_sites)
    if (s.name == site) return model.frameId(s.frame);
  if (model.hasFrame(site)) return model.frameId(site);
  std::string known;
  for (const ContactSite& s : model.contact_sites) known += (known.empty() ? "" : ", ") + s.name;
  dbm::detail::fail("unknown contact site or frame '" + site +
                    "' (the model's contact sites: " + (known.empty() ? "none" : known) + ")");
}

void validateTargets(const Model& model, const std::vector<ContactTarget>& targets, const char* what) {
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const ContactTarget& t = targets[k];
    const std::string name = std::string(what) + "[" + std::to_string(k) + "] ('" + t.site + "')";
    targetFrame(model, t.site);
    for (std::size_t l = 0; l < k; ++l)
      if (targets[l].site == t.site) dbm::detail::fail(name + ": site '" + t.site + "' has two targets");
    dbm::detail::requireRotation(t.rotation, "rotation of " + name);
    if (!t.position.allFinite()) dbm::detail::requireFinite(t.position, ("position of " + name).c_str());
  }
}

Stance makeStance(const std::vector<ContactTarget>& targets, HullBackend backend) {
  Stance stance(backend);
  for (const ContactTarget& t : targets) stance.add(t.site, t.contact, t.rotation, t.position);
  return stance;
}

}  // namespace dbm::planning
