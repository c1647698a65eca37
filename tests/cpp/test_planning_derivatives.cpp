// The posture problem's derivatives against finite differences, and its static torques against
// the library's gravityTorques and frame Jacobians (the independent path used to verify postures).
#include <catch2/catch.hpp>

#include <dbm/dynamics/center_of_mass.hpp>
#include <dbm/dynamics/inverse_dynamics.hpp>

#include "../../src/planning/posture_problem.hpp"
#include "../../src/planning/static_torques.hpp"
#include "test_planning_helpers.hpp"

#include <random>

namespace {

using dbm::planning::ContactTarget;
using dbm::test::humanoidModel;

// A configuration with every joint well inside its limits.
Eigen::VectorXd insideConfiguration(const dbm::Model& model, unsigned seed) {
  Eigen::VectorXd q = dbm::randomConfiguration(model, seed);
  for (int i = 7; i < model.nq; ++i) {
    const double lo = model.lower_position_limit(i), hi = model.upper_position_limit(i);
    q(i) = 0.5 * (lo + hi) + 0.8 * (q(i) - 0.5 * (lo + hi));
  }
  return q;
}

std::vector<dbm::planning::detail::WrenchLoad> randomLoads(const dbm::Model& model, const dbm::Data& data,
                                                           std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 100.0);
  std::vector<dbm::planning::detail::WrenchLoad> loads;
  for (const char* frame : {"left_sole", "right_sole", "left_hand_contact", "right_hand_contact"}) {
    const int f = model.frameId(frame);
    dbm::planning::detail::WrenchLoad load;
    load.joint = model.frames[f].joint;
    load.point = dbm::getFramePlacement(model, data, f).act(Eigen::Vector3d(0.03, -0.02, 0.01));
    load.force << n(rng), n(rng), n(rng);
    load.moment << 0.1 * n(rng), 0.1 * n(rng), 0.1 * n(rng);
    loads.push_back(load);
  }
  return loads;
}

}  // namespace

