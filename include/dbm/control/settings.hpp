#pragma once
// Tolerances and weights of dbm::control::WholeBodyController.
#include <dbm/geometry/balance_matrix.hpp>
#include <dbm/qp/settings.hpp>

namespace dbm::control {

struct ControllerSettings {
  /// A level is reported satisfied when its residual is at most this (absolute, in the squared
  /// units of its rows).
  double satisfied_tolerance = 1e-8;
  /// The tie-break among the answers left after the last level minimises
  /// |tau|^2 + force_weight * |F_ext|^2 (the second term only decides what tau cannot, i.e.
  /// internal forces of redundant contacts). Must be > 0.
  double force_weight = 1e-4;
  /// Each equality level's QP adds level_regularization * (its |A|^2 / the tie-break's scale)
  /// times the tie-break objective, so that it is strictly convex; this moves the level's
  /// residual by second order only (see whole_body_controller.hpp). Must be > 0.
  double level_regularization = 1e-8;
  /// Rank decisions (contact Jacobian, level bases) treat singular values below this, relative
  /// to the largest, as zero.
  double rank_tolerance = 1e-10;
  /// Convex-hull engine for the contacts' DBMs.
  HullBackend hull_backend = HullBackend::Qhull;
  /// Settings of the internal QP solves (least_violation is managed by the controller). The
  /// solver holds each row to feasibility_tolerance per unit norm of the row on the QP's
  /// variables, whose norms reach ~10-100 for the DBM rows: 1e-10 keeps the forces inside their
  /// DBM to ~1e-8.
  QPSettings qp = defaultQpSettings();

  static QPSettings defaultQpSettings() {
    QPSettings s;
    s.feasibility_tolerance = 1e-10;
    return s;
  }
};

}  // namespace dbm::control
