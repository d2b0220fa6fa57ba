#include "peglab/core/errors.hpp"

namespace peglab {

// Out of line: the key functions that anchor the type information in this library.
InputError::~InputError() = default;
ParamError::~ParamError() = default;
RunError::~RunError() = default;

}  // namespace peglab
