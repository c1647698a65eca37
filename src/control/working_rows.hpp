#pragma once
// The inequality rows a QP of the cascade is given (internal). Most rows of the composite DBM
// are far from their bounds, and the QP solver's work per solve grows with the rows it gets, so
// each QP starts from the rows active at the same QP's last answer and those within a margin of
// a bound at the current point; rows its answer violates are appended and the QP solved again
// (warm), until the answer satisfies every row. That answer is optimal with all rows: it is a
// KKT point of the selected rows and feasible for the others, which are inactive.
//
// The rows' values C u are kept at a reference point u_r and refreshed only when u has moved far
// from it: between refreshes, |C_i u - C_i u_r| <= |C_i| |u - u_r| says which rows cannot be
// near a bound, and only the others are evaluated.
#include <Eigen/Core>
#include <vector>

#include "reduced_problem.hpp"

namespace dbm::control::detail {

class WorkingRows {
 public:
  /// Room for every row of C (rows x d).
  void allocate(int rows, int d);
  /// C has changed (a new tick): its row norms, and no reference values yet.
  void newMatrix(const ReducedProblem& p);
  /// Selects the rows (of p.C()) with a finite bound that are active in `active` (QPResult encoding over all
  /// rows; may be null) or whose value at u is within `margin` of a bound or beyond it.
  /// activeRows (optional): the first activeCount entries list every row nonzero in active.
  void select(const ReducedProblem& p, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
              const Eigen::VectorXd& u, const Eigen::VectorXi* active, double margin,
              const std::vector<int>* activeRows = nullptr, int activeCount = 0);
  /// Appends the rows not selected whose value at u violates a bound by more than tolerance times
  /// the row's norm; returns their count.
  int addViolated(const ReducedProblem& p, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                  const Eigen::VectorXd& u, double tolerance);
  /// Also selects every other row with a finite bound; returns their count.
  int selectAll(const ReducedProblem& p, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

  int count() const { return count_; }
  Eigen::Block<const Eigen::MatrixXd> C() const { return C_.topRows(count_); }
  Eigen::VectorBlock<const Eigen::VectorXd> lower() const { return lower_.head(count_); }
  Eigen::VectorBlock<const Eigen::VectorXd> upper() const { return upper_.head(count_); }
  /// The active set to start the next solve from, over the selected rows (QPResult encoding, room
  /// for every row plus d bounds).
  Eigen::VectorXi& warm() { return warm_; }
  /// An active set over the selected rows, spread over all rows. `all`'s rows are zero but for
  /// the `count` listed in `rows` (room for every row), which this updates.
  void toAll(const Eigen::VectorXi& selected, Eigen::VectorXi& all, std::vector<int>& rows, int& count) const;

 private:
  void append(const ReducedProblem& p, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int row, int side);
  // How far u is from the reference point (after refreshing the values when it is too far).
  double distance(const ReducedProblem& p, const Eigen::VectorXd& u);
  std::vector<int> index_;    // selected rows, in selection order
  std::vector<char> member_;  // per row: selected?
  Eigen::MatrixXd C_;
  Eigen::VectorXd lower_, upper_;
  Eigen::VectorXi warm_;
  Eigen::VectorXd values_, norms_, reference_, step_, gap_;  // C u_r, |C_i|, u_r, scratch
  double maxNorm_ = 0.0;
  bool haveValues_ = false;
  int count_ = 0, rows_ = 0, d_ = 0;
};

}  // namespace dbm::control::detail
