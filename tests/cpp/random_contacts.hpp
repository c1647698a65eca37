#pragma once
// Random contacts for property tests: convex polygons of random size, random pyramids and
// reference points, from a seeded generator so failures reproduce.
#include <dbm/geometry/contact.hpp>

#include <cmath>
#include <random>

namespace dbm::test {

inline MatrixX2d randomPolygon(std::mt19937& rng, int points) {
  std::uniform_real_distribution<double> coord(-0.15, 0.15);
  MatrixX2d p(points, 2);
  for (int i = 0; i < points; ++i) p.row(i) << coord(rng), 0.4 * coord(rng);
  return p;
}

inline FrictionCone randomCone(std::mt19937& rng, int minFaces = 3, int maxFaces = 8) {
  std::uniform_real_distribution<double> mu(0.2, 1.2), phase(-3.2, 3.2);
  std::uniform_int_distribution<int> faces(minFaces, maxFaces);
  return FrictionCone(mu(rng), faces(rng), phase(rng));
}

inline Eigen::Vector3d randomReference(std::mt19937& rng) {
  std::uniform_real_distribution<double> coord(-0.05, 0.05);
  return {coord(rng), coord(rng), coord(rng)};
}

inline Contact randomSurface(std::mt19937& rng, int minFaces = 3, int maxFaces = 8) {
  std::uniform_int_distribution<int> count(3, 7);
  for (;;) {
    try {
      return Contact::surface(randomPolygon(rng, count(rng)), randomCone(rng, minFaces, maxFaces),
                              randomReference(rng));
    } catch (const std::invalid_argument&) {  // a degenerate draw: try again
    }
  }
}

}  // namespace dbm::test
