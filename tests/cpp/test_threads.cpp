// The threading model (README, "Threads"): a Model, a Stance and the contacts are shared
// read-only; each thread has its own Data, MotionChecker, QPSolver and WholeBodyController.
// Threads running on one Model must give, bit for bit, what one thread gives. Tagged [threads]:
// scripts/tsan.sh runs these cases under ThreadSanitizer.
#include <catch2/catch.hpp>

#include <dbm/control.hpp>
#include <dbm/dynamics.hpp>
#include <dbm/feasibility.hpp>
#include <dbm/geometry.hpp>
#include <dbm/qp/solver.hpp>

#include "control_test_helpers.hpp"
#include "random_contacts.hpp"
#include "test_qp_problem.hpp"

#include <Eigen/Geometry>
#include <random>
#include <thread>
#include <vector>

namespace {

using dbm::test::humanoidModel;

constexpr int kThreads = 4;

// What one thread computes, from the shared inputs and its own workspaces.
struct Results {
  std::vector<Eigen::MatrixXd> inertia, jacobian;
  std::vector<Eigen::VectorXd> nle, com;
  std::vector<double> margin;
  std::vector<Eigen::VectorXd> checkWrenches, qpSolution, tau, wrenches;
};

struct Shared {
  const dbm::Model* model;
  dbm::Stance stance;
  std::vector<Eigen::VectorXd> q, v;
  std::vector<dbm::MotionDemand> demands;
  std::vector<dbm::QPProblem> problems;
};

Shared sharedInputs() {
  Shared s{&humanoidModel(), dbm::Stance(), {}, {}, {}, {}};
  const dbm::Model& model = *s.model;
  std::mt19937 rng(17);
  for (int i = 0; i < 6; ++i) {
    Eigen::VectorXd q, v;
    dbm::test::randomStandingState(model, rng, 0.2, q, v);
    s.q.push_back(q);
    s.v.push_back(v);
  }
  const dbm::FrictionCone cone = dbm::FrictionCone::typeA(0.7, 6);
  s.stance.add("left", dbm::Contact::fromSite(model.contactSite("left_sole"), cone), Eigen::Matrix3d::Identity(),
               Eigen::Vector3d(0.0, 0.1, 0.0));
  s.stance.add("right", dbm::Contact::fromSite(model.contactSite("right_sole"), cone),
               Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix(), Eigen::Vector3d(0.1, -0.1, 0.05));
  s.stance.add("hand", dbm::Contact::point(cone), dbm::test::wallRotation(), Eigen::Vector3d(0.4, 0.3, 1.0));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 12; ++i) {
    dbm::MotionDemand d;
    d.mass = 60.0;
    d.com = Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), 0.9);
    d.com_acceleration = Eigen::Vector3d(3 * u(rng), 3 * u(rng), 2 * u(rng));
    d.angular_momentum_rate = Eigen::Vector3d(5 * u(rng), 5 * u(rng), 5 * u(rng));
    s.demands.push_back(d);
  }
  for (int i = 0; i < 4; ++i) s.problems.push_back(dbm::test::randomQP(rng, 12, 3, 8));
  return s;
}

Results runOne(const Shared& s) {
  const dbm::Model& model = *s.model;
  Results r;
  dbm::Data data(model);
  const int hand = model.frameId("left_hand_contact");
  for (std::size_t i = 0; i < s.q.size(); ++i) {
    dbm::computeAllTerms(model, data, s.q[i], s.v[i]);
    r.inertia.push_back(data.H);
    r.nle.push_back(data.nle);
    r.com.push_back(data.com);
    Eigen::MatrixXd J(6, model.nv);
    dbm::getFrameJacobian(model, data, hand, dbm::Reference::WorldAligned, J);
    r.jacobian.push_back(J);
  }
  dbm::MotionChecker checker(s.stance);
  for (const dbm::MotionDemand& d : s.demands) {
    const dbm::MotionCheck& c = checker.check(d);
    r.margin.push_back(c.margin);
    r.checkWrenches.push_back(c.wrenches);
  }
  dbm::QPSolver solver(12, 3, 8);
  for (const dbm::QPProblem& p : s.problems) r.qpSolution.push_back(solver.solve(p, dbm::QPChange::All).x);
  dbm::control::WholeBodyController ctrl(model);
  dbm::test::addStandardContacts(ctrl, 2);
  ctrl.setTasks(dbm::test::benchmarkTasks(model));
  for (std::size_t i = 0; i < 3; ++i) {
    const dbm::control::ControlOutput& out = ctrl.compute(s.q[i], s.v[i]);
    r.tau.push_back(out.tau);
    r.wrenches.push_back(out.wrenches);
  }
  return r;
}

