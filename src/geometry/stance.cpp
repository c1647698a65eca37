#include <dbm/geometry/stance.hpp>

#include <Eigen/LU>
#include <algorithm>

#include "../common/validate.hpp"

namespace dbm {

namespace {

// The message is only built when a check fails: setPlacement runs every tick.
struct ContactField {
  const char* field;
  const std::string& name;
  explicit operator std::string() const { return std::string(field) + " of contact '" + name + "'"; }
};

void requireRotation(const Eigen::Matrix3d& R, const std::string& name) {
  detail::requireRotation(R, ContactField{"rotation", name});
}

void requirePosition(const Eigen::Vector3d& p, const std::string& name) {
  if (!p.allFinite()) detail::requireFinite(p, std::string(ContactField{"position", name}).c_str());
}

// A new contact needs a fresh non-empty name, a proper rotation and a finite position.
void requirePlacement(const std::vector<PlacedContact>& existing, const std::string& name, const Eigen::Matrix3d& R,
                      const Eigen::Vector3d& p) {
  if (name.empty()) detail::fail("contact name must not be empty");
  if (std::any_of(existing.begin(), existing.end(), [&](const PlacedContact& c) { return c.name == name; }))
    detail::fail("a contact named '" + name + "' is already in the stance");
  requireRotation(R, name);
  requirePosition(p, name);
}

}  // namespace

int Stance::add(const std::string& name, const Contact& contact, const Eigen::Matrix3d& rotation,
                const Eigen::Vector3d& position) {
  requirePlacement(contacts_, name, rotation, position);  // before paying for the hull
  return add(name, contact, balanceMatrix(contact, backend_), rotation, position);
}

int Stance::add(const std::string& name, const Contact& contact, const BalanceMatrix& dbm,
                const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position) {
  requirePlacement(contacts_, name, rotation, position);
  if (dbm.Z.rows() == 0) detail::fail("balance matrix of contact '" + name + "' has no rows");
  if ((dbm.reference - contact.reference()).norm() > 1e-12)
    detail::fail("balance matrix of contact '" + name + "' was computed for another reference point");
  detail::requireFinite(dbm.Z, "balance matrix Z");
  detail::requireFinite(dbm.E, "balance matrix E");

  PlacedContact placed{name, contact, rotation, position, dbm, {}, wrenchSize_, 6};
  placed.inequality_offset = inequalityCount_;
  placed.equality_offset = equalityCount_;
  if (contact.kind() == ContactKind::Point) {
    // A point contact carries a force alone, held by its friction pyramid (eq. 3).
    placed.pyramid = contact.cone().faceForm();
    placed.size = 3;
    placed.inequality_count = contact.cone().faces();
  } else {
    placed.inequality_count = static_cast<int>(dbm.Z.rows());
    placed.equality_count = static_cast<int>(dbm.E.rows());
  }
  inequalityCount_ += placed.inequality_count;
  equalityCount_ += placed.equality_count;
  wrenchSize_ += placed.size;
  contacts_.push_back(std::move(placed));
  return contactCount() - 1;
}

Stance Stance::without(const std::string& name) const {
  const int skip = indexOf(name);
  Stance out(backend_);
  for (int i = 0; i < contactCount(); ++i) {
    if (i == skip) continue;
    const PlacedContact& c = contacts_[static_cast<std::size_t>(i)];
    out.add(c.name, c.contact, c.dbm, c.rotation, c.position);
  }
  return out;
}

void Stance::setPlacement(int index, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position) {
  PlacedContact& c = contacts_[static_cast<std::size_t>(indexInRange(index))];
  requireRotation(rotation, c.name);
  requirePosition(position, c.name);
  c.rotation = rotation;
  c.position = position;
}

void Stance::setPlacement(const std::string& name, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position) {
  setPlacement(indexOf(name), rotation, position);
}

StanceRows Stance::rowRange(int index) const {
  const PlacedContact& c = contact(index);
  return {c.offset, c.size, c.inequality_offset, c.inequality_count, c.equality_offset, c.equality_count};
}

int Stance::indexInRange(int index) const {
  if (index < 0 || index >= contactCount())
    detail::fail("contact index " + detail::show(index) + " is out of range [0, " + detail::show(contactCount()) + ")");
  return index;
}

const PlacedContact& Stance::contact(int index) const {
  return contacts_[static_cast<std::size_t>(indexInRange(index))];
}

int Stance::indexOf(const std::string& name) const {
  for (int i = 0; i < contactCount(); ++i)
    if (contacts_[static_cast<std::size_t>(i)].name == name) return i;
  std::string known;
  for (const auto& c : contacts_) known += (known.empty() ? "" : ", ") + c.name;
  detail::fail("no contact named '" + name + "' in the stance (contacts: " + (known.empty() ? "none" : known) + ")");
}

CompositeMatrix Stance::compositeMatrix() const {
  CompositeMatrix out;
  compositeMatrix(out.Z, out.E);
  return out;
}

void Stance::compositeMatrix(Eigen::MatrixXd& Z, Eigen::MatrixXd& E) const {
  // Eq. 16: each block acts on the contact-frame wrench R^T [F; M] of world-frame F, M.
  if (Z.rows() != inequalityCount_ || Z.cols() != wrenchSize_) Z.resize(inequalityCount_, wrenchSize_);
  if (E.rows() != equalityCount_ || E.cols() != wrenchSize_) E.resize(equalityCount_, wrenchSize_);
  Z.setZero();
  E.setZero();
  for (const PlacedContact& c : contacts_) {
    const Eigen::Matrix3d Rt = c.rotation.transpose();
    const int zRow = c.inequality_offset, k = c.inequality_count, eRow = c.equality_offset, e = c.equality_count;
    if (c.size == 3) {
      Z.block(zRow, c.offset, k, 3).noalias() = c.pyramid * Rt;
      continue;
    }
    Z.block(zRow, c.offset, k, 3).noalias() = c.dbm.Z.leftCols<3>() * Rt;
    Z.block(zRow, c.offset + 3, k, 3).noalias() = c.dbm.Z.rightCols<3>() * Rt;
    if (e > 0) {
      E.block(eRow, c.offset, e, 3).noalias() = c.dbm.E.leftCols<3>() * Rt;
      E.block(eRow, c.offset + 3, e, 3).noalias() = c.dbm.E.rightCols<3>() * Rt;
    }
  }
}

Eigen::MatrixXd Stance::contactMatrix(const Eigen::Vector3d& com) const {
  Eigen::MatrixXd G;
  contactMatrix(com, G);
  return G;
}

void Stance::contactMatrix(const Eigen::Vector3d& com, Eigen::MatrixXd& G) const {
  detail::requireFinite(com, "centre of mass");
  // Eq. 17: F_C = sum F_k, M_C = sum (x_k - c) x F_k + M_k.
  if (G.rows() != 6 || G.cols() != wrenchSize_) G.resize(6, wrenchSize_);
  G.setZero();
  for (const PlacedContact& c : contacts_) {
    G.block<3, 3>(0, c.offset).setIdentity();
    G.block<3, 3>(3, c.offset) = spatial::skew(c.referencePoint() - com);
    if (c.size == 6) G.block<3, 3>(3, c.offset + 3).setIdentity();
  }
}

}  // namespace dbm
