#pragma once
// The Bullet 3.24 backend (double precision, bodies constrained to the plane).
// No Bullet header is visible from here.

#include "peglab/core/backend.hpp"

namespace peglab {

/// Registry entry for "bullet" (settings: solver_iterations, erp, split_impulse,
/// split_impulse_threshold, warm_starting).
BackendEntry bullet_backend();

}  // namespace peglab
