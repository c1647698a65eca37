#pragma once
// MotionChecker's implementation: the stance's matrices and the programs of section 3 with
// their solvers (see motion_checker.hpp for the reduced form of the margin LP).
#include <dbm/feasibility/motion_demand.hpp>
#include <dbm/geometry/stance.hpp>
#include <dbm/qp/problem.hpp>
#include <dbm/qp/solver.hpp>

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <vector>

namespace dbm::detail {

// The margin LP on the contacts other than `broken` (-1: all of them), in the reduced form:
// over y = (z, t), minimise -t subject to (Zbar N) z - t >= -Zbar P b and t <= t_cap.
struct MarginVariant {
  int k = 0;                    // free coordinates z (columns of N)
  int m = 0;                    // Zbar rows of the contacts in use
  bool check_residual = false;  // the equalities are rank-deficient: b may be out of range
  Eigen::MatrixXd P;            // w x 6: F0 = P b solves the equalities when b is in range
  Eigen::MatrixXd N;            // w x k, orthonormal columns; zero rows on the broken contact
  Eigen::MatrixXd ZP;           // m x 6: Zbar P (rows of the contacts in use)
  Eigen::MatrixXd residual;     // (6 + n_eq) x 6: [G_0; Ebar] P - [I; 0]
  QPSolver solver;
  // H = 0, g = -e_t and C = [Zbar N, -1] are fixed; each demand changes lower (-Zbar P b) and
  // the cap ub(k) only.
  QPProblem lp;
  Eigen::VectorXd b, res;
  Vector6d last_b = Vector6d::Zero();  // b of the last LP solved
  bool warm = false;
  // The optimum y of the last solve and its active constraints (rows of C; m stands for the
  // bound t <= t_cap), C_A' = Q R (Q orthonormal, R upper triangular). The LP's multipliers
  // depend on C and g only, so while the same constraints can stay active, the least change
  // y + C_A^+ (rhs_A - C_A y) that keeps them tight is optimal for the new demand as soon as
  // it satisfies the other constraints; only then is no LP solved.
  int q = -1;  // active constraints; -1: no active set known
  Eigen::VectorXi active;
  Eigen::MatrixXd Q, R;
  Eigen::VectorXd y, next, step, row_norm, cy, c_next;  // cy = C y

  MarginVariant(int k, int m, const QPSettings& settings);
  bool resolveOnActiveSet(double cap);  // the shortcut above; false when it does not apply
  void keepActiveSet(const QPResult& r);
};

// The offset QP over y = (F, Delta): minimise |Delta|^2 / 2 subject to [G_C, [W]x; Ebar, 0] y =
// [wrench; 0], Zbar F >= 0 and the box on Delta. H, g and C are fixed; A's top rows follow the
// CoM and the force W, b the wrench, the bounds the box.
struct OffsetProgram {
  QPSolver solver;
  QPProblem qp;
  bool warm = false;
  // What the last solve's A, b and bounds were made from (NaN before the first: all differ).
  Eigen::Vector3d com = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Vector6d wrench = Vector6d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d box = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  OffsetProgram(int n, int nEq, int nIneq, const QPSettings& settings)
      : solver(n, nEq, nIneq, settings), qp(n, nEq, nIneq) {}
};

class MotionPrograms {
 public:
  /// Builds the stance's matrices only: each program is built when first used (see buildAll).
  MotionPrograms(const Stance& stance, double tolerance);
  /// Every program up front, so that no later call allocates.
  void buildAll();

  const MotionCheck& check(const MotionDemand& demand, int broken);  // broken = -1: all contacts
  const ComOffset& comOffset(const MotionDemand& demand, const Eigen::Vector3d& box);
  void resetWarmStart();
  const Stance& stance() const { return stance_; }

 private:
  MarginVariant& marginVariant(int broken);  // builds it when missing
  OffsetProgram& offsetProgram();            // builds it when missing

  Stance stance_;
  double tolerance_;
  int w_ = 0, nZ_ = 0, nE_ = 0;
  Eigen::MatrixXd Z_, E_, G_;
  std::vector<std::unique_ptr<MarginVariant>> margin_;  // [0]: all contacts; [1 + i]: contact i broken
  MotionCheck check_;
  std::unique_ptr<OffsetProgram> offset_;
  ComOffset offsetResult_;
};

}  // namespace dbm::detail