// Exact equality, entry by entry (NaN would fail too).
template <class T>
void requireSame(const std::vector<T>& a, const std::vector<T>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if constexpr (std::is_same_v<T, double>) {
      REQUIRE(a[i] == b[i]);
    } else {
      REQUIRE(a[i].rows() == b[i].rows());
      REQUIRE(a[i].cols() == b[i].cols());
      REQUIRE((a[i].array() == b[i].array()).all());
    }
  }
}

}  // namespace

TEST_CASE("threads sharing one Model and Stance, with their own workspaces, match one thread bit for bit",
          "[threads]") {
  const Shared shared = sharedInputs();
  const Results reference = runOne(shared);
  REQUIRE(reference.tau.size() == 3);
  REQUIRE(reference.tau[0].allFinite());

  std::vector<Results> results(kThreads);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([&, t] { results[static_cast<std::size_t>(t)] = runOne(shared); });
  for (std::thread& t : pool) t.join();
  for (const Results& r : results) {
    requireSame(r.inertia, reference.inertia);
    requireSame(r.nle, reference.nle);
    requireSame(r.com, reference.com);
    requireSame(r.jacobian, reference.jacobian);
    requireSame(r.margin, reference.margin);
    requireSame(r.checkWrenches, reference.checkWrenches);
    requireSame(r.qpSolution, reference.qpSolution);
    requireSame(r.tau, reference.tau);
    requireSame(r.wrenches, reference.wrenches);
  }
}

TEST_CASE("batch calls on worker threads match the single calls bit for bit", "[threads][feasibility]") {
  const Shared shared = sharedInputs();
  const int n = static_cast<int>(shared.demands.size());
  Eigen::MatrixXd coms(n, 3), accs(n, 3), ldots(n, 3);
  for (int i = 0; i < n; ++i) {
    coms.row(i) = shared.demands[static_cast<std::size_t>(i)].com.transpose();
    accs.row(i) = shared.demands[static_cast<std::size_t>(i)].com_acceleration.transpose();
    ldots.row(i) = shared.demands[static_cast<std::size_t>(i)].angular_momentum_rate.transpose();
  }
  for (const int threads : {1, 3, 0}) {
    const dbm::MotionCheckBatch batch =
        dbm::checkMotionBatch(shared.stance, 60.0, coms, accs, ldots, Eigen::Vector3d(0, 0, -9.81), threads);
    for (int i = 0; i < n; ++i) {
      const dbm::MotionCheck single =
          dbm::MotionChecker(shared.stance).check(shared.demands[static_cast<std::size_t>(i)]);
      REQUIRE(batch.margin(i) == single.margin);
      REQUIRE(batch.feasible(i) == single.feasible);
      REQUIRE(batch.status[static_cast<std::size_t>(i)] == single.status);
      REQUIRE((batch.wrenches.row(i).transpose().array() == single.wrenches.array()).all());
    }
  }
  std::mt19937 rng(5);
  std::vector<dbm::Contact> contacts;
  for (int i = 0; i < 7; ++i) contacts.push_back(dbm::test::randomSurface(rng));
  contacts.push_back(dbm::Contact::point(dbm::FrictionCone::typeA(0.5, 4)));
  for (const int threads : {1, 2, 0}) {
    const std::vector<dbm::BalanceMatrix> dbms = dbm::balanceMatrices(contacts, dbm::HullBackend::Qhull, threads);
    REQUIRE(dbms.size() == contacts.size());
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const dbm::BalanceMatrix single = dbm::balanceMatrix(contacts[i]);
      REQUIRE(dbms[i].Z.rows() == single.Z.rows());
      REQUIRE((dbms[i].Z.array() == single.Z.array()).all());
      REQUIRE(dbms[i].E.rows() == single.E.rows());
      REQUIRE((dbms[i].E.array() == single.E.array()).all());
    }
  }
}
