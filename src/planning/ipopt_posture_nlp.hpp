#pragma once
// The posture problem as an Ipopt TNLP (internal to dbm::planning): a thin adapter that hands
// PostureProblem's values to Ipopt and keeps the final iterate.
#include <IpTNLP.hpp>

#include <Eigen/Core>

#include "posture_problem.hpp"

namespace dbm::planning::detail {

class IpoptPostureNlp : public Ipopt::TNLP {
 public:
  /// exactHessian: give Ipopt PostureProblem::lagrangianHessian (else it runs limited-memory BFGS).
  IpoptPostureNlp(PostureProblem& problem, bool exactHessian) : problem_(problem), exactHessian_(exactHessian) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* z_L,
                         const Ipopt::Number* z_U, Ipopt::Index m, const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

  /// The final iterate (the starting point until Ipopt reports one) and its multipliers.
  const Eigen::VectorXd& solution() const { return solution_; }
  const Eigen::VectorXd& lowerBoundMultipliers() const { return zLower_; }
  const Eigen::VectorXd& upperBoundMultipliers() const { return zUpper_; }
  const Eigen::VectorXd& constraintMultipliers() const { return lambda_; }

  /// Multipliers to start from (sizes n, n, m), e.g. the previous solve's on the same layout.
  void setStartingMultipliers(const Eigen::VectorXd& zLower, const Eigen::VectorXd& zUpper,
                              const Eigen::VectorXd& lambda) {
    startZLower_ = zLower;
    startZUpper_ = zUpper;
    startLambda_ = lambda;
  }

 private:
  using ConstMap = Eigen::Map<const Eigen::VectorXd>;
  PostureProblem& problem_;
  bool exactHessian_;
  Eigen::VectorXd solution_, zLower_, zUpper_, lambda_;
  Eigen::VectorXd startZLower_, startZUpper_, startLambda_;
};

}  // namespace dbm::planning::detail
