#pragma once
// Postures and contact sequences (paper sections 3 and 5): the Ipopt posture generator and the
// limb-by-limb contact planner.
#include <dbm/planning/contact_planner.hpp>
#include <dbm/planning/contact_target.hpp>
#include <dbm/planning/posture_generator.hpp>
#include <dbm/planning/scenes.hpp>
#include <dbm/planning/world.hpp>
