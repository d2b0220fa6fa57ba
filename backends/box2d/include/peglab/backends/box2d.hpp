#pragma once
// The Box2D 2.4.1 backend. No Box2D header is visible from here.

#include "peglab/core/backend.hpp"

namespace peglab {

/// Registry entry for "box2d" (settings: velocity_iterations, position_iterations).
BackendEntry box2d_backend();

}  // namespace peglab
