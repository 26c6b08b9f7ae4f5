#include "render/common/brick_grid.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <type_traits>

#include "core/huge_pages.hpp"

namespace ll::render {

namespace {

// lo = min(lo, v), hi = max(hi, v), leaving out NaN (a NaN already in lo / hi is replaced).
template <class T>
inline void widen(T& lo, T& hi, T vlo, T vhi) {
  if constexpr (std::is_floating_point_v<T>) {
    lo = (vlo < lo || lo != lo) ? vlo : lo;
    hi = (vhi > hi || hi != hi) ? vhi : hi;
  } else {
    lo = vlo < lo ? vlo : lo;
    hi = vhi > hi ? vhi : hi;
  }
}

// lo/hi[i] (n of them) widened by a[i] .. b[i]; with first, set to them.
template <class T>
void fold(T* __restrict lo, T* __restrict hi, const T* a, const T* b, std::size_t n, bool first) {
  if (first) {
    std::copy(a, a + n, lo);
    std::copy(b, b + n, hi);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) widen(lo[i], hi[i], a[i], b[i]);
}

template <class T>
BrickRange rescaled(T lo, T hi, double slope, double intercept) {
  if (slope == 1.0 && intercept == 0.0) return BrickRange{float(lo), float(hi)};  // the same floats, cheaper
  double a = slope * double(lo) + intercept, b = slope * double(hi) + intercept;
  if (a > b) std::swap(a, b);
  return BrickRange{float(a), float(b)};
}

// Per-thread scratch: a z-reduced slab per level (min and max, nx * ny each) and a y-reduced row.
template <class T>
struct Scratch {
  std::vector<T> fineLo, fineHi, brickLo, brickHi, rowLo, rowHi;
};

// The ranges of block slab kz of level L from its z reduction (lo, hi over the slab's slices):
// reduce along y, then x, each block over [k*size - border, (k+1)*size + border], clamped.
template <class T>
void reduceYX(const T* lo, const T* hi, int nx, int ny, RangeLevel& L, int kz, Scratch<T>& s, double slope,
              double intercept) {
  const std::size_t row = std::size_t(nx);
  s.rowLo.resize(row);
  s.rowHi.resize(row);
  for (int ky = 0; ky < L.by; ++ky) {
    const int y0 = std::max(ky * L.size - L.border, 0), y1 = std::min((ky + 1) * L.size + L.border, ny - 1);
    for (int y = y0; y <= y1; ++y)
      fold(s.rowLo.data(), s.rowHi.data(), lo + std::size_t(y) * row, hi + std::size_t(y) * row, row, y == y0);
    BrickRange* out = L.ranges.data() + (std::size_t(kz) * L.by + ky) * L.bx;
    for (int kx = 0; kx < L.bx; ++kx) {
      const int x0 = std::max(kx * L.size - L.border, 0), x1 = std::min((kx + 1) * L.size + L.border, nx - 1);
      T a = s.rowLo[std::size_t(x0)], b = s.rowHi[std::size_t(x0)];
      for (int x = x0 + 1; x <= x1; ++x) widen(a, b, s.rowLo[std::size_t(x)], s.rowHi[std::size_t(x)]);
      out[kx] = rescaled(a, b, slope, intercept);
    }
  }
}

template <class T>
void build(const Volume& v, BrickGrid& g) {
  const int nx = int(v.dims().x), ny = int(v.dims().y), nz = int(v.dims().z);
  const std::size_t slice = std::size_t(nx) * std::size_t(ny);
  const T* data = static_cast<const T*>(v.data());
  const double slope = v.slope(), intercept = v.intercept();
  RangeLevel& B = g.bricks;
  RangeLevel& F = g.fine;
  const bool fine = F.size > 0;
  const int per = fine ? B.size / F.size : 0;  // fine slabs per brick slab
  tbb::enumerable_thread_specific<Scratch<T>> scratch;
  // A slab's z reduction over slices [z0, z1] (clamped) into lo / hi (first: set, else widen).
  auto foldSlices = [&](T* lo, T* hi, int z0, int z1, bool first) {
    z0 = std::max(z0, 0);
    z1 = std::min(z1, nz - 1);
    for (int z = z0; z <= z1; ++z) {
      const T* s = data + std::size_t(z) * slice;
      fold(lo, hi, s, s, slice, first && z == z0);
    }
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, B.bz, 1), [&](const tbb::blocked_range<int>& r) {
    Scratch<T>& s = scratch.local();
    s.brickLo.resize(slice);
    s.brickHi.resize(slice);
    if (fine) {
      s.fineLo.resize(slice);
      s.fineHi.resize(slice);
    }
    for (int kz = r.begin(); kz < r.end(); ++kz) {
      T* blo = s.brickLo.data();
      T* bhi = s.brickHi.data();
      if (!fine) {
        foldSlices(blo, bhi, kz * B.size - B.border, (kz + 1) * B.size + B.border, true);
      } else {
        // The brick's slices [kz*B - 1, (kz+1)*B + 1]: its fine slabs cover [kz*B, (kz+1)*B]
        // (the last one reaches the volume's last slice), the border slices are folded after.
        for (int j = 0; j < per; ++j) {
          const int fz = kz * per + j;
          if (fz >= F.bz) break;
          foldSlices(s.fineLo.data(), s.fineHi.data(), fz * F.size - F.border, (fz + 1) * F.size + F.border, true);
          reduceYX(s.fineLo.data(), s.fineHi.data(), nx, ny, F, fz, s, slope, intercept);
          fold(blo, bhi, s.fineLo.data(), s.fineHi.data(), slice, j == 0);
        }
        for (int b = 1; b <= B.border; ++b) {
          if (kz * B.size - b >= 0) foldSlices(blo, bhi, kz * B.size - b, kz * B.size - b, false);
          if ((kz + 1) * B.size + b <= nz - 1) foldSlices(blo, bhi, (kz + 1) * B.size + b, (kz + 1) * B.size + b, false);
        }
      }
      reduceYX(blo, bhi, nx, ny, B, kz, s, slope, intercept);
    }
  });
}

}  // namespace

