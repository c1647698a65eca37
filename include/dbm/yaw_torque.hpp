#pragma once
// The range of normal ("yaw") torque a contact allows at a given centre of pressure (paper Fig. 4).
#include <dbm/balance_matrix.hpp>

namespace dbm {

struct TorqueInterval {
  double lower = 0.0;
  double upper = 0.0;
  bool empty = true;  ///< true when no yaw torque makes this CoP and force feasible
};

/// For a contact wrench with force (Fx, Fy, Fz) whose centre of pressure is cop = (x, y) in the
/// contact plane, returns the interval of torque tau about the contact normal through the CoP:
/// w = [F; (0, 0, 0) + cop x F + (0, 0, tau)] with moments taken about the frame origin.
/// The DBM must have been computed with the reference point at the frame origin.
TorqueInterval yawTorqueRange(const BalanceMatrix& dbm, const Eigen::Vector2d& cop,
                              const Eigen::Vector2d& tangentialForce, double normalForce);

}  // namespace dbm
