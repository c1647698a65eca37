#pragma once
// Many contacts placed in the world: the composite DBM (eq. 16) and the contact matrix G_C (eq. 17).
#include <dbm/geometry/balance_matrix.hpp>
#include <dbm/spatial/transform.hpp>

#include <string>
#include <vector>

namespace dbm {

/// One contact of a stance, placed by the rotation R (columns: the contact frame's axes in world
/// coordinates) and position p of its frame origin.
struct PlacedContact {
  std::string name;
  Contact contact;
  Eigen::Matrix3d rotation;
  Eigen::Vector3d position;
  BalanceMatrix dbm;  ///< in the contact frame, computed once when the contact is added
  /// For a point contact, its friction pyramid's face form S (m x 3, eq. 3); empty otherwise.
  Eigen::Matrix<double, Eigen::Dynamic, 3> pyramid;
  int offset = 0;             ///< first index of this contact's wrench in F_ext
  int size = 0;               ///< 3 for a point contact (force only), 6 otherwise (force, moment)
  int inequality_offset = 0;  ///< first row of this contact's block in Zbar
  int inequality_count = 0;   ///< its rows in Zbar (the pyramid's faces for a point contact)
  int equality_offset = 0;    ///< first row of its block in Ebar
  int equality_count = 0;     ///< its rows in Ebar (0 for point and surface contacts)

  /// World point the contact's wrench in F_ext refers to: p + R * reference for line and
  /// surface contacts (their moment is taken about it); for a point contact, where its force
  /// acts, p + R * (location, 0).
  Eigen::Vector3d referencePoint() const {
    if (contact.kind() == ContactKind::Point)
      return position + rotation * Eigen::Vector3d(contact.vertices()(0, 0), contact.vertices()(0, 1), 0.0);
    return position + rotation * contact.reference();
  }
};

/// Where one contact sits in F_ext, Zbar and Ebar (Stance::rowRange).
struct StanceRows {
  int wrench_offset = 0, wrench_size = 0;           ///< its entries of F_ext
  int inequality_offset = 0, inequality_count = 0;  ///< its rows of Zbar
  int equality_offset = 0, equality_count = 0;      ///< its rows of Ebar
};

/// Zbar F_ext >= 0 and Ebar F_ext = 0 for world-frame contact wrenches F_ext.
struct CompositeMatrix {
  Eigen::MatrixXd Z;
  Eigen::MatrixXd E;
};

/// Layout of F_ext: contacts in add() order; for each, its world-frame force (3) followed, for
/// line and surface contacts, by its world-frame moment (3) about referencePoint(). A point
/// contact carries its force alone, applied at its location, and contributes only its friction
/// pyramid rows (eq. 3) to Zbar.
class Stance {
 public:
  explicit Stance(HullBackend backend = HullBackend::Qhull) : backend_(backend) {}

  /// Adds a contact (computing its DBM); names must be unique and non-empty, R a rotation
  /// (orthonormal, det +1, to 1e-9) and p finite. Returns the new contact's index.
  int add(const std::string& name, const Contact& contact, const Eigen::Matrix3d& rotation,
          const Eigen::Vector3d& position);
  /// Adds a contact whose DBM is already known (e.g. shared by both feet).
  int add(const std::string& name, const Contact& contact, const BalanceMatrix& dbm, const Eigen::Matrix3d& rotation,
          const Eigen::Vector3d& position);
  /// Moves contact `index` (or `name`) to a new placement; its DBM, rows and layout stay. The
  /// rotation is checked as in add(). No heap allocation: meant for every control tick.
  void setPlacement(int index, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position);
  void setPlacement(const std::string& name, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position);
  /// A copy without the named contact (throws std::invalid_argument for an unknown name).
  Stance without(const std::string& name) const;

  int contactCount() const { return static_cast<int>(contacts_.size()); }
  const PlacedContact& contact(int index) const;
  /// Index of the named contact; throws std::invalid_argument naming it when unknown.
  int indexOf(const std::string& name) const;
  const std::vector<PlacedContact>& contacts() const { return contacts_; }
  HullBackend backend() const { return backend_; }

  /// Where contact `index` sits in F_ext, Zbar and Ebar.
  StanceRows rowRange(int index) const;

  /// Length of F_ext.
  int wrenchSize() const { return wrenchSize_; }
  int inequalityCount() const { return inequalityCount_; }
  int equalityCount() const { return equalityCount_; }

  CompositeMatrix compositeMatrix() const;
  /// Fills Zbar (inequalityCount x wrenchSize) and Ebar (equalityCount x wrenchSize); no heap
  /// allocation when both already have those sizes.
  void compositeMatrix(Eigen::MatrixXd& Z, Eigen::MatrixXd& E) const;

  /// G_C (6 x wrenchSize): the total wrench of all contacts about the point com.
  Eigen::MatrixXd contactMatrix(const Eigen::Vector3d& com) const;
  /// As above into G (no heap allocation when G is already 6 x wrenchSize).
  void contactMatrix(const Eigen::Vector3d& com, Eigen::MatrixXd& G) const;

 private:
  int indexInRange(int index) const;  // throws naming an index outside [0, contactCount())
  HullBackend backend_;
  std::vector<PlacedContact> contacts_;
  int wrenchSize_ = 0;
  int inequalityCount_ = 0;
  int equalityCount_ = 0;
};

}  // namespace dbm
