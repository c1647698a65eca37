#pragma once
// Where a robot can touch the world, as a model declares it (e.g. a sole's polygon in the URDF).
#include <dbm/spatial/types.hpp>

#include <string>

namespace dbm {

/// A contact site declared with the model: a convex polygon in the x-y plane of `frame`
/// (z = 0 is the contact plane, +z points from the environment into the robot). A single
/// vertex is a point contact, two a line contact. Contact::fromSite turns it into a Contact.
struct ContactSite {
  std::string name;
  std::string frame;
  MatrixX2d vertices;
};

}  // namespace dbm
