// Regression tests for the crashes the libFuzzer harnesses of tests/fuzz found (scripts/fuzz.sh);
// each crashing input is also kept in tests/fuzz/corpus/<harness>/.
#include <catch2/catch.hpp>
#include <dbm/geometry.hpp>
#include <dbm/qp.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

using namespace dbm;

// fuzz_contact: vertices of magnitude 1e308 reached the hull (their centre and extent overflow)
// and came back as a std::runtime_error ("generators span fewer than 2 dimensions").
TEST_CASE("fuzz: contacts with astronomically far vertices are refused", "[contact][bad-input][fuzz]") {
  const FrictionCone cone = FrictionCone::typeA(0.879, 14);
  const Eigen::Vector2d a(-5.3572573490582939e307, 3.6772477852829908e307), b(-1.0560885395806961e308, -7.19e307);
  CHECK_THROWS_AS(Contact::line(a, b, cone), std::invalid_argument);
  CHECK_THROWS_WITH(Contact::line(a, b, cone), Catch::Contains("contact vertices") && Catch::Contains("1e+09"));
  CHECK_THROWS_AS(Contact::point(cone, Eigen::Vector2d(2e9, 0.0)), std::invalid_argument);
  MatrixX2d square(4, 2);
  square << 0, 0, 1e10, 0, 1e10, 1e10, 0, 1e10;
  CHECK_THROWS_WITH(Contact::surface(square, cone), Catch::Contains("1e+10"));
  // Within the bound, a far contact still gets a DBM that holds its generators (Theorem 1).
  const Contact far = Contact::line(Eigen::Vector2d(1e6, 0.0), Eigen::Vector2d(1e6 + 0.2, 0.0), cone);
  const BalanceMatrix dbm = balanceMatrix(far);
  const Eigen::Matrix<double, 6, Eigen::Dynamic> G = wrenchGenerators(far);
  for (int j = 0; j < G.cols(); ++j) CHECK(dbm.contains(G.col(j), 1e-6));
}

// fuzz_contact (this session's CI run): a 1.8e8 m line with mu = 0.039 was hulled as a point,
// its tangential forces turned into equalities that cut its generators by 0.038: the hull's
// span is found to 1e-9 of the generators' extent. Contacts wider than 1e4 m are refused.
TEST_CASE("fuzz: contacts wider than 1e4 m are refused", "[contact][bad-input][fuzz]") {
  const FrictionCone cone = FrictionCone::typeA(0.039194827272587107, 11);
  const Eigen::Vector2d a(-179769313.48623157, -5.0000000372529028e-301), b(-9.9999993995515269e-301, 0.0);
  CHECK_THROWS_WITH(Contact::line(a, b, cone),
                    Catch::Contains("contact vertices must span at most 10000 m") && Catch::Contains("1.79769e+08"));
  MatrixX2d wide(3, 2);
  wide << 0, 0, 8000, 0, 0, 8000;  // 11.3 km across
  CHECK_THROWS_WITH(Contact::surface(wide, cone), Catch::Contains("span at most"));
  // Just inside the bound, the DBM of a long line still holds its generators and has the
  // line's single equality row (a low mu, the worst case for the rank tolerance).
  const Contact longLine =
      Contact::line(Eigen::Vector2d(-5e3, 0.0), Eigen::Vector2d(5e3 - 1.0, 0.0), FrictionCone::typeA(1e-3, 8));
  const BalanceMatrix dbm = balanceMatrix(longLine);
  CHECK(dbm.E.rows() == 1);
  const Eigen::Matrix<double, 6, Eigen::Dynamic> G = wrenchGenerators(longLine);
  for (int j = 0; j < G.cols(); ++j) CHECK(dbm.contains(G.col(j), 1e-6));
}

