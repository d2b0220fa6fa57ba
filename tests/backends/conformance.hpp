#pragma once

#include <memory>
#include <string>

#include "peglab/core/backend.hpp"

namespace peglab::conformance {
/// The backend under test, set from --backend=<name>.
extern std::string g_backend;
/// Its registry entry, and a new world with its default settings.
const BackendEntry& backend_entry();
std::unique_ptr<World> new_world();
}  // namespace peglab::conformance
