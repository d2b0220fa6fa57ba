#pragma once
// The MuJoCo 2.2.2 backend. No MuJoCo header is visible from here.

#include "peglab/core/backend.hpp"

namespace peglab {

/// Registry entry for "mujoco" (settings: timeconst, dampratio, solimp_*, solver,
/// iterations, tolerance, noslip_iterations, integrator, cone, max_contacts,
/// max_constraints; see the entry's settings for docs and ranges).
BackendEntry mujoco_backend();

}  // namespace peglab
