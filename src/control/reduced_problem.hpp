#pragma once
// The task levels on u, the coordinates of level 0's solutions x = x0 + Phi u (internal).
// Equality levels become G u ~ r; the rows of inequality levels (equality rows among them as
// lower = upper = b, which has the same residual) are stacked into one matrix C with bounds,
// level after level.
//
// u is scaled so that |tau|^2 + |F|^2 = |u|^2 + (linear terms): with W = L L' that metric's
// Hessian on level 0's basis, the basis used is Phi L^-T. Level 0's orthonormal basis mixes
// accelerations and forces, whose torques differ by orders of magnitude; on the scaled one,
// every QP's Hessian is a level's G'G plus eps I (well above rounding), the tie-break's has
// eigenvalues in [force_weight, 1], and each row of torque limits or of a DBM (unit rows on
// tau or on a contact's wrench) has norm <= 1 on u, so that the QP solver's tolerance per unit
// row norm is a tolerance in newtons and newton-metres.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "level_zero.hpp"
#include "task_rows.hpp"

namespace dbm::control::detail {

struct ReducedLevel {
  bool equality = true;  ///< no inequality rows: solved as least squares
  int rows = 0;
  Eigen::MatrixXd G;  ///< equality levels: rows x d
  Eigen::VectorXd r;
  /// A bound of |G| from its factors, sqrt(sum over blocks |M|^2 |Phi rows|^2): the scale that
  /// tells a direction of G from rounding (G is ~0 for a task level 0 already decides, such as
  /// the acceleration of a contact's frame).
  double scale = 0.0;
  int offset = 0;  ///< inequality levels: first row in C
};

class ReducedProblem {
 public:
  /// Shapes for these levels and d entries of u (reallocates when d changes).
  void allocate(const TaskRows& rows, int d);
  /// This tick's rows on u.
  void fill(const TaskRows& rows, const LevelZero& zero, double forceWeight);

  int dimension() const { return d_; }
  const std::vector<ReducedLevel>& levels() const { return levels_; }
  /// Every inequality row on u. Formed on first use in a tick: the cascade reads the rows it
  /// selects (row()) and the norms, and most of the composite DBM's rows are never selected.
  const Eigen::MatrixXd& C() const {
    formAll();
    return C_;
  }
  int inequalityRows() const { return static_cast<int>(C_.rows()); }
  /// Row i of C (formed now if it is not yet).
  Eigen::MatrixXd::ConstRowXpr row(int i) const {
    if (!formed_[static_cast<std::size_t>(i)]) formRow(i);
    return static_cast<const Eigen::MatrixXd&>(C_).row(i);
  }
  /// |C_i| for every row (from each block's Gram matrix on phi(), without forming C).
  const Eigen::VectorXd& rowNorms() const { return norms_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::MatrixXd& tieBreakHessian() const { return Hr_; }
  const Eigen::VectorXd& tieBreakGradient() const { return gr_; }
  /// A lower bound on the tie-break Hessian's smallest eigenvalue (0: none claimed).
  double tieBreakMinEigenvalue() const { return tieBreakMin_; }
  /// x = x0 + phi() u (level 0's basis, scaled as above).
  const Eigen::MatrixXd& phi() const { return phi_; }
  /// out = C u (rows of C), from C's factors: each block of rows is a block's matrix (or I) on a
  /// segment of x - x0 = phi() u, so C u costs phi() u and the blocks' narrow products, a
  /// fraction of C's rows times d.
  void multiplyC(const Eigen::VectorXd& u, Eigen::VectorXd& out) const;

 private:
  int d_ = -1;
  std::vector<ReducedLevel> levels_;
  Eigen::VectorXd lower_, upper_, offset_;
  Eigen::MatrixXd Hr_, phi_;
  Eigen::VectorXd gr_;
  struct Factor {  // rows [row, row + rows) of C: matrix (null: I) times x's entries [start, start + cols)
    int row = 0, rows = 0, start = 0, cols = 0;
    const Eigen::MatrixXd* matrix = nullptr;
  };
  std::vector<Factor> factors_;
  std::vector<int> factorOf_;         // per row of C: its factor
  mutable std::vector<char> formed_;  // per row of C: formed this tick
  mutable Eigen::MatrixXd C_;         // (formed rows only)
  Eigen::VectorXd norms_;
  Eigen::MatrixXd gram_;  // a block's phi rows times their transpose
  void formRow(int i) const;
  void formAll() const;
  mutable Eigen::VectorXd step_;  // phi() u
  double tieBreakMin_ = 0.0;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace dbm::control::detail
