#include "render/common/skip_flags.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/huge_pages.hpp"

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
                                        const std::vector<std::uint8_t>& coarse, const SkipLevels& s,
                                        std::size_t padding) {
  std::vector<std::uint8_t> out;
  out.reserve(fineRanges.size() + padding);
  adviseHugePages(out.data(), fineRanges.size() + padding);
  out.resize(fineRanges.size() + padding, 0);
  // Local copies: the byte stores below may alias anything, so the compiler would reload the
  // view (and redo any()'s division) per block otherwise.
  const OpacityRangeView r = range;
  const SkipLevels L = s;
  const int per = L.finePerBrick, C = L.coarseBricks;
  const BrickRange* ranges = fineRanges.data();
  std::uint8_t* o = out.data();
  tbb::parallel_for(0, L.fbz, [&](int z) {
    const int bz = z / per;
    for (int y = 0; y < L.fby; ++y) {
      const int by = y / per;
      const std::uint8_t* brickRow = bricks.data() + (std::size_t(bz) * L.by + by) * L.bx;
      const std::uint8_t* coarseRow =
          coarse.empty() ? nullptr : coarse.data() + (std::size_t(bz / C) * L.cby + by / C) * L.cbx;
      const std::size_t row = (std::size_t(z) * L.fby + y) * L.fbx;
      // Brick by brick along the row: its own and its coarse block's bits are the same for its
      // `per` fine blocks.
      for (int bx = 0, x = 0; x < L.fbx; ++bx) {
        const bool co = coarseRow == nullptr || (coarseRow[bx / C] & 1) != 0;
        const std::uint8_t bits = std::uint8_t((brickRow[bx] != 0 ? 2 : 0) | (co ? 4 : 0));
        for (const int xe = std::min(x + per, L.fbx); x < xe; ++x) {
          const BrickRange& f = ranges[row + std::size_t(x)];
          o[row + std::size_t(x)] = std::uint8_t(bits | (r.any(f.lo, f.hi) ? 1 : 0));
        }
      }
    }
  });
  return out;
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

namespace {
// o[x] = min(o[x], max(d, a[x])): one row of a capped min-max window (distinct rows, vectorised).
void minMaxRow(std::uint8_t* __restrict o, const std::uint8_t* __restrict a, std::uint8_t d, int n) {
  for (int x = 0; x < n; ++x) o[x] = std::min(o[x], std::max(d, a[x]));
}

// The capped window across rows: o = min over the rows at pos + d (|d| < cap, inside [0, count))
// of max(|d|, row), starting from cap. row(q): the row at position q, n values.
template <class Row>
void minMaxWindow(std::uint8_t* o, int pos, int count, int cap, int n, Row&& row) {
  std::fill(o, o + n, std::uint8_t(cap));
  for (int d = -cap + 1; d < cap; ++d) {
    const int q = pos + d;
    if (q >= 0 && q < count) minMaxRow(o, row(q), std::uint8_t(std::abs(d)), n);
  }
}
}  // namespace

void markEmptyRadii(std::uint8_t* flags, int fbx, int fby, int fbz) {
  if (fbx <= 0 || fby <= 0 || fbz <= 0) return;
  constexpr int kCap = kFineRadiusMax + 1;  // distances are capped here (radius = distance - 1)
  const std::size_t slice = std::size_t(fbx) * std::size_t(fby);
  std::vector<std::uint8_t> dist(slice * std::size_t(fbz));  // after x and y (written before read)
  tbb::parallel_for(0, fbz, [&](int z) {
    std::vector<std::uint8_t> ax(slice), own(static_cast<std::size_t>(fbx));
    const std::uint8_t* f = flags + slice * std::size_t(z);
    for (int y = 0; y < fby; ++y) {  // along x: the nearest non-empty block over x - 7 .. x + 7
      const std::size_t row = std::size_t(y) * std::size_t(fbx);
      std::uint8_t* __restrict e = own.data();
      for (int x = 0; x < fbx; ++x) e[x] = (f[row + std::size_t(x)] & 1) == 0 ? std::uint8_t(kCap) : 0;
      std::uint8_t* o = ax.data() + row;
      std::copy(e, e + fbx, o);
      for (int d = -kCap + 1; d < kCap; ++d) {
        const int x0 = d < 0 ? -d : 0, x1 = d > 0 ? fbx - d : fbx;
        if (d != 0 && x1 > x0) minMaxRow(o + x0, e + x0 + d, std::uint8_t(std::abs(d)), x1 - x0);
      }
    }
    std::uint8_t* out = dist.data() + slice * std::size_t(z);
    for (int y = 0; y < fby; ++y)  // then y: the nearest over rows y - 7 .. y + 7
      minMaxWindow(out + std::size_t(y) * std::size_t(fbx), y, fby, kCap, fbx,
                   [&](int q) { return ax.data() + std::size_t(q) * std::size_t(fbx); });
  });
  tbb::parallel_for(0, fbz, [&](int z) {  // then z, into the flags' bits 5-7
    std::vector<std::uint8_t> best(static_cast<std::size_t>(fbx));
    for (int y = 0; y < fby; ++y) {
      const std::size_t row = std::size_t(y) * std::size_t(fbx);
      minMaxWindow(best.data(), z, fbz, kCap, fbx, [&](int q) { return dist.data() + slice * std::size_t(q) + row; });
      std::uint8_t* f = flags + slice * std::size_t(z) + row;
      for (int x = 0; x < fbx; ++x) {
        const int r = best[std::size_t(x)] > 0 ? best[std::size_t(x)] - 1 : 0;
        f[x] = std::uint8_t((f[x] & ((1 << kFineRadiusShift) - 1)) | (r << kFineRadiusShift));
      }
    }
  });
}

}  // namespace ll::render
