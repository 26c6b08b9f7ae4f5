#include "render/common/skip_flags.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace ll::render {

std::vector<std::uint8_t> coarseSkipFlags(const std::vector<std::uint8_t>& bricks, const SkipLevels& s) {
  const int C = s.coarseBricks;
  std::vector<std::uint8_t> out;
  if (C <= 1 || bricks.empty()) return out;
  out.assign(std::size_t(s.cbx) * s.cby * s.cbz, 0);
  for (int cz = 0; cz < s.cbz; ++cz)
    for (int cy = 0; cy < s.cby; ++cy)
      for (int cx = 0; cx < s.cbx; ++cx) {
        bool any = false, all = true;
        for (int z = cz * C; z < std::min((cz + 1) * C, s.bz); ++z)
          for (int y = cy * C; y < std::min((cy + 1) * C, s.by); ++y)
            for (int x = cx * C; x < std::min((cx + 1) * C, s.bx); ++x) {
              const bool v = bricks[(std::size_t(z) * s.by + y) * s.bx + x] != 0;
              any = any || v;
              all = all && v;
            }
        out[(std::size_t(cz) * s.cby + cy) * s.cbx + cx] = std::uint8_t((any ? 1 : 0) | (all ? 2 : 0));
      }
  return out;
}

std::vector<std::uint8_t> fineSkipFlags(const std::vector<BrickRange>& fineRanges, const OpacityRangeView& range,
                                        const std::vector<std::uint8_t>& bricks,
                                        const std::vector<std::uint8_t>& coarse, const SkipLevels& s) {
  std::vector<std::uint8_t> out(fineRanges.size(), 0);
  const int per = s.finePerBrick, C = s.coarseBricks;
  // Parallel over z (tens of millions of blocks for a 640^3 volume: ~0.5 s on one thread).
  tbb::parallel_for(0, s.fbz, [&](int z) {
    for (int y = 0; y < s.fby; ++y)
      for (int x = 0; x < s.fbx; ++x) {
        const std::size_t i = (std::size_t(z) * s.fby + y) * s.fbx + x;
        const int bx = x / per, by = y / per, bz = z / per;
        const bool brick = bricks[(std::size_t(bz) * s.by + by) * s.bx + bx] != 0;
        const bool co = coarse.empty() || (coarse[(std::size_t(bz / C) * s.cby + by / C) * s.cbx + bx / C] & 1) != 0;
        const bool own = range.any(fineRanges[i].lo, fineRanges[i].hi);
        out[i] = std::uint8_t((own ? 1 : 0) | (brick ? 2 : 0) | (co ? 4 : 0));
      }
  });
  return out;
}

std::vector<BrickRange> neighbourRanges(const std::vector<BrickRange>& fineRanges, int fbx, int fby, int fbz) {
  // Separable: the 3-wide min / max along x, then y, then z.
  std::vector<BrickRange> a = fineRanges, b(fineRanges.size());
  const std::ptrdiff_t stride[3] = {1, fbx, std::ptrdiff_t(fbx) * fby};
  const int n[3] = {fbx, fby, fbz};
  for (int axis = 0; axis < 3; ++axis) {
    tbb::parallel_for(0, fbz, [&](int z) {
      for (int y = 0; y < fby; ++y)
        for (int x = 0; x < fbx; ++x) {
          const int c[3] = {x, y, z};
          const std::size_t i = (std::size_t(z) * fby + y) * fbx + x;
          BrickRange r = a[i];
          for (int d = -1; d <= 1; d += 2) {
            const int q = c[axis] + d;
            if (q < 0 || q >= n[axis]) continue;
            const BrickRange& o = a[std::size_t(std::ptrdiff_t(i) + d * stride[axis])];
            r.lo = std::min(r.lo, o.lo);
            r.hi = std::max(r.hi, o.hi);
          }
          b[i] = r;
        }
    });
    std::swap(a, b);
  }
  return a;
}

bool oneLabelOver(const LabelBandsView& bands, float lo, float hi, bool exact) {
  const float slack = exact ? 0.f : 4.f * 1.2e-7f * std::max({1.f, std::fabs(lo), std::fabs(hi)});
  const float a = lo - slack, b = hi + slack;
  const int n = std::min(bands.count, LabelBandsView::kMax);
  for (int j = 0; j < n; ++j) {
    const bool touches = bands.lo[j] <= b && bands.hi[j] >= a;
    if (!touches) continue;
    // The first band that any value of [a, b] falls in: it must hold all of them, since an
    // earlier band holds none and a value outside it would take a later band or none.
    return bands.lo[j] <= a && bands.hi[j] >= b;
  }
  return true;  // no band: label 0 throughout
}

}  // namespace ll::render
