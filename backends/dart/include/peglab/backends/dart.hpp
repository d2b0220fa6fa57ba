#pragma once
// The DART 6.12 backend (planar joints, boxed LCP). No DART header is visible from here.

#include "peglab/core/backend.hpp"

namespace peglab {

/// Registry entry for "dart" (settings: collision_detector, lcp_solver, erp,
/// max_error_reduction_velocity, cfm, error_allowance; the last four are process-wide in
/// DART: a world that needs other values than a live world's is refused).
BackendEntry dart_backend();

}  // namespace peglab
