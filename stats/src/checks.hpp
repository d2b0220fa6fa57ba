#pragma once
// Argument checks shared by the statistics sources (private: not installed). A bad
// argument is the caller's mistake, so it throws std::invalid_argument rather than letting a
// NaN through into a report.

#include <climits>
#include <cmath>
#include <stdexcept>

#include "peglab/stats/tests.hpp"

namespace peglab::detail {

inline void require(bool ok, const char* message) {
  if (!ok) throw std::invalid_argument(message);
}

/// x strictly between 0 and 1 (a level, alpha or power); NaN fails too.
inline bool open_unit(double x) { return x > 0 && x < 1; }

/// z_{1-alpha} + z_{power}: how many standard errors the effect must span for a one-sided
/// test at alpha to reach `power`.
inline double power_z_sum(double alpha, double power, const char* message) {
  require(open_unit(alpha) && open_unit(power) && power > alpha, message);
  return normal_quantile(1 - alpha) + normal_quantile(power);
}

/// ceil(x) as an int, saturating at INT_MAX (a vanishing effect needs "more than any budget").
inline int ceil_count(double x) {
  return x >= static_cast<double>(INT_MAX) ? INT_MAX : static_cast<int>(std::ceil(x));
}

}  // namespace peglab::detail
