#include <catch2/catch.hpp>
#include <dbm/geometry/contact.hpp>

#include <limits>

using namespace dbm;

TEST_CASE("a surface contact keeps the corners of its points' convex hull", "[contact]") {
  const FrictionCone cone = FrictionCone::typeA(0.5, 4);
  MatrixX2d points(7, 2);
  // A square with an interior point, a point on an edge and a duplicate corner.
  points << 0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5, 0.5, 0.0, 1, 1;
  const Contact c = Contact::surface(points, cone);
  REQUIRE(c.vertices().rows() == 4);
  double area2 = 0;  // positive: counter-clockwise
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    area2 += c.vertices()(i, 0) * c.vertices()(j, 1) - c.vertices()(j, 0) * c.vertices()(i, 1);
  }
  CHECK(area2 == Approx(2.0));
  CHECK(c.kind() == ContactKind::Surface);
  CHECK(std::string(toString(c.kind())) == "surface");
}

TEST_CASE("contacts reject degenerate and non-finite input", "[contact][bad-input]") {
  const FrictionCone cone = FrictionCone::typeA(0.5, 4);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  MatrixX2d two(2, 2);
  two << 0, 0, 1, 0;
  CHECK_THROWS_WITH(Contact::surface(two, cone), Catch::Contains("at least 3"));
  MatrixX2d collinear(4, 2);
  collinear << 0, 0, 1, 1, 2, 2, 3, 3;
  CHECK_THROWS_WITH(Contact::surface(collinear, cone), Catch::Contains("collinear"));
  MatrixX2d coincident(3, 2);
  coincident << 0.1, 0.1, 0.1, 0.1, 0.1, 0.1;
  CHECK_THROWS_AS(Contact::surface(coincident, cone), std::invalid_argument);
  MatrixX2d withNan(3, 2);
  withNan << 0, 0, 1, 0, nan, 1;
  CHECK_THROWS_WITH(Contact::surface(withNan, cone), Catch::Contains("finite"));
  MatrixX2d withInf(3, 2);
  withInf << 0, 0, 1, 0, 0, inf;
  CHECK_THROWS_AS(Contact::surface(withInf, cone), std::invalid_argument);
  CHECK_THROWS_AS(Contact::surface(MatrixX2d(0, 2), cone), std::invalid_argument);
  CHECK_THROWS_WITH(Contact::line({0.1, 0.2}, {0.1, 0.2}, cone), Catch::Contains("distinct"));
  CHECK_THROWS_AS(Contact::line({nan, 0}, {1, 0}, cone), std::invalid_argument);
  CHECK_THROWS_AS(Contact::point(cone, {0, inf}), std::invalid_argument);
  CHECK_THROWS_AS(Contact::point(cone, {0, 0}, {0, 0, nan}), std::invalid_argument);
  MatrixX2d square(4, 2);
  square << 0, 0, 1, 0, 1, 1, 0, 1;
  const Contact c = Contact::surface(square, cone);
  CHECK_THROWS_WITH(c.partial({0, 9}), Catch::Contains("9"));
  CHECK_THROWS_AS(c.partial({}), std::invalid_argument);
  CHECK_THROWS_AS(c.partial({1, 1}), std::invalid_argument);  // the same corner twice is no line
}
