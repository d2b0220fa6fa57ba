#pragma once

namespace peglab {

/// The `peglab` command line. Returns the process exit status: 0 success, 1 a failure
/// while running, 2 bad usage or bad input.
int run_cli(int argc, char** argv);

}  // namespace peglab
