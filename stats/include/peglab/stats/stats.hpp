#pragma once
// The statistics peglab's reports and CSV summaries use, computed once here (the figure
// scripts read the results from the CSVs and do not recompute them).

#include <utility>
#include <vector>

namespace peglab {

/// Wilson score interval for k successes in n trials at 95% (z = 1.96): {low, high};
/// {0, 1} for n = 0.
std::pair<double, double> wilson_interval(int successes, int trials);

/// The q-quantile (0 <= q <= 1) of a non-empty sample with linear interpolation between
/// order statistics (numpy's default, "linear"); an infinite value (a diverged run) is
/// kept, never turned into NaN by the interpolation.
double quantile(std::vector<double> values, double q);

/// Magnitude at which a rate first falls to 0.5, linear between grid points; NaN if it
/// never does within the grid, 0 if it is below 0.5 at the first magnitude.
double half_success_magnitude(const std::vector<double>& magnitudes,
                              const std::vector<double>& rates);

}  // namespace peglab
