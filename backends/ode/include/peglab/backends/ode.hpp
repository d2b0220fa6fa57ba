#pragma once
// The ODE 0.16 backend (double precision, bodies held in the plane by Plane2D joints).
// No ODE header is visible from here.

#include "peglab/core/backend.hpp"

namespace peglab {

/// Registry entry for "ode" (settings: quickstep, quickstep_iterations, erp, cfm,
/// max_correcting_vel, surface_layer, contacts_per_pair, coulomb_friction,
/// drift_correction, bounce_velocity).
BackendEntry ode_backend();

}  // namespace peglab
