#pragma once
// Random streams whose output depends only on (experiment seed, run, iteration,
// rollout index), so results are identical for any number of threads. The generator
// (xoshiro256**) and the normal sampler are written here rather than taken from
// <random>, whose distributions differ between standard libraries.

#include <cstdint>

namespace peglab {

/// Where a stream sits in an experiment.
struct StreamKey {
  std::uint64_t seed = 0;
  std::uint64_t run = 0;
  std::uint64_t iteration = 0;
  std::uint64_t rollout = 0;
};

class RandomStream {
 public:
  explicit RandomStream(const StreamKey& key);
  /// Next raw 64-bit value.
  std::uint64_t next_u64();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Standard normal N(0, 1) (Box-Muller; the spare value is kept for the next call).
  double normal();

 private:
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace peglab