TEST_CASE("static torques equal g(q) - J'F and their derivative matches finite differences", "[planning]") {
  const dbm::Model& model = humanoidModel();
  dbm::Data data(model), other(model);
  dbm::planning::detail::StaticTorques st(model);
  std::mt19937 rng(7);
  for (unsigned seed = 0; seed < 5; ++seed) {
    const Eigen::VectorXd q = insideConfiguration(model, seed);
    dbm::forwardKinematics(model, data, q);
    dbm::computeCenterOfMass(model, data);
    auto loads = randomLoads(model, data, rng);
    Eigen::VectorXd tau;
    Eigen::MatrixXd dtau, jcom;
    st.compute(model, data, loads, tau, jcom);
    st.derivative(model, data, dtau);
    // lambda' dtau by the O(nv) passes.
    Eigen::VectorXd lambda = Eigen::VectorXd::Random(model.nv), y(model.nv);
    st.weightedDerivative(model, data, lambda, y);
    CHECK((y - dtau.transpose() * lambda).cwiseAbs().maxCoeff() < 1e-9 * std::max(1.0, y.cwiseAbs().maxCoeff()));

    // tau against RNEA's gravity and the frame Jacobians at the load points.
    Eigen::VectorXd expected = dbm::gravityTorques(model, other, q);
    dbm::forwardKinematics(model, other, q);
    Eigen::MatrixXd J(6, model.nv);
    for (const auto& load : loads) {
      int frame = -1;
      for (const char* f : {"left_sole", "right_sole", "left_hand_contact", "right_hand_contact"})
        if (model.frames[model.frameId(f)].joint == load.joint) frame = model.frameId(f);
      dbm::getFrameJacobian(model, other, frame, dbm::Reference::WorldAligned, J);
      const Eigen::Vector3d offset = load.point - dbm::getFramePlacement(model, other, frame).translation;
      J.topRows<3>() -= dbm::spatial::skew(offset) * J.bottomRows<3>();
      expected -= J.topRows<3>().transpose() * load.force + J.bottomRows<3>().transpose() * load.moment;
    }
    CHECK((tau - expected).cwiseAbs().maxCoeff() < 1e-9 * std::max(1.0, expected.cwiseAbs().maxCoeff()));
    CHECK((jcom - dbm::computeCenterOfMassJacobian(model, other, q)).cwiseAbs().maxCoeff() < 1e-12);

    // dtau along each velocity column, by central differences with the loads' world vectors fixed
    // and their points carried by their bodies.
    const double h = 1e-6;
    Eigen::MatrixXd fd(model.nv, model.nv);
    std::vector<Eigen::Vector3d> local;
    for (const auto& load : loads) local.push_back(data.oMi[load.joint].inverse().act(load.point));
    for (int j = 0; j < model.nv; ++j) {
      Eigen::VectorXd side[2];
      for (int s = 0; s < 2; ++s) {
        Eigen::VectorXd dv = Eigen::VectorXd::Zero(model.nv);
        dv(j) = s == 0 ? h : -h;
        const Eigen::VectorXd qs = dbm::integrate(model, q, dv);
        dbm::forwardKinematics(model, other, qs);
        dbm::computeCenterOfMass(model, other);
        auto moved = loads;
        for (std::size_t k = 0; k < moved.size(); ++k) moved[k].point = other.oMi[moved[k].joint].act(local[k]);
        Eigen::MatrixXd unused;
        st.compute(model, other, moved, side[s], unused);
      }
      fd.col(j) = (side[0] - side[1]) / (2 * h);
    }
    INFO("seed " << seed);
    CHECK((dtau - fd).cwiseAbs().maxCoeff() < 1e-5 * std::max(1.0, fd.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("posture problem: constraint Jacobian and gradient match finite differences", "[planning]") {
  // With a CoM target every Hessian column is differenced alone; without, joint columns are
  // differenced in groups (posture_problem.hpp): both against central differences below.
  const bool comTarget = GENERATE(true, false);
  const double torqueWeight = GENERATE(0.0, 3.0);
  INFO("CoM target: " << comTarget << ", torque weight " << torqueWeight);
  const dbm::Model& model = humanoidModel();
  dbm::planning::PostureOptions options;
  options.com_weight = 10.0;
  options.torque_weight = torqueWeight;
  dbm::planning::detail::PostureProblem problem(model, options);
  const Eigen::VectorXd q = insideConfiguration(model, 11);
  // Every kind of target: a surface with an off-origin reference point, a line, and point
  // contacts with and without an offset location.
  dbm::MatrixX2d square(4, 2);
  square << 0.1, 0.04, -0.05, 0.04, -0.05, -0.04, 0.1, -0.04;
  const auto cone = dbm::FrictionCone::typeA(0.7, 4);
  dbm::planning::PostureRequest request;
  const Eigen::Matrix3d tilt = dbm::test::rotationAbout(Eigen::Vector3d(1, 2, 3), 0.4);
  request.contacts = {ContactTarget("left_sole", dbm::Contact::surface(square, cone, Eigen::Vector3d(0.02, 0.01, 0.0)),
                                    tilt, Eigen::Vector3d(0.1, 0.2, 0.0)),
                      ContactTarget("right_sole",
                                    dbm::Contact::line(Eigen::Vector2d(0.15, -0.04), Eigen::Vector2d(0.13, 0.04), cone),
                                    Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, -0.2, 0.05)),
                      ContactTarget("left_hand_contact", dbm::Contact::point(cone, Eigen::Vector2d(0.02, -0.01)),
                                    tilt.transpose(), Eigen::Vector3d(0.4, 0.3, 1.0)),
                      ContactTarget("right_hand_contact", dbm::Contact::point(cone), Eigen::Matrix3d::Identity(),
                                    Eigen::Vector3d(0.4, -0.3, 1.0))};
  request.q_init = q;
  if (comTarget) request.com_target = Eigen::Vector3d(0.05, 0.0, 0.8);
  request.com_lower = Eigen::Vector3d(-1, -dbm::kInf, 0.5);
  request.com_upper = Eigen::Vector3d(1, 0.5, dbm::kInf);
  problem.setup(request);

  // A point away from the start: base moved and turned, joints and wrenches perturbed.
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.1);
  Eigen::VectorXd x = problem.startingPoint();
  for (int i = 0; i < x.size(); ++i) x(i) += n(rng);
  const int nv = model.nv;
  for (int c = 6; c < nv; ++c)
    x(c) = std::min(std::max(x(c), model.lower_position_limit(c + 1) + 0.01), model.upper_position_limit(c + 1) - 0.01);

  const Eigen::MatrixXd J = problem.jacobian(x);
  Eigen::VectorXd grad(x.size());
  problem.gradient(x, grad);
  const int m = problem.constraintCount();
  Eigen::MatrixXd fd(m, x.size());
  Eigen::VectorXd fdGrad(x.size()), gp(m), gm(m);
  const double h = 1e-6;
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    problem.constraints(xp, gp);
    const double fp = problem.objective(xp);
    problem.constraints(xm, gm);
    const double fm = problem.objective(xm);
    fd.col(i) = (gp - gm) / (2 * h);
    fdGrad(i) = (fp - fm) / (2 * h);
  }
  const double err = (J - fd).cwiseAbs().maxCoeff();
  Eigen::Index r, c;
  (J - fd).cwiseAbs().maxCoeff(&r, &c);
  INFO("worst entry at row " << r << ", column " << c << ": " << J(r, c) << " vs " << fd(r, c));
  CHECK(err < 1e-6);
  CHECK((grad - fdGrad).cwiseAbs().maxCoeff() < 1e-6);

  // The Lagrangian's gradient without J, and its Hessian against central differences of it.
  const Eigen::VectorXd lambda = Eigen::VectorXd::Random(m);
  Eigen::VectorXd lg(x.size());
  problem.lagrangianGradient(x, 0.7, lambda, lg);
  CHECK((lg - (0.7 * grad + J.transpose() * lambda)).cwiseAbs().maxCoeff() <
        1e-9 * std::max(1.0, lg.cwiseAbs().maxCoeff()));
  const Eigen::MatrixXd H = problem.lagrangianHessian(x, 0.7, lambda);
  CHECK((H - H.transpose()).cwiseAbs().maxCoeff() == 0.0);
  Eigen::MatrixXd fdH(x.size(), x.size());
  Eigen::VectorXd lp(x.size()), lm(x.size());
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += 1e-5;
    xm(i) -= 1e-5;
    problem.lagrangianGradient(xp, 0.7, lambda, lp);
    problem.lagrangianGradient(xm, 0.7, lambda, lm);
    fdH.col(i) = (lp - lm) / 2e-5;
  }
  const Eigen::MatrixXd fdSym = 0.5 * (fdH + fdH.transpose());
  CHECK((H - fdSym).cwiseAbs().maxCoeff() < 1e-4 * std::max(1.0, fdSym.cwiseAbs().maxCoeff()));

  // Every nonzero lies in the declared structure.
  Eigen::MatrixXd mask = Eigen::MatrixXd::Zero(m, x.size());
  for (const auto& e : problem.jacobianStructure()) mask(e.first, e.second) = 1.0;
  CHECK((fd.array().abs() * (1.0 - mask.array())).maxCoeff() < 1e-7);
}
