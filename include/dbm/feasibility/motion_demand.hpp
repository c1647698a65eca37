#pragma once
// What a centre-of-mass motion asks of the contacts, and what the feasibility programs answer
// (paper section 3, eq. 19-21).
#include <dbm/qp/result.hpp>
#include <dbm/spatial/types.hpp>

#include <Eigen/Core>
#include <limits>

namespace dbm {

/// What a motion asks of the contacts: m (a_C - g) of force and dL_C/dt of moment about the CoM.
struct MotionDemand {
  double mass = 1.0;                                                ///< kg, finite and > 0
  Eigen::Vector3d com = Eigen::Vector3d::Zero();                    ///< world CoM position, m
  Eigen::Vector3d com_acceleration = Eigen::Vector3d::Zero();       ///< desired a_C, m/s^2
  Eigen::Vector3d angular_momentum_rate = Eigen::Vector3d::Zero();  ///< desired dL_C/dt about the CoM, N m
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);       ///< m/s^2

  /// The wrench the contacts must supply about the CoM: [m (a_C - g); dL_C/dt].
  Vector6d requiredWrench() const;
  /// Throws std::invalid_argument naming the bad field (mass <= 0, NaN or infinite entries).
  void validate() const;
};

/// Outcome of the margin program (eq. 19 with a margin):
///   max t  s.t.  G_C F_ext = [m (a_C - g); dL_C/dt],  Ebar F_ext = 0,  Zbar F_ext >= t,  t <= t_cap.
/// Zbar's rows have unit norm, so t is the distance (in newtons / newton-metres) of the most
/// robust F_ext from the nearest sliding or tipping facet. t_cap = max(1, |m (a_C - g)|): beyond
/// the weight-sized scale, squeezing between contacts could raise t without bound.
struct MotionCheck {
  bool feasible = false;                                     ///< margin >= -tolerance (a valid F_ext exists; eq. 19)
  double margin = -std::numeric_limits<double>::infinity();  ///< t*, -inf when even the equalities fail
  Eigen::VectorXd wrenches;            ///< the F_ext achieving t* (Stance layout), when the equalities hold
  QPStatus status = QPStatus::NotRun;  ///< of the underlying LP (NotRun before any check)
};

/// Outcome of eq. 21 with the smallest shift: min |Delta|^2 s.t. Zbar F >= 0, Ebar F = 0,
/// G_C F = [W; dL/dt] - [0; W x Delta] (W = m (a_C - g)), and optionally |Delta_i| <= bound_i.
struct ComOffset {
  bool feasible = false;                            ///< some shift (within the box) makes the motion feasible
  Eigen::Vector3d delta = Eigen::Vector3d::Zero();  ///< the smallest such shift r_D - r_C (0 when infeasible)
  Eigen::VectorXd wrenches;                         ///< F_ext for the shifted CoM (Stance layout)
  QPStatus status = QPStatus::NotRun;               ///< of the underlying QP (NotRun before any call)
};

}  // namespace dbm
