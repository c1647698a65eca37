#pragma once
// The controller's contacts (internal): which model frame holds each one, the DBM of every
// contact shape seen so far (computed once), the stance they form, and per tick their
// placements, the contact Jacobian Jbar and Jbar-dot v.
#include <dbm/control/output.hpp>
#include <dbm/dynamics/model.hpp>
#include <dbm/geometry/balance_matrix.hpp>
#include <dbm/geometry/contact.hpp>
#include <dbm/geometry/stance.hpp>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "robot_terms.hpp"

namespace dbm::control::detail {

class ContactSet {
 public:
  ContactSet(const Model& model, HullBackend backend);

  /// See WholeBodyController::addContact. Strong guarantee: unchanged when it throws.
  int add(const std::string& frame, const Contact& contact, const std::optional<Eigen::Matrix3d>& surface_rotation);
  void remove(const std::string& name);
  bool has(const std::string& name) const;

  int count() const { return stance_.contactCount(); }
  int wrenchSize() const { return stance_.wrenchSize(); }
  const Stance& stance() const { return stance_; }
  const std::vector<ContactLayout>& layout() const { return layout_; }

  /// Places every contact at the frames' placements of the last RobotTerms::compute and fills
  /// Jbar (wrenchSize x nv) and Jbar-dot v (wrenchSize). No heap allocation.
  void update(const RobotTerms& terms, Eigen::MatrixXd& Jbar, Eigen::VectorXd& jbarDotV);

  /// Contact i's rows of the composite DBM (eq. 16) as placed by the last update(): Z (its
  /// inequality rows x its wrench size) and E (its equality rows x its wrench size).
  void stabilityRows(int i, Eigen::Ref<Eigen::MatrixXd> Z, Eigen::Ref<Eigen::MatrixXd> E) const;

 private:
  struct Entry {
    int frame = 0;
    std::optional<Eigen::Matrix3d> surface_rotation;
    Eigen::Vector3d local_offset;  // the point the wrench refers to, in the frame
  };
  struct CachedDbm {
    Contact contact;
    BalanceMatrix dbm;
  };
  const BalanceMatrix& dbmOf(const Contact& contact);
  void refreshLayout();

  const Model& model_;
  HullBackend backend_;
  Stance stance_;
  std::vector<Entry> entries_;  // in stance order
  std::vector<CachedDbm> cache_;
  std::vector<ContactLayout> layout_;
  Eigen::MatrixXd J6_;  // 6 x nv scratch
};

}  // namespace dbm::control::detail
