#pragma once
// Applying a QR's Q without heap allocation (internal). Eigen's HouseholderSequence resizes the
// workspace it is given to the destination's column count; a plain VectorXd would then be
// reallocated whenever that count changes, so the workspace here ignores resizes (the buffer is
// sized for the widest destination once).
#include <Eigen/Core>
#include <algorithm>

namespace dbm::control::detail {

struct FixedWorkspace {
  double* buffer;
  void resize(Eigen::Index) {}
  double* data() { return buffer; }
};

/// dst <- Q dst for the Q of a (ColPiv)HouseholderQR; buffer must have >= dst.cols() entries.
/// Sequences of 48 reflectors or more are applied by blocks, which allocates (not the case for
/// the controller's sizes: at most 6 + F_ext's size reflectors).
template <class Qr, class Dest>
void applyQ(const Qr& qr, Dest&& dst, Eigen::VectorXd& buffer) {
  FixedWorkspace workspace{buffer.data()};
  qr.householderQ().applyThisOnTheLeft(dst, workspace);
}

}  // namespace dbm::control::detail