BrickGrid buildBrickGrid(const Volume& volume, int brickSize, int fineSize) {
  auto pow2 = [](int v) { return v > 0 && (v & (v - 1)) == 0; };
  const int nx = int(volume.dims().x), ny = int(volume.dims().y), nz = int(volume.dims().z);
  BrickGrid g;
  auto level = [&](RangeLevel& L, int size, int border) {
    L.size = size;
    L.border = border;
    L.bx = blockCount(nx, size);
    L.by = blockCount(ny, size);
    L.bz = blockCount(nz, size);
    const std::size_t n = std::size_t(L.bx) * L.by * L.bz;
    L.ranges.reserve(n);
    adviseHugePages(L.ranges.data(), n * sizeof(BrickRange));
    L.ranges.resize(n);  // not zeroed (BrickRange's constructor): the build writes every entry
  };
  level(g.bricks, std::max(brickSize, 1), 1);
  // The fine slabs tile the bricks' (their own z reduction is the bricks'): powers of two that divide.
  if (fineSize > 0 && fineSize < brickSize && pow2(fineSize) && pow2(brickSize)) level(g.fine, fineSize, 0);
  dispatchVoxelType(volume.type(), [&](auto tag) { build<decltype(tag)>(volume, g); });
  return g;
}

std::vector<std::uint8_t> brickFlags(const std::vector<BrickRange>& ranges, const OpacityRangeView& range) {
  std::vector<std::uint8_t> out(ranges.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ranges.size(), 1 << 14), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) out[i] = range.any(ranges[i].lo, ranges[i].hi) ? 1 : 0;
  });
  return out;
}

}  // namespace ll::render
