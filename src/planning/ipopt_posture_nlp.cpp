#include "ipopt_posture_nlp.hpp"

#include <cmath>
#include <exception>

namespace dbm::planning::detail {

namespace {
// Ipopt reads |bound| >= 1e19 as "no bound" (nlp_lower_bound_inf / nlp_upper_bound_inf).
constexpr double kIpoptInfinity = 1e20;
double toIpopt(double bound) { return std::isinf(bound) ? std::copysign(kIpoptInfinity, bound) : bound; }

// An exception must not cross Ipopt's C++ frames: a failed evaluation is reported as such and
// Ipopt shortens its step.
template <class F>
bool guarded(F&& f) {
  try {
    f();
    return true;
  } catch (const std::exception&) {
    return false;
  }
}
}  // namespace

bool IpoptPostureNlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                                   IndexStyleEnum& index_style) {
  n = problem_.variableCount();
  m = problem_.constraintCount();
  nnz_jac_g = static_cast<Ipopt::Index>(problem_.jacobianStructure().size());
  nnz_h_lag = exactHessian_ ? n * (n + 1) / 2 : 0;  // dense lower triangle, or none for L-BFGS
  index_style = C_STYLE;
  solution_ = problem_.startingPoint();
  return true;
}

bool IpoptPostureNlp::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                                      Ipopt::Number* g_l, Ipopt::Number* g_u) {
  Eigen::VectorXd xl(n), xu(n), gl(m), gu(m);
  problem_.bounds(xl, xu, gl, gu);
  for (Ipopt::Index i = 0; i < n; ++i) {
    x_l[i] = toIpopt(xl(i));
    x_u[i] = toIpopt(xu(i));
  }
  for (Ipopt::Index i = 0; i < m; ++i) {
    g_l[i] = toIpopt(gl(i));
    g_u[i] = toIpopt(gu(i));
  }
  return true;
}

bool IpoptPostureNlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                                         Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) {
  if (init_x) Eigen::Map<Eigen::VectorXd>(x, n) = problem_.startingPoint();
  if (init_z) {
    if (startZLower_.size() != n || startZUpper_.size() != n) return false;
    Eigen::Map<Eigen::VectorXd>(z_L, n) = startZLower_;
    Eigen::Map<Eigen::VectorXd>(z_U, n) = startZUpper_;
  }
  if (init_lambda) {
    if (startLambda_.size() != m) return false;
    Eigen::Map<Eigen::VectorXd>(lambda, m) = startLambda_;
  }
  return true;
}

bool IpoptPostureNlp::eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  return guarded([&] { obj_value = problem_.objective(ConstMap(x, n)); });
}

bool IpoptPostureNlp::eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) {
  return guarded([&] {
    Eigen::Map<Eigen::VectorXd> out(grad_f, n);
    problem_.gradient(ConstMap(x, n), out);
  });
}

bool IpoptPostureNlp::eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) {
  return guarded([&] {
    Eigen::Map<Eigen::VectorXd> out(g, m);
    problem_.constraints(ConstMap(x, n), out);
  });
}

bool IpoptPostureNlp::eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele_jac,
                                 Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  if (values == nullptr) {
    const auto& structure = problem_.jacobianStructure();
    for (Ipopt::Index e = 0; e < nele_jac; ++e) {
      iRow[e] = structure[static_cast<std::size_t>(e)].first;
      jCol[e] = structure[static_cast<std::size_t>(e)].second;
    }
    return true;
  }
  return guarded([&] {
    Eigen::Map<Eigen::VectorXd> out(values, nele_jac);
    problem_.jacobianValues(ConstMap(x, n), out);
  });
}

bool IpoptPostureNlp::eval_h(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index m,
                             const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
                             Ipopt::Number* values) {
  if (values == nullptr) {
    Ipopt::Index e = 0;
    for (Ipopt::Index i = 0; i < n; ++i)
      for (Ipopt::Index j = 0; j <= i; ++j, ++e) {
        iRow[e] = i;
        jCol[e] = j;
      }
    return true;
  }
  return guarded([&] {
    const Eigen::MatrixXd& H = problem_.lagrangianHessian(ConstMap(x, n), obj_factor, ConstMap(lambda, m));
    Ipopt::Index e = 0;
    for (Ipopt::Index i = 0; i < n; ++i)
      for (Ipopt::Index j = 0; j <= i; ++j) values[e++] = H(i, j);
  });
}

void IpoptPostureNlp::finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                                        const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                                        const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number,
                                        const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  if (x != nullptr) solution_ = ConstMap(x, n);
  if (z_L != nullptr && z_U != nullptr && lambda != nullptr) {
    zLower_ = ConstMap(z_L, n);
    zUpper_ = ConstMap(z_U, n);
    lambda_ = ConstMap(lambda, m);
  }
}

}  // namespace dbm::planning::detail
