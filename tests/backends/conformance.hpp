#pragma once

#include <string>

namespace peglab::conformance {
/// The backend under test, set from --backend=<name>.
extern std::string g_backend;
}  // namespace peglab::conformance
