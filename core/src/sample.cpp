#include "peglab/core/sample.hpp"

#include <algorithm>

#include "peglab/core/policy.hpp"

namespace peglab {

const char* describe_needs(SampleNeeds needs) {
  switch (needs) {
    case SampleNeeds::cost:
      return "the costs of noise-free rollouts";
    case SampleNeeds::score:
      return "the score of its exploration (the sum over steps of grad log pi)";
    case SampleNeeds::parameter_noise:
      return "parameter-space exploration records (per-step noise, basis and activation)";
  }
  return "?";
}

bool Learnable::serves_needs(SampleNeeds needs) const {
  return std::find(serves.begin(), serves.end(), needs) != serves.end();
}

}  // namespace peglab
