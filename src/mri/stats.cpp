#include "mri/stats.hpp"

#include <algorithm>
#include <cmath>

namespace ll::mri {

std::vector<double> percentiles(std::vector<float>& v, const std::vector<double>& ps) {
  std::vector<double> out(ps.size(), 0.0);
  if (v.empty()) return out;
  const double n1 = double(v.size() - 1);
  for (std::size_t q = 0; q < ps.size(); ++q) {
    double pos = std::clamp(ps[q], 0.0, 100.0) / 100.0 * n1;
    auto lo = std::size_t(std::floor(pos));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(lo), v.end());
    double a = v[lo];
    double b = a;
    if (lo + 1 < v.size()) b = *std::min_element(v.begin() + std::ptrdiff_t(lo) + 1, v.end());
    out[q] = a + (pos - double(lo)) * (b - a);
  }
  return out;
}

double percentile(std::vector<float> v, double p) { return percentiles(v, {p})[0]; }

}  // namespace ll::mri
