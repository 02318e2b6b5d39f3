// Summary statistics of error lists, as evo's get_all_statistics computes them.
#pragma once

#include <vector>

#include "reports/report_json.h"

namespace metrics {

using reports::Stats;

// rmse, mean, median (mean of the two middle values for an even count), std (divides by n),
// min, max and n. All zero with n = 0 for an empty list.
Stats ComputeStats(const std::vector<double>& values);

// The q-quantile (0..1) with linear interpolation between order statistics (numpy's default);
// 0 for an empty list.
double Quantile(std::vector<double> values, double q);

}  // namespace metrics
