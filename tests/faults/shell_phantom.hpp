#pragma once
// A phantom of concentric shells for the fault tests (memory caps, viewer threads).
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/volume.hpp"

namespace ll::test {

// Concentric shells on an n^3 int16 grid (1 mm voxels): values[0] outside radius fractions[0]
// of the half-width, values[1] out to fractions[1], ..., the last value at the centre.
inline Volume shellVolume(int n, const std::vector<double>& fractions, const std::vector<int>& values) {
  Volume v({n, n, n}, VoxelType::Int16);
  auto* d = static_cast<std::int16_t*>(v.data());
  const double c = 0.5 * (n - 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double r = std::sqrt((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c)) / (0.5 * n);
        std::size_t s = 0;
        while (s < fractions.size() && r <= fractions[s]) ++s;
        d[v.index(i, j, k)] = std::int16_t(values[s]);
      }
  return v;
}

}  // namespace ll::test
