#pragma once
// The whole-body controller: strict task priorities with contact stability inside.
#include <dbm/control/output.hpp>
#include <dbm/control/settings.hpp>
#include <dbm/control/tasks.hpp>
#include <dbm/control/whole_body_controller.hpp>
