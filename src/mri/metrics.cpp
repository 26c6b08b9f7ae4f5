#include "mri/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "mri/morphology.hpp"

namespace ll::mri {

double dice(const MaskGrid& a, const MaskGrid& b) {
  LL_CHECK(a.dims == b.dims);
  std::int64_t na = 0, nb = 0, both = 0;
  for (std::int64_t n = 0; n < a.size(); ++n) {
    bool x = a[n] != 0, y = b[n] != 0;
    na += x;
    nb += y;
    both += x && y;
  }
  return na + nb == 0 ? 1.0 : 2.0 * double(both) / double(na + nb);
}

double diceLabel(const MaskGrid& a, const MaskGrid& b, std::uint8_t label) {
  MaskGrid x = MaskGrid::like(a), y = MaskGrid::like(b);
  for (std::int64_t n = 0; n < a.size(); ++n) {
    x[n] = a[n] == label;
    y[n] = b[n] == label;
  }
  return dice(x, y);
}

SurfaceDistance surfaceDistance(const MaskGrid& a, const MaskGrid& b) {
  LL_CHECK(a.dims == b.dims);
  MaskGrid ba = boundary(a), bb = boundary(b);
  FloatGrid da = distanceSquaredMm(ba), db = distanceSquaredMm(bb);
  std::vector<double> d;
  for (std::int64_t n = 0; n < a.size(); ++n) {
    if (ba[n] && std::isfinite(db[n])) d.push_back(std::sqrt(double(db[n])));
    if (bb[n] && std::isfinite(da[n])) d.push_back(std::sqrt(double(da[n])));
  }
  SurfaceDistance s;
  if (d.empty()) return s;
  std::sort(d.begin(), d.end());
  double sum = 0;
  for (double x : d) sum += x;
  s.meanMm = sum / double(d.size());
  s.p95Mm = d[std::min(d.size() - 1, std::size_t(std::ceil(0.95 * double(d.size()))) - 1)];
  s.maxMm = d.back();
  return s;
}

}  // namespace ll::mri
