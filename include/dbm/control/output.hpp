#pragma once
// What dbm::control::WholeBodyController returns: the tick's answer and, for anyone who wants
// to check it, the tick's problem as plain matrices.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace dbm::control {

/// One task level of a tick's answer.
struct LevelReport {
  std::string name;
  /// |A x - b|^2 + |max(0, C x - upper)|^2 + |max(0, lower - C x)|^2 on hierarchy()'s matrices.
  double residual = 0.0;
  bool satisfied = true;  ///< residual <= ControllerSettings::satisfied_tolerance
  /// The tick solved this level. False only below the level where a time budget stopped the
  /// tick (compute(q, v, time_budget)); such a level's residual is that of the answer kept.
  bool solved = true;
};

/// The answer of one tick. x = [qdd; tau; F_ext].
struct ControlOutput {
  Eigen::VectorXd tau;              ///< actuated joint torques (nv - 6, or nv for a fixed base)
  Eigen::VectorXd qdd;              ///< nv
  Eigen::VectorXd wrenches;         ///< F_ext in contact order (WholeBodyController::layout())
  Eigen::VectorXd x;                ///< [qdd; tau; F_ext]
  std::vector<LevelReport> levels;  ///< one per task level (level 0, the dynamics, not listed)
  /// How many task levels, from the first, this tick solved: all of them unless a time budget
  /// stopped it. The answer holds level 0 and every solved level; the torque limits and contact
  /// stability above the first equality level are always solved.
  int levels_solved = 0;
  double solve_time = 0.0;  ///< seconds for the whole tick
};

/// One level of a tick's problem on x = [qdd; tau; F_ext]: equalities A x = b and inequalities
/// lower <= C x <= upper (absent bounds are +-infinity). A level without equality (inequality)
/// rows has A (C) of shape 0 x len(x).
struct HierarchyLevel {
  std::string name;
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::MatrixXd C;
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
};

/// Where a contact's wrench sits in F_ext.
struct ContactLayout {
  std::string name;
  int offset = 0;
  int size = 0;  ///< 3 (point contact: force) or 6 (line, surface: force and moment)
};

}  // namespace dbm::control
