#pragma once
// The problem dbm::QPSolver::solve takes, and the mask that says which of its parts changed.
#include <Eigen/Core>

namespace dbm {

/// minimise 1/2 x'Hx + g'x  subject to  A x = b,  lower <= C x <= upper,  lb <= x <= ub.
///
/// Sized once by the constructor: H = 0, g = 0, A, b and C zero, and every bound infinite
/// (-inf for lower and lb, +inf for upper and ub). Absent parts are explicit: an infinite entry
/// is no bound, and a problem without equalities (or general inequalities) has n_eq = 0 (or
/// n_ineq = 0) rows. H is symmetric positive semi-definite (H = 0 gives a linear program);
/// strictly, it must be so on the null space of A (see QPSolver).
struct QPProblem {
  /// Throws std::invalid_argument unless n >= 1, n_eq >= 0 and n_ineq >= 0.
  explicit QPProblem(int n, int n_eq = 0, int n_ineq = 0);

  Eigen::MatrixXd H;      ///< n x n
  Eigen::VectorXd g;      ///< n
  Eigen::MatrixXd A;      ///< n_eq x n
  Eigen::VectorXd b;      ///< n_eq
  Eigen::MatrixXd C;      ///< n_ineq x n
  Eigen::VectorXd lower;  ///< n_ineq; -inf: no lower side
  Eigen::VectorXd upper;  ///< n_ineq; +inf: no upper side
  Eigen::VectorXd lb;     ///< n; -inf: no lower bound
  Eigen::VectorXd ub;     ///< n; +inf: no upper bound

  int variables() const { return static_cast<int>(H.rows()); }
  int equalities() const { return static_cast<int>(A.rows()); }
  int inequalities() const { return static_cast<int>(C.rows()); }
};

/// A QPProblem's parts as views of storage the caller keeps (same meanings and shapes), so that
/// a caller holding them elsewhere need not copy them into a QPProblem first; QPSolver::solve
/// reads it as it reads a QPProblem.
struct QPProblemView {
  using MatrixRef = Eigen::Ref<const Eigen::MatrixXd>;
  using VectorRef = Eigen::Ref<const Eigen::VectorXd>;
  QPProblemView(MatrixRef H, VectorRef g, MatrixRef A, VectorRef b, MatrixRef C, VectorRef lower, VectorRef upper,
                VectorRef lb, VectorRef ub)
      : H(H), g(g), A(A), b(b), C(C), lower(lower), upper(upper), lb(lb), ub(ub) {}
  QPProblemView(const QPProblem& p)  // NOLINT(google-explicit-constructor): a view of p
      : H(p.H), g(p.g), A(p.A), b(p.b), C(p.C), lower(p.lower), upper(p.upper), lb(p.lb), ub(p.ub) {}

  MatrixRef H;
  VectorRef g;
  MatrixRef A;
  VectorRef b;
  MatrixRef C;
  VectorRef lower;
  VectorRef upper;
  VectorRef lb;
  VectorRef ub;
  /// A lower bound on H's smallest eigenvalue that the caller can prove (0: none known). When it
  /// settles H's definiteness (see QPSolver: the warm-set shortcut's test), solve() skips its
  /// own factorisation for that test. Read with H.
  double h_min_eigenvalue = 0.0;

  int variables() const { return static_cast<int>(H.rows()); }
  int equalities() const { return static_cast<int>(A.rows()); }
  int inequalities() const { return static_cast<int>(C.rows()); }
};

/// The parts of a QPProblem that changed since the previous QPSolver::solve (a bit mask).
enum class QPChange : unsigned {
  None = 0,
  H = 1u << 0,
  G = 1u << 1,  ///< g
  A = 1u << 2,
  B = 1u << 3,  ///< b
  C = 1u << 4,
  Bounds = 1u << 5,  ///< lower, upper, lb and ub
  All = (1u << 6) - 1
};

constexpr QPChange operator|(QPChange a, QPChange b) {
  return static_cast<QPChange>(static_cast<unsigned>(a) | static_cast<unsigned>(b));
}
constexpr QPChange operator&(QPChange a, QPChange b) {
  return static_cast<QPChange>(static_cast<unsigned>(a) & static_cast<unsigned>(b));
}
/// The parts not in `a`.
constexpr QPChange operator~(QPChange a) {
  return static_cast<QPChange>(~static_cast<unsigned>(a) & static_cast<unsigned>(QPChange::All));
}
inline QPChange& operator|=(QPChange& a, QPChange b) { return a = a | b; }
inline QPChange& operator&=(QPChange& a, QPChange b) { return a = a & b; }
/// True when `mask` holds any of `parts`.
constexpr bool hasAny(QPChange mask, QPChange parts) { return (mask & parts) != QPChange::None; }

}  // namespace dbm
