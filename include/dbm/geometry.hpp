#pragma once
// Contacts and their Dynamic Balance Matrices: friction pyramids, point/line/surface contacts,
// the DBM of one contact, stances (the composite DBM and the contact matrix), yaw-torque ranges.
#include <dbm/geometry/balance_matrix.hpp>
#include <dbm/geometry/contact.hpp>
#include <dbm/geometry/contact_site.hpp>
#include <dbm/geometry/friction_cone.hpp>
#include <dbm/geometry/stance.hpp>
#include <dbm/geometry/yaw_torque.hpp>
