// A downstream program: links dbm::dbm found through find_package(dbm) and calls one function of
// each module through its umbrella header, so that every private dependency (Qhull for the hull,
// urdfdom for the model) must resolve, also when libdbm is a static archive.
#include <dbm/dynamics.hpp>
#include <dbm/feasibility.hpp>
#include <dbm/geometry.hpp>
#include <dbm/qp.hpp>

#include <cmath>
#include <iostream>

namespace {

bool report(const char* what, bool passed) {
  std::cout << "consumer: " << what << (passed ? ": ok" : ": FAILED") << "\n";
  return passed;
}

}  // namespace

int main() {
  // geometry: a 22 x 10 cm sole with a 4-faced pyramid has 16 facets and holds a standing load.
  dbm::MatrixX2d sole(4, 2);
  sole << 0.11, 0.05, -0.11, 0.05, -0.11, -0.05, 0.11, -0.05;
  const dbm::Contact foot = dbm::Contact::surface(sole, dbm::FrictionCone::typeA(0.5, 4));
  const dbm::BalanceMatrix footDbm = dbm::balanceMatrix(foot);
  dbm::Vector6d standing;
  standing << 0, 0, 700, 0, 0, 0;
  bool ok = report("geometry (balanceMatrix)", footDbm.Z.rows() == 16 && footDbm.contains(standing));

  // feasibility: standing still with the CoM above that foot is feasible.
  dbm::Stance stance;
  stance.add("foot", foot, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  dbm::MotionDemand demand;
  demand.mass = 70.0;
  demand.com = Eigen::Vector3d(0.0, 0.0, 0.9);
  ok &= report("feasibility (checkMotion)", dbm::checkMotion(stance, demand).feasible);

  // qp: min 1/2 |x|^2 - x_0 subject to x_0 <= 0.5 has its minimiser at x = (0.5, 0).
  dbm::QPSolver solver(2, 0, 0);
  dbm::QPProblem problem(2);
  problem.H.setIdentity();
  problem.g << -1.0, 0.0;
  problem.ub(0) = 0.5;
  const dbm::QPResult& r = solver.solve(problem, dbm::QPChange::All);
  ok &= report("qp (QPSolver::solve)",
               r.status == dbm::QPStatus::Optimal && (r.x - Eigen::Vector2d(0.5, 0.0)).norm() < 1e-9);

  // dynamics: the built-in humanoid (parsed from its URDF) has a symmetric joint-space inertia
  // with a positive diagonal.
  const dbm::Model model = dbm::Model::humanoid();
  dbm::Data data(model);
  dbm::computeAllTerms(model, data, dbm::neutralConfiguration(model), Eigen::VectorXd::Zero(model.nv));
  const Eigen::MatrixXd& H = data.H;
  ok &= report("dynamics (computeAllTerms)", H.rows() == model.nv && std::isfinite(H.sum()) &&
                                                 H.isApprox(H.transpose()) && H.diagonal().minCoeff() > 0.0);
  return ok ? 0 : 1;
}
