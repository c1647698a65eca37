#pragma once
// The range of normal ("yaw") torque a contact allows at a given centre of pressure (paper Fig. 4).
#include <dbm/geometry/balance_matrix.hpp>

namespace dbm {

struct TorqueInterval {
  double lower = 0.0;
  double upper = 0.0;
  bool empty = true;  ///< true when no yaw torque makes this CoP and force feasible
};

/// For a contact wrench with force (Fx, Fy, Fz) whose centre of pressure is cop = (x, y) in the
/// contact plane (frame coordinates), returns the interval of its normal torque Mz, the moment
/// component the DBM sees (about the DBM's reference point), as plotted in the paper's Fig. 4.
/// Such a wrench is F at the CoP plus a torque tau about the normal there:
/// M = (cop - reference) x F + (0, 0, tau), so Mz = tau + ((cop - reference) x F)_z.
TorqueInterval yawTorqueRange(const BalanceMatrix& dbm, const Eigen::Vector2d& cop,
                              const Eigen::Vector2d& tangentialForce, double normalForce);

}  // namespace dbm
