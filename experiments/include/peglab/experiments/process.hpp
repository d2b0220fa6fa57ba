#pragma once
// Child processes without a shell: an argument vector, its own process group, ended with
// the suite. Paths with quotes, spaces or any other bytes reach the child unchanged.

#include <atomic>
#include <string>
#include <vector>

namespace peglab {

/// Runs argv[0] (looked up on PATH when it has no '/') with the arguments argv, in a new
/// process group that is sent SIGTERM if `stop` turns true while it runs, or if this
/// process dies (Linux: PR_SET_PDEATHSIG). With quiet, the child's stdout and stderr go
/// to /dev/null. Returns its exit status, 128 + the signal that ended it, or -1 if it
/// could not be started (no such program, fork failed).
int run_program(const std::vector<std::string>& argv, bool quiet,
                const std::atomic<bool>* stop = nullptr);

/// The argument vector as a POSIX shell would read it back (each argument single-quoted
/// where needed): for messages a user can copy, never for running.
std::string shell_quoted(const std::vector<std::string>& argv);

}  // namespace peglab
