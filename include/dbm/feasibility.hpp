#pragma once
// Motion feasibility on a stance (paper section 3, eq. 19-21): can the contacts produce the
// wrench a desired centre-of-mass motion needs, by how much, without which contact, and where
// the centre of mass would have to move if they cannot.
#include <dbm/qp/solver.hpp>
#include <dbm/stance.hpp>

#include <Eigen/Core>
#include <limits>

namespace dbm {

/// What a motion asks of the contacts: m (a_C - g) of force and dL_C/dt of moment about the CoM.
struct MotionDemand {
  double mass = 1.0;                                              ///< kg, finite and > 0
  Eigen::Vector3d com = Eigen::Vector3d::Zero();                  ///< world CoM position, m
  Eigen::Vector3d comAcceleration = Eigen::Vector3d::Zero();      ///< desired a_C, m/s^2
  Eigen::Vector3d angularMomentumRate = Eigen::Vector3d::Zero();  ///< desired dL_C/dt about the CoM, N m
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);     ///< m/s^2

  /// The wrench the contacts must supply about the CoM: [m (a_C - g); dL_C/dt].
  Eigen::Matrix<double, 6, 1> requiredWrench() const;
  /// Throws std::invalid_argument naming the bad field (mass <= 0, NaN or infinite entries).
  void validate() const;
};

/// Outcome of the margin program (eq. 19 with a margin):
///   max t  s.t.  G_C F_ext = [m (a_C - g); dL_C/dt],  Ebar F_ext = 0,  Zbar F_ext >= t,  t <= t_cap.
/// Zbar's rows have unit norm, so t is the distance (in newtons / newton-metres) of the most
/// robust F_ext from the nearest sliding or tipping facet. t_cap = max(1, |m (a_C - g)|): beyond
/// the weight-sized scale, squeezing between contacts could raise t without bound.
struct MotionCheck {
  bool feasible = false;     ///< margin >= -tolerance (a valid F_ext exists; eq. 19)
  double margin = -std::numeric_limits<double>::infinity();  ///< t*, -inf when even the equalities fail
  Eigen::VectorXd wrenches;  ///< the F_ext achieving t* (Stance layout), when the equalities hold
  QPStatus status = QPStatus::Infeasible;  ///< of the underlying LP
};

/// Outcome of eq. 21 with the smallest shift: min |Delta|^2 s.t. Zbar F >= 0, Ebar F = 0,
/// G_C F = [W; dL/dt] - [0; W x Delta] (W = m (a_C - g)), and optionally |Delta_i| <= bound_i.
struct ComOffset {
  bool feasible = false;                          ///< some shift (within the box) makes the motion feasible
  Eigen::Vector3d delta = Eigen::Vector3d::Zero(); ///< the smallest such shift r_D - r_C (0 when infeasible)
  Eigen::VectorXd wrenches;                        ///< F_ext for the shifted CoM (Stance layout)
  QPStatus status = QPStatus::Infeasible;
};

/// Feasibility programs on one stance, with their LP/QP workspaces built once: after
/// construction, check(), canBreak() and comOffset() allocate no heap memory. Consecutive calls
/// warm-start from the previous active set.
class MotionChecker {
 public:
  /// Copies the stance (its geometry is fixed; build a new checker for a new stance).
  /// tolerance: feasibility tolerance on t, relative to max(1, |m (a_C - g)|).
  explicit MotionChecker(const Stance& stance, double tolerance = 1e-9);

  /// (a) + (b): feasibility of the motion and its margin.
  const MotionCheck& check(const MotionDemand& demand);
  /// (c): is the motion still feasible with contact `index` (or `name`) broken?
  bool canBreak(int index, const MotionDemand& demand);
  bool canBreak(const std::string& name, const MotionDemand& demand);
  /// The check with contact `index` broken (its wrench forced to 0, its rows dropped).
  const MotionCheck& checkWithout(int index, const MotionDemand& demand);
  /// (d): the smallest CoM shift that makes the motion feasible; box: |Delta_i| <= box_i
  /// (infinite entries = free; all must be >= 0).
  const ComOffset& comOffset(const MotionDemand& demand,
                             const Eigen::Vector3d& box = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()));

  const Stance& stance() const { return stance_; }
  /// Makes the next calls start cold (from the equalities alone) instead of from the previous
  /// active set, e.g. to time cold solves or after a jump in the demand.
  void resetWarmStart() {
    lastBroken_ = -2;
    offsetWarm_ = false;
  }

 private:
  const MotionCheck& runMargin(const MotionDemand& demand, int broken);

  Stance stance_;
  double tolerance_;
  int w_ = 0, nZ_ = 0, nE_ = 0;
  Eigen::VectorXi zRowBegin_, zRowCount_;  // Zbar rows of each contact
  Eigen::MatrixXd Z_, E_, G_;
  // Margin LP over (F, t).
  QPSolver marginSolver_;
  Eigen::MatrixXd marginH_, marginA_, marginC_;
  Eigen::VectorXd marginG_, marginB_, marginLower_, marginUpper_, marginLb_, marginUb_;
  MotionCheck check_;
  int lastBroken_ = -2;  // which variant the margin solver's active set belongs to
  // Offset QP over (F, Delta).
  QPSolver offsetSolver_;
  Eigen::MatrixXd offsetH_, offsetA_, offsetC_;
  Eigen::VectorXd offsetG_, offsetB_, offsetLower_, offsetUpper_, offsetLb_, offsetUb_;
  ComOffset offset_;
  bool offsetWarm_ = false;
};

/// One-shot helpers (each builds a MotionChecker).
MotionCheck checkMotion(const Stance& stance, const MotionDemand& demand);
bool canBreak(const Stance& stance, const std::string& name, const MotionDemand& demand);
ComOffset comOffset(const Stance& stance, const MotionDemand& demand,
                    const Eigen::Vector3d& box = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()));

}  // namespace dbm
