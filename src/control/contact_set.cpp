#include "contact_set.hpp"

#include <algorithm>

#include "../common/validate.hpp"

namespace dbm::control::detail {

namespace {

bool sameShape(const Contact& a, const Contact& b) {
  return a.kind() == b.kind() && a.vertices().rows() == b.vertices().rows() && a.vertices() == b.vertices() &&
         a.reference() == b.reference() && a.cone().mu() == b.cone().mu() && a.cone().faces() == b.cone().faces() &&
         a.cone().phase() == b.cone().phase();
}

// Where the wrench of a contact refers to, in its frame: the point itself for a point contact,
// the reference point (moments are taken about it) for a line or surface.
Eigen::Vector3d localOffset(const Contact& contact) {
  if (contact.kind() == ContactKind::Point) return {contact.vertices()(0, 0), contact.vertices()(0, 1), 0.0};
  return contact.reference();
}

}  // namespace

ContactSet::ContactSet(const Model& model, HullBackend backend)
    : model_(model), backend_(backend), stance_(backend), J6_(6, model.nv) {}

const BalanceMatrix& ContactSet::dbmOf(const Contact& contact) {
  for (const CachedDbm& c : cache_)
    if (sameShape(c.contact, contact)) return c.dbm;
  cache_.push_back({contact, balanceMatrix(contact, backend_)});
  return cache_.back().dbm;
}

int ContactSet::add(const std::string& frame, const Contact& contact,
                    const std::optional<Eigen::Matrix3d>& surface_rotation) {
  if (!model_.hasFrame(frame)) {
    std::string known;
    for (const Frame& f : model_.frames) known += (known.empty() ? "" : ", ") + f.name;
    dbm::detail::fail("unknown frame '" + frame + "' for a contact (frames: " + known + ")");
  }
  if (has(frame)) dbm::detail::fail("a contact named '" + frame + "' is already there; remove it first");
  if (surface_rotation) {
    if (contact.kind() != ContactKind::Point)
      dbm::detail::fail("surface_rotation of contact '" + frame + "' is only for point contacts: a " +
                        toString(contact.kind()) + " contact lies in its frame's x-y plane");
    dbm::detail::requireRotation(*surface_rotation, "surface_rotation of contact '" + frame + "'");
  }
  const BalanceMatrix& dbm = dbmOf(contact);  // may grow the cache; harmless if a later step throws
  Stance next = stance_;
  const Eigen::Matrix3d R = surface_rotation ? *surface_rotation : Eigen::Matrix3d::Identity();
  next.add(frame, contact, dbm, R, Eigen::Vector3d::Zero());
  Entry entry{model_.frameId(frame), surface_rotation, localOffset(contact)};
  entries_.push_back(entry);
  stance_ = std::move(next);
  refreshLayout();
  return count() - 1;
}

void ContactSet::remove(const std::string& name) {
  if (!has(name)) {
    std::string known;
    for (const ContactLayout& c : layout_) known += (known.empty() ? "" : ", ") + c.name;
    dbm::detail::fail("cannot remove contact '" + name +
                      "': there is none (contacts: " + (known.empty() ? "none" : known) + ")");
  }
  const int index = stance_.indexOf(name);
  Stance next = stance_.without(name);
  entries_.erase(entries_.begin() + index);
  stance_ = std::move(next);
  refreshLayout();
}

bool ContactSet::has(const std::string& name) const {
  return std::any_of(layout_.begin(), layout_.end(), [&](const ContactLayout& c) { return c.name == name; });
}

void ContactSet::refreshLayout() {
  layout_.clear();
  for (const PlacedContact& c : stance_.contacts()) layout_.push_back({c.name, c.offset, c.size});
}

void ContactSet::update(const RobotTerms& terms, Eigen::MatrixXd& Jbar, Eigen::VectorXd& jbarDotV) {
  for (int i = 0; i < count(); ++i) {
    const Entry& e = entries_[static_cast<std::size_t>(i)];
    const PlacedContact& c = stance_.contact(i);
    const Transform frame = terms.placement(e.frame);
    const Eigen::Vector3d offset = frame.rotation * e.local_offset;
    const PointMotion motion = terms.point(e.frame, offset, J6_);
    Jbar.middleRows(c.offset, c.size) = J6_.topRows(c.size);
    jbarDotV.segment(c.offset, c.size) = motion.bias.head(c.size);
    if (c.size == 6) {
      stance_.setPlacement(i, frame.rotation, frame.translation);
    } else {
      // A point contact: its pyramid turns with R, its point stays where the frame puts it.
      const Eigen::Matrix3d R = e.surface_rotation ? *e.surface_rotation : frame.rotation;
      stance_.setPlacement(i, R, frame.translation + offset - R * e.local_offset);
    }
  }
}

void ContactSet::stabilityRows(int i, Eigen::Ref<Eigen::MatrixXd> Z, Eigen::Ref<Eigen::MatrixXd> E) const {
  // Eq. 16: each block acts on the contact-frame wrench R'[F; M] of the world-frame F, M.
  const PlacedContact& c = stance_.contact(i);
  const Eigen::Matrix3d Rt = c.rotation.transpose();
  if (c.size == 3) {
    Z.noalias() = c.pyramid * Rt;
    return;
  }
  Z.leftCols<3>().noalias() = c.dbm.Z.leftCols<3>() * Rt;
  Z.rightCols<3>().noalias() = c.dbm.Z.rightCols<3>() * Rt;
  if (c.equality_count > 0) {
    E.leftCols<3>().noalias() = c.dbm.E.leftCols<3>() * Rt;
    E.rightCols<3>().noalias() = c.dbm.E.rightCols<3>() * Rt;
  }
}

}  // namespace dbm::control::detail
