#pragma once
// Motion feasibility on a stance (paper section 3, eq. 19-21): can the contacts produce the
// wrench a desired centre-of-mass motion needs, by how much, without which contact, and where
// the centre of mass would have to move if they cannot.
#include <dbm/feasibility/motion_demand.hpp>
#include <dbm/qp/solver.hpp>
#include <dbm/geometry/stance.hpp>

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace dbm {

/// Feasibility programs on one stance, with their LP/QP workspaces built once: after
/// construction, check(), canBreak() and comOffset() allocate no heap memory. Consecutive calls
/// warm-start from the previous active set.
///
/// The margin LP is solved in reduced form. Moving the moment point from the world origin to
/// the CoM c is the invertible map T(c) = [I 0; -[c]x I], so G_C = T(c) G_0 and the equalities
/// read [G_0; Ebar] F = [f; m + c x f; 0] for the demanded wrench (f, m): their matrix does not
/// depend on the demand. The constructor factorises it once per variant (all contacts, and each
/// contact broken) into F = P b + N z (N an orthonormal basis of its null space), and each call
/// solves  max t  s.t.  (Zbar N) z - t >= -Zbar P b,  t <= t_cap  over (z, t): the same t* with
/// 6 + n_eq fewer variables and no equalities (and no LP at all when N is empty). Only the
/// right-hand side follows the demand, so a call first tries the previous optimum's active set:
/// when the least move keeping those constraints tight satisfies all the others, it is optimal
/// (the multipliers do not change) and the solver is not called; otherwise the solver restarts
/// from that active set.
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
  /// Makes the next calls start cold (the solver from no active constraint) instead of from the
  /// previous active set, e.g. to time cold solves or after a jump in the demand.
  void resetWarmStart() {
    for (auto& v : margin_)
      if (v) v->warm = false;
    if (offset_) offset_->warm = false;
  }

 private:
  // The margin LP on the contacts other than `broken` (-1: all of them), in the reduced form
  // described above.
  struct MarginVariant {
    int k = 0;  // free coordinates z (columns of N)
    int m = 0;  // Zbar rows of the contacts in use
    bool checkResidual = false;    // the equalities are rank-deficient: b may be out of range
    Eigen::MatrixXd P;             // w x 6: F0 = P b solves the equalities when b is in range
    Eigen::MatrixXd N;             // w x k, orthonormal columns; zero rows on the broken contact
    Eigen::MatrixXd ZP;            // m x 6: Zbar P (rows of the contacts in use)
    Eigen::MatrixXd residual;      // (6 + n_eq) x 6: [G_0; Ebar] P - [I; 0]
    QPSolver solver;               // over y = (z, t): minimise -t
    Eigen::MatrixXd H, C;          // H = 0; C = [Zbar N, -1]
    Eigen::MatrixXd noEqualities;  // 0 x 0
    Eigen::VectorXd g, lower, ub, b, res;
    Vector6d lastB = Vector6d::Zero();  // b of the last LP solved
    Eigen::VectorXd none;          // empty: no upper side on C, no lower bounds on y
    bool warm = false;
    // The optimum y of the last solve and its active constraints (rows of C; m stands for the
    // bound t <= t_cap), C_A' = Q R (Q orthonormal, R upper triangular). The LP's multipliers
    // depend on C and g only, so while the same constraints can stay active, the least change
    // y + C_A^+ (rhs_A - C_A y) that keeps them tight is optimal for the new demand as soon as
    // it satisfies the other constraints; only then is no LP solved.
    int q = -1;  // active constraints; -1: no active set known
    Eigen::VectorXi active;
    Eigen::MatrixXd Q, R;
    Eigen::VectorXd y, next, step, rowNorm, cy, cNext;  // cy = C y
    MarginVariant(int k, int m, const QPSettings& settings) : k(k), m(m), solver(k + 1, 0, m, settings) {}
    bool resolveOnActiveSet(double cap);  // the shortcut above; false when it does not apply
    void keepActiveSet(const QPResult& r);
  };
  // The offset QP over y = (F, Delta): minimise |Delta|^2 / 2.
  struct OffsetProgram {
    QPSolver solver;
    Eigen::MatrixXd H, A, C;
    Eigen::VectorXd g, b, lower, upper, lb, ub;
    bool warm = false;
    OffsetProgram(int n, int nEq, int nIneq, const QPSettings& settings) : solver(n, nEq, nIneq, settings) {}
  };
  // Builds nothing beyond the stance's matrices: the one-shot helpers build only the program
  // they solve (when first used).
  struct Lazy {};
  MotionChecker(const Stance& stance, double tolerance, Lazy);
  friend MotionCheck checkMotion(const Stance&, const MotionDemand&);
  friend bool canBreak(const Stance&, const std::string&, const MotionDemand&);
  friend ComOffset comOffset(const Stance&, const MotionDemand&, const Eigen::Vector3d&);

  MarginVariant& marginVariant(int broken);  // builds it when missing
  OffsetProgram& offsetProgram();            // builds it when missing
  const MotionCheck& runMargin(const MotionDemand& demand, int broken);

  Stance stance_;
  double tolerance_;
  int w_ = 0, nZ_ = 0, nE_ = 0;
  Eigen::VectorXi zRowBegin_, zRowCount_;  // Zbar rows of each contact
  Eigen::MatrixXd Z_, E_, G_;
  std::vector<std::unique_ptr<MarginVariant>> margin_;  // [0]: all contacts; [1 + i]: contact i broken
  MotionCheck check_;
  std::unique_ptr<OffsetProgram> offset_;
  ComOffset offsetResult_;
};

/// One-shot helpers (each builds a MotionChecker).
MotionCheck checkMotion(const Stance& stance, const MotionDemand& demand);
bool canBreak(const Stance& stance, const std::string& name, const MotionDemand& demand);
ComOffset comOffset(const Stance& stance, const MotionDemand& demand,
                    const Eigen::Vector3d& box = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()));

}  // namespace dbm