// fuzz_contact: with the CGAL backend, a line contact with a low mu and a reference point away
// from it got a facet that cuts its generators (std::runtime_error): exact predicates on points
// rounded by the projection onto their affine span. The rows now come from Qhull's merged run.
TEST_CASE("fuzz: CGAL's line-contact slivers fall back to Qhull's rows", "[contact][fuzz]") {
  const Contact line = Contact::line(Eigen::Vector2d(0.2, 0.3), Eigen::Vector2d(-0.6, 2.1),
                                     FrictionCone::typeA(0.13, 12), Eigen::Vector3d(-0.2, 0.8, 0.8));
  const BalanceMatrix cgal = balanceMatrix(line, HullBackend::Cgal);
  const BalanceMatrix qhull = balanceMatrix(line, HullBackend::Qhull);
  REQUIRE(cgal.Z.rows() == qhull.Z.rows());
  CHECK((cgal.Z - qhull.Z).cwiseAbs().maxCoeff() <= 1e-9);  // Qhull's merged and unmerged runs
  // Theorem 1 from the generators: each, and a positive combination, is inside; the opposite of
  // the total (a pull on the contact) is not.
  const Eigen::Matrix<double, 6, Eigen::Dynamic> G = wrenchGenerators(line);
  for (int j = 0; j < G.cols(); ++j) CHECK(cgal.contains(G.col(j), 1e-9));
  const Vector6d total = G.rowwise().sum();
  CHECK(cgal.contains(total));
  CHECK_FALSE(cgal.contains(-total));
  // Random line contacts of that kind: the CGAL backend always answers, with rows that hold.
  std::srand(7);
  const auto uniform = [](double lo, double hi) { return lo + (hi - lo) * std::rand() / double(RAND_MAX); };
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Vector2d a(uniform(-1, 1), uniform(-1, 1));
    const Eigen::Vector2d b = a + Eigen::Vector2d(uniform(0.3, 2.0), uniform(-2.0, 2.0));
    const Contact c = Contact::line(a, b, FrictionCone::typeA(uniform(0.02, 0.2), 3 + trial % 10),
                                    Eigen::Vector3d(uniform(-3, 3), uniform(-3, 3), uniform(-3, 3)));
    INFO("trial " << trial);
    BalanceMatrix m;
    REQUIRE_NOTHROW(m = balanceMatrix(c, HullBackend::Cgal));
    const Eigen::Matrix<double, 6, Eigen::Dynamic> Gc = wrenchGenerators(c);
    for (int j = 0; j < Gc.cols(); ++j) CHECK(m.contains(Gc.col(j), 1e-9));
  }
}

// fuzz_contact (CI's run): a surface whose corners lie within 1e-10 of one diagonal but one. Its
// nearly coplanar generators stopped Qhull's merged run (QH6271) and made CGAL cut them; the
// sliver corners are now dropped from the perimeter.
TEST_CASE("fuzz: sliver corners of a surface contact are dropped", "[contact][fuzz]") {
  MatrixX2d v(5, 2);
  v << -0.32784313725435943, -0.32784313711600782, -0.163921568627451, -0.163921568627451, 0.19999999999966903,
      0.19999999991526793, 0.327843137254902, 0.327843137254902, -0.16392156862726909, 0.10702546166152388;
  const Contact c = Contact::surface(v, FrictionCone(1.1574297214175111, 12, 4.9406564584124654e-324));
  REQUIRE(c.vertices().rows() == 3);  // the two diagonal ends and the off-diagonal corner
  CHECK(c.vertices().row(0).isApprox(v.row(0)));
  for (const HullBackend backend : {HullBackend::Qhull, HullBackend::Cgal}) {
    const BalanceMatrix m = balanceMatrix(c, backend);
    const Eigen::Matrix<double, 6, Eigen::Dynamic> G = wrenchGenerators(c);
    for (int j = 0; j < G.cols(); ++j) CHECK(m.contains(G.col(j), 1e-9));
    CHECK_FALSE(m.contains(-G.rowwise().sum()));
  }
}

