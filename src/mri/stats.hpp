#pragma once
// Small robust statistics used by several stages.
#include <vector>

namespace ll::mri {

// Percentiles (p in [0, 100], linear interpolation between order statistics) of `values`.
// The vector is reordered. Empty input gives 0s.
std::vector<double> percentiles(std::vector<float>& values, const std::vector<double>& ps);
double percentile(std::vector<float> values, double p);

}  // namespace ll::mri
