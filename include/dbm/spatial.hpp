#pragma once
// Spatial algebra: fixed-size aliases, rigid transforms, cross-product helpers.
#include <dbm/spatial/transform.hpp>
#include <dbm/spatial/types.hpp>