// fuzz_qp (CI's run): H = 5e-324 (the smallest denormal), g = -4.06, x >= -2.62 was taken as
// definite and answered "optimal" with x = inf. A nonzero H below 1e-150 is now refused.
TEST_CASE("fuzz: a vanishing but nonzero H is refused", "[qp][bad-input][fuzz]") {
  QPProblem p(1, 0, 0);
  p.H(0, 0) = 4.9406564584124654e-324;
  p.g << -4.0588235294117645;
  p.lb << -2.6235294117647059;
  p.ub << std::numeric_limits<double>::infinity();
  QPSolver solver(1, 0, 0);
  CHECK_THROWS_AS(solver.solve(p, QPChange::All), std::invalid_argument);
  CHECK_THROWS_WITH(solver.solve(p, QPChange::All),
                    Catch::Contains("H is not zero") && Catch::Contains("below 1e-150"));
  // H = 0 is an LP: unbounded here; and H = 1e-100 is a (badly scaled) QP with a finite answer.
  p.H(0, 0) = 0.0;
  CHECK(solver.solve(p, QPChange::All).status == QPStatus::Unbounded);
  p.H(0, 0) = 1e-100;
  const QPResult& r = solver.solve(p, QPChange::All);
  REQUIRE(r.status == QPStatus::Optimal);
  CHECK(r.x[0] == Approx(4.0588235294117645e100));
}

// fuzz_qp: g = 1e300 (or a bound at the largest double) gave status "optimal" with x or the
// objective NaN: the answer's squares overflow.
TEST_CASE("fuzz: QP data beyond 1e150 is refused, and 1e100 still solves", "[qp][bad-input][fuzz]") {
  QPProblem p(2);
  p.H = Eigen::Matrix2d::Identity();
  QPSolver solver(2, 0, 0);
  p.g << 1.0, 1e300;
  CHECK_THROWS_AS(solver.solve(p, QPChange::All), std::invalid_argument);
  CHECK_THROWS_WITH(solver.solve(p, QPChange::All), Catch::Contains("g[1] = 1e+300"));
  p.g << 1.0, 1e100;
  const QPResult& r = solver.solve(p, QPChange::All);
  REQUIRE(r.status == QPStatus::Optimal);
  CHECK(r.x[0] == Approx(-1.0));  // x = -g: H = I, no constraints
  CHECK(r.x[1] == Approx(-1e100));
  CHECK(r.objective == Approx(-0.5 * (1.0 + 1e200)));
  p.g.setZero();
  p.lb[0] = p.ub[0] = std::numeric_limits<double>::max();
  CHECK_THROWS_WITH(solver.solve(p, QPChange::All), Catch::Contains("lb[0]"));
  p.lb[0] = -std::numeric_limits<double>::infinity();  // infinite: no bound, still fine
  p.ub[0] = std::numeric_limits<double>::infinity();
  CHECK(solver.solve(p, QPChange::All).status == QPStatus::Optimal);
}

// fuzz_contact: a finite but huge pyramid phase (-1.8e308) swallowed 2 pi k / m, so every edge
// pointed the same way and the hull threw a std::runtime_error.
TEST_CASE("fuzz: a friction pyramid phase beyond 1e6 rad is refused", "[friction-cone][bad-input][fuzz]") {
  CHECK_THROWS_AS(FrictionCone(1.157, 16, -1.7976931348611176e308), std::invalid_argument);
  CHECK_THROWS_WITH(FrictionCone(1.157, 16, 2e6), Catch::Contains("phase") && Catch::Contains("2e+06"));
  // Within the bound the edges keep their spacing: edge k is at phase + 2 pi k / m.
  const FrictionCone cone(1.157, 16, 1e6);
  for (int k = 0; k < 16; ++k) {
    const double angle = 1e6 + 2.0 * 3.14159265358979323846 * k / 16;
    CHECK(cone.edge(k).x() == Approx(1.157 * std::cos(angle)).margin(1e-9));
    CHECK(cone.edge(k).y() == Approx(1.157 * std::sin(angle)).margin(1e-9));
  }
  const BalanceMatrix dbm = balanceMatrix(Contact::point(cone));
  CHECK(dbm.Z.rows() == 16);
}

