#include "peglab/experiments/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/prctl.h>
#endif

#include <cerrno>
#include <chrono>
#include <thread>

namespace peglab {

int run_program(const std::vector<std::string>& argv, bool quiet, const std::atomic<bool>* stop) {
  if (argv.empty()) return -1;
  // everything the child needs is prepared before fork: after it, in a process whose
  // other threads are gone, only async-signal-safe calls are allowed until exec
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t child = fork();
  if (child < 0) return -1;
  if (child == 0) {
    setpgid(0, 0);  // its own group, so the suite can end it and what it starts
#if defined(__linux__)
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
#endif
    if (quiet) {
      const int null = open("/dev/null", O_WRONLY);
      if (null >= 0) {
        dup2(null, STDOUT_FILENO);
        dup2(null, STDERR_FILENO);
      }
    }
    execvp(args[0], args.data());
    _exit(127);  // not started: no such program or not executable
  }
  setpgid(child, child);  // also here, so that it holds before the child runs
  int status = 0;
  bool ended = false;
  while (true) {
    const pid_t done = waitpid(child, &status, stop != nullptr ? WNOHANG : 0);
    if (done == child) break;
    if (done < 0 && errno != EINTR) return -1;
    if (stop != nullptr && stop->load() && !ended) {
      kill(-child, SIGTERM);  // the whole group
      ended = true;
    }
    if (stop != nullptr) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status) == 127 ? -1 : WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::string shell_quoted(const std::vector<std::string>& argv) {
  std::string out;
  for (const std::string& a : argv) {
    if (!out.empty()) out += ' ';
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789_-./=:,+@%") == std::string::npos;
    if (plain) {
      out += a;
      continue;
    }
    out += '\'';
    for (const char c : a) {
      if (c == '\'') {
        out += "'\\''";
      } else {
        out += c;
      }
    }
    out += '\'';
  }
  return out;
}

}  // namespace peglab
