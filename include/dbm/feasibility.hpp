#pragma once
// Motion feasibility on a stance (paper section 3): is a CoM motion feasible and by what
// margin, can a contact be broken, which CoM offset makes it feasible; many checks at once.
#include <dbm/feasibility/motion_batch.hpp>
#include <dbm/feasibility/motion_checker.hpp>
#include <dbm/feasibility/motion_demand.hpp>