// fuzz_qp: H with entries of 9e307 gave status "optimal" with x = NaN.
TEST_CASE("fuzz: QP matrices with entries beyond 1e150 are refused", "[qp][bad-input][fuzz]") {
  QPProblem p(3, 2, 1);
  p.H = Eigen::Matrix3d::Identity();
  p.H(0, 2) = p.H(2, 0) = 8.9884656743115785e307;
  QPSolver solver(3, 2, 1);
  CHECK_THROWS_WITH(solver.solve(p, QPChange::All), Catch::Contains("H(2, 0)") || Catch::Contains("H(0, 2)"));
  p.H = Eigen::Matrix3d::Identity();
  p.A << 1e200, 0, 0, 0, 1, 0;  // finite, but its row norm overflows
  CHECK_THROWS_WITH(solver.solve(p, QPChange::All), Catch::Contains("A(0, 0) = 1e+200"));
  p.A << 1, 0, 0, 0, 1, 0;
  p.C << 0, 0, 1e160;
  CHECK_THROWS_WITH(solver.solve(p, QPChange::All), Catch::Contains("C(0, 2)"));
  p.C << 0, 0, 1;
  p.b << 1, 2;
  p.lower << -1;
  p.upper << 1;
  p.g << 0, 0, -5;  // unconstrained x2 = 5, clipped by C x = x2 <= 1
  const QPResult& r = solver.solve(p, QPChange::All);
  REQUIRE(r.status == QPStatus::Optimal);
  CHECK(r.x[0] == Approx(1.0));
  CHECK(r.x[1] == Approx(2.0));
  CHECK(r.x[2] == Approx(1.0));
}

// fuzz_qp (the local CI run of 2026-12-24, exploration): an ill-conditioned H, definite by its
// Cholesky pivots (ratio 3.7e-11 against the 1e-12 threshold; two eigenvalues near 1e-16), every
// variable fixed by its bounds and one all-zero equality row: the dual method answered "optimal"
// with x_1 = 2 > ub = 0. Such an answer is now solved again as semi-definite (phase.cpp).
TEST_CASE("fuzz: an answer that misses a bound of an ill-conditioned H is not optimal", "[qp][fuzz]") {
  QPProblem p(5, 1, 0);
  p.H << 4.8992848904267605, 4.9000925745019455, 5.3324978819900792, 5.8899411877308312, -1.8524477902921586,
      4.9000925745019455, 4.9009009829007866, 5.3336940674948128, 5.8916369141240814, -1.8531212643937962,
      5.3324978819900792, 5.3336940674948128, 5.9740892131690684, 6.7994684722992922, -2.2136753287253477,
      5.8899411877308312, 5.8916369141240814, 6.7994684722992922, 7.9693638232609016, -2.6786908091935882,
      -1.8524477902921586, -1.8531212643937962, -2.2136753287253477, -2.6786908091935882, 6.2620135295833323;
  p.g << -3.457794189453125, 0, 0, 0, 0;
  p.A.setZero();
  p.b.setZero();
  p.lb.setZero();
  p.ub.setZero();
  for (const bool leastViolation : {false, true}) {
    QPSettings settings;
    settings.least_violation = leastViolation;
    QPSolver solver(5, 1, 0, settings);
    const QPResult& r = solver.solve(p, QPChange::All);
    REQUIRE(r.status == QPStatus::Optimal);
    CHECK(r.x.cwiseAbs().maxCoeff() <= 1e-8);  // the only feasible point
    CHECK(r.violation <= 1e-8);
    // The same problem without the zero row, and with a well-conditioned H, as before.
    QPProblem q = p;
    q.A.setZero(0, 5);
    q.b.resize(0);
    CHECK(solver.solve(q, QPChange::All).x.cwiseAbs().maxCoeff() <= 1e-6);
    q.H.setIdentity();
    CHECK(solver.solve(q, QPChange::All).x.cwiseAbs().maxCoeff() <= 1e-12);
  }
}
