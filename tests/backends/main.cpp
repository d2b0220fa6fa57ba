// Runs the conformance suite against one backend, chosen by --backend=<name>
// (ctest passes it; without it the suite runs against box2d).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "conformance.hpp"

namespace peglab::conformance {
std::string g_backend = "box2d";
}

int main(int argc, char** argv) {
  std::vector<char*> rest;
  const std::string flag = "--backend=";
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind(flag, 0) == 0) {
      peglab::conformance::g_backend = arg.substr(flag.size());
    } else {
      rest.push_back(argv[i]);
    }
  }
  doctest::Context context(static_cast<int>(rest.size()), rest.data());
  return context.run();
}
