#include "app/viewer/core/slice_view.hpp"

#include <algorithm>
#include <cmath>

#include "lens/lens.hpp"
#include "render/kernel/lens_classifier.hpp"
#include "transfer/trapezoid.hpp"

namespace ll::app {

const char* sliceAxisName(SliceAxis a) {
  switch (a) {
    case SliceAxis::Axial: return "axial";
    case SliceAxis::Coronal: return "coronal";
    case SliceAxis::Sagittal: return "sagittal";
  }
  return "?";
}

PaneLayout layoutPanes(Layout layout, const PaneRect& v) {
  PaneLayout l;
  constexpr float gap = 1.f;
  switch (layout) {
    case Layout::ThreeD: l.pane[kPane3d] = v; break;
    case Layout::Slices: {
      const float w = std::max(1.f, (v.w - 2 * gap) / 3.f);
      l.pane[int(SliceAxis::Axial)] = {v.x, v.y, w, v.h};
      l.pane[int(SliceAxis::Coronal)] = {v.x + w + gap, v.y, w, v.h};
      l.pane[int(SliceAxis::Sagittal)] = {v.x + 2 * (w + gap), v.y, w, v.h};
      break;
    }
    case Layout::Quad: {
      const float w = std::max(1.f, (v.w - gap) / 2.f), h = std::max(1.f, (v.h - gap) / 2.f);
      l.pane[int(SliceAxis::Axial)] = {v.x, v.y, w, h};
      l.pane[int(SliceAxis::Sagittal)] = {v.x + w + gap, v.y, w, h};
      l.pane[int(SliceAxis::Coronal)] = {v.x, v.y + h + gap, w, h};
      l.pane[kPane3d] = {v.x + w + gap, v.y + h + gap, w, h};
      break;
    }
  }
  return l;
}

int paneAt(const PaneLayout& l, double px, double py) {
  for (int i = 0; i < 4; ++i)
    if (l.pane[i].contains(px, py)) return i;
  return -1;
}

SlicePlane slicePlane(SliceAxis axis, Convention c) {
  SlicePlane p;
  p.axis = axis;
  // Radiological: the screen's right is the patient's left (-x); neurological: the patient's right.
  const Vec3 lr = c == Convention::Radiological ? Vec3{-1, 0, 0} : Vec3{1, 0, 0};
  switch (axis) {
    case SliceAxis::Axial:
      p.right = lr;
      p.up = {0, 1, 0};  // anterior at the top
      p.normal = {0, 0, 1};
      p.normalAxis = 2;
      break;
    case SliceAxis::Coronal:
      p.right = lr;
      p.up = {0, 0, 1};
      p.normal = {0, 1, 0};
      p.normalAxis = 1;
      break;
    case SliceAxis::Sagittal:
      p.right = {0, -1, 0};  // posterior on the right: the nose points left
      p.up = {0, 0, 1};
      p.normal = {1, 0, 0};
      p.normalAxis = 0;
      break;
  }
  return p;
}

char directionLetter(const Vec3& d) {
  const double ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
  if (ax >= ay && ax >= az) return d.x >= 0 ? 'R' : 'L';
  if (ay >= az) return d.y >= 0 ? 'A' : 'P';
  return d.z >= 0 ? 'S' : 'I';
}

EdgeLetters edgeLetters(const SlicePlane& p) {
  return {directionLetter(-p.right), directionLetter(p.right), directionLetter(p.up), directionLetter(-p.up)};
}

namespace {
// The box's extent along a world unit axis (the planes' axes are world axes).
void extentAlong(const Box& b, const Vec3& axis, double& lo, double& hi) {
  const double a = dot(b.lo, axis), c = dot(b.hi, axis);
  lo = std::min(a, c);
  hi = std::max(a, c);
}
}  // namespace

SliceFrame sliceFrame(SliceAxis axis, Convention convention, const Box& bounds, const Vec3& cursor, const PaneRect& pane,
                      double zoom) {
  SliceFrame f;
  f.plane = slicePlane(axis, convention);
  f.pane = pane;
  double u0, u1, v0, v1;
  extentAlong(bounds, f.plane.right, u0, u1);
  extentAlong(bounds, f.plane.up, v0, v1);
  const double w = std::max(1.0, double(pane.w)), h = std::max(1.0, double(pane.h));
  f.mmPerPixel = std::max((u1 - u0) / w, (v1 - v0) / h) / (zoom > 0 ? zoom : 1.0);
  if (!(f.mmPerPixel > 0)) f.mmPerPixel = 1;
  f.centreWorld = f.plane.right * (0.5 * (u0 + u1)) + f.plane.up * (0.5 * (v0 + v1)) +
                  f.plane.normal * dot(cursor, f.plane.normal);
  return f;
}

Vec3 SliceFrame::worldAt(double px, double py) const {
  const double dx = px - (double(pane.x) + 0.5 * pane.w), dy = py - (double(pane.y) + 0.5 * pane.h);
  return centreWorld + plane.right * (dx * mmPerPixel) - plane.up * (dy * mmPerPixel);
}

void SliceFrame::paneAt(const Vec3& world, double& px, double& py) const {
  const Vec3 d = world - centreWorld;
  px = double(pane.x) + 0.5 * pane.w + dot(d, plane.right) / mmPerPixel;
  py = double(pane.y) + 0.5 * pane.h - dot(d, plane.up) / mmPerPixel;
}

double sliceStepMm(const Volume& volume, const SlicePlane& plane) {
  const Vec3 dv = volume.voxelFromWorld().transformVector(plane.normal);  // voxels per mm along the normal
  const double m = std::max({std::fabs(dv.x), std::fabs(dv.y), std::fabs(dv.z)});
  return m > 0 ? 1.0 / m : 1.0;
}

WindowLevel autoWindowLevel(const Histogram& h) {
  WindowLevel wl;
  if (h.counts.size() < 2 || !(h.hi > h.lo)) {
    wl.window = std::max(1e-6, h.hi - h.lo);
    wl.level = 0.5 * (h.lo + h.hi);
    return wl;
  }
  std::uint64_t total = 0;
  for (std::size_t b = 1; b < h.counts.size(); ++b) total += h.counts[b];
  double lo = h.lo, hi = h.hi;
  if (total > 0) {
    const double q1 = 0.01 * double(total), q99 = 0.99 * double(total);
    std::uint64_t acc = 0;
    bool haveLo = false;
    for (std::size_t b = 1; b < h.counts.size(); ++b) {
      acc += h.counts[b];
      if (!haveLo && double(acc) >= q1) {
        lo = h.lo + double(b) * h.binWidth();
        haveLo = true;
      }
      if (double(acc) >= q99) {
        hi = h.lo + double(b + 1) * h.binWidth();
        break;
      }
    }
  }
  if (!(hi > lo)) hi = lo + h.binWidth();
  wl.window = hi - lo;
  wl.level = 0.5 * (lo + hi);
  return wl;
}

float LensFootprint::weightAt(const Vec3& world) const {
  if (!enabled) return 0.f;
  const Vec3f shown = Vec3f(worldFromModel.transformPoint(world));
  float w = 0.f;
  for (int i = 0; i < lenses.count; ++i) w = std::max(w, render::lensWeightAtPoint(lenses.lenses[i], camera, shown));
  return w;
}

int overlayBand(const TransferFunction& tf, float v) {
  int best = -1;
  float bestW = 0.f;
  for (std::size_t j = 0; j < tf.bands.size(); ++j) {
    const float w = trapezoidWeight(tf.bands[j].shape, v);
    if (w > bestW) {
      bestW = w;
      best = int(j);
    }
  }
  return best;
}

namespace {

// v in [0, 1] (grey and overlay colours are); the +0.5 rounds without a libm call per channel.
std::uint8_t toByte(double v) { return std::uint8_t(std::clamp(int(v * 255.0 + 0.5), 0, 255)); }

// The slice's texels in voxel space: texel (i, j) sits at p0 + di * i + dj * j (an affine map,
// so no matrix product per texel). Typed access: one dispatch per slice, not per voxel.
// The voxel axis a step runs along when it is exactly one voxel along one axis (+1 or -1), else -1.
int unitAxis(const Vec3& d, int& sign) {
  for (int a = 0; a < 3; ++a) {
    const Vec3 e{a == 0 ? 1.0 : 0.0, a == 1 ? 1.0 : 0.0, a == 2 ? 1.0 : 0.0};
    for (int sg : {1, -1})
      if (length(d - e * double(sg)) < 1e-9) {
        sign = sg;
        return a;
      }
  }
  return -1;
}

// The common case of sampleSlice: a volume on the world's axes with the slice's texel its voxel
// (an axis-aligned scan at its smallest spacing, isotropic in the plane). Texel centres then sit on
// voxel centres in the plane, so the trilinear sample is the linear one between the two voxel
// planes around the cursor's depth: 2 loads a texel instead of 8. Returns false when the
// slice is not such a one (sampleSlice does it).
template <class T>
bool sampleVoxelPlane(const Volume& vol, Vec3 p0, Vec3 di, Vec3 dj, int w, int h, std::vector<float>& grey,
                      std::vector<float>& nearest, std::vector<std::uint8_t>& inside) {
  int si = 0, sj = 0;
  const int ai = unitAxis(di, si), aj = unitAxis(dj, sj);
  if (ai < 0 || aj < 0 || ai == aj) return false;
  const int an = 3 - ai - aj;
  if (std::fabs(p0[ai] - std::round(p0[ai])) > 1e-6 || std::fabs(p0[aj] - std::round(p0[aj])) > 1e-6) return false;
  const std::int64_t n[3] = {vol.dims().x, vol.dims().y, vol.dims().z};
  const std::int64_t stride[3] = {1, n[0], n[0] * n[1]};
  const double c = p0[an];
  const bool depthInside = c >= -0.5 && c <= double(n[an]) - 0.5;
  const double cz = std::clamp(c, 0.0, double(n[an] - 1));
  const std::int64_t z0 = std::int64_t(cz), z1 = std::min(z0 + 1, n[an] - 1), zr = std::clamp<std::int64_t>(std::int64_t(std::floor(c + 0.5)), 0, n[an] - 1);
  const double fz = cz - double(z0);
  const T* d = static_cast<const T*>(vol.data());
  const double slope = vol.slope(), icpt = vol.intercept();
  const std::int64_t i0 = std::int64_t(std::llround(p0[ai])), j0 = std::int64_t(std::llround(p0[aj]));
  for (int j = 0; j < h; ++j) {
    const std::int64_t vj = j0 + std::int64_t(sj) * j;
    for (int i = 0; i < w; ++i) {
      const std::size_t t = std::size_t(j) * std::size_t(w) + std::size_t(i);
      const std::int64_t vi = i0 + std::int64_t(si) * i;
      if (!depthInside || vi < 0 || vj < 0 || vi >= n[ai] || vj >= n[aj]) {
        inside[t] = 0;
        continue;
      }
      inside[t] = 1;
      const std::int64_t base = vi * stride[ai] + vj * stride[aj];
      const double a = double(d[base + z0 * stride[an]]), b = double(d[base + z1 * stride[an]]);
      grey[t] = float(slope * (a + (b - a) * fz) + icpt);
      nearest[t] = float(slope * double(d[base + zr * stride[an]]) + icpt);
    }
  }
  return true;
}

template <class T>
void sampleSlice(const Volume& vol, Vec3 p0, Vec3 di, Vec3 dj, int w, int h, std::vector<float>& grey,
                 std::vector<float>& nearest, std::vector<std::uint8_t>& inside) {
  const T* d = static_cast<const T*>(vol.data());
  const std::int64_t nx = vol.dims().x, ny = vol.dims().y, nz = vol.dims().z;
  const double slope = vol.slope(), icpt = vol.intercept();
  const double hx = double(nx) - 0.5, hy = double(ny) - 0.5, hz = double(nz) - 0.5;
  auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k) { return double(d[(k * ny + j) * nx + i]); };
  for (int j = 0; j < h; ++j) {
    Vec3 p = p0 + dj * double(j);
    for (int i = 0; i < w; ++i, p = p + di) {
      const std::size_t t = std::size_t(j) * std::size_t(w) + std::size_t(i);
      if (!(p.x >= -0.5 && p.y >= -0.5 && p.z >= -0.5 && p.x <= hx && p.y <= hy && p.z <= hz)) {
        inside[t] = 0;
        continue;
      }
      inside[t] = 1;
      const double x = std::clamp(p.x, 0.0, double(nx - 1)), y = std::clamp(p.y, 0.0, double(ny - 1)),
                   z = std::clamp(p.z, 0.0, double(nz - 1));
      const std::int64_t x0 = std::int64_t(x), y0 = std::int64_t(y), z0 = std::int64_t(z);
      const std::int64_t x1 = std::min(x0 + 1, nx - 1), y1 = std::min(y0 + 1, ny - 1), z1 = std::min(z0 + 1, nz - 1);
      const double fx = x - double(x0), fy = y - double(y0), fz = z - double(z0);
      const double c00 = at(x0, y0, z0) + (at(x1, y0, z0) - at(x0, y0, z0)) * fx;
      const double c10 = at(x0, y1, z0) + (at(x1, y1, z0) - at(x0, y1, z0)) * fx;
      const double c01 = at(x0, y0, z1) + (at(x1, y0, z1) - at(x0, y0, z1)) * fx;
      const double c11 = at(x0, y1, z1) + (at(x1, y1, z1) - at(x0, y1, z1)) * fx;
      const double c0 = c00 + (c10 - c00) * fy, c1 = c01 + (c11 - c01) * fy;
      grey[t] = float(slope * (c0 + (c1 - c0) * fz) + icpt);
      // Nearest voxel: floor(x + 0.5) is llround for x >= -0.5, without the libm call per texel.
      const std::int64_t ri = std::clamp<std::int64_t>(std::int64_t(std::floor(p.x + 0.5)), 0, nx - 1);
      const std::int64_t rj = std::clamp<std::int64_t>(std::int64_t(std::floor(p.y + 0.5)), 0, ny - 1);
      const std::int64_t rk = std::clamp<std::int64_t>(std::int64_t(std::floor(p.z + 0.5)), 0, nz - 1);
      nearest[t] = float(slope * at(ri, rj, rk) + icpt);
    }
  }
}

// Which texels lie in a lens's region. Each lens's region (the cone through its window, cut by
// its depth slab) is convex, and so is its cut with the slice's plane: when the four corner
// texels of a block are inside, every texel between them is. So the lens test runs on a grid of
// block corners kBlock texels apart and texel by texel only in blocks the region's edge
// crosses (a region thinner than a block between its corners is missed: a few mm, smaller
// than any lens).
std::vector<std::uint8_t> footprintMask(const LensFootprint& fp, const SliceImage& s, int w, int h) {
  constexpr int kBlock = 4;
  std::vector<std::uint8_t> mask(std::size_t(w) * std::size_t(h), 0);
  auto inside = [&](int i, int j) {
    const Vec3 world = s.originWorld + s.plane.right * ((i + 0.5) * s.texelMm) - s.plane.up * ((j + 0.5) * s.texelMm);
    return fp.weightAt(world) > 0.f;
  };
  // Grid point k sits on texel min(k * kBlock, size - 1); block k spans grid points k and k + 1.
  const int gw = (w - 1 + kBlock - 1) / kBlock + 1, gh = (h - 1 + kBlock - 1) / kBlock + 1;
  auto gx = [&](int k) { return std::min(k * kBlock, w - 1); };
  auto gy = [&](int k) { return std::min(k * kBlock, h - 1); };
  std::vector<std::uint8_t> grid(std::size_t(gw) * std::size_t(gh));
  for (int kj = 0; kj < gh; ++kj)
    for (int ki = 0; ki < gw; ++ki) grid[std::size_t(kj) * gw + ki] = inside(gx(ki), gy(kj)) ? 1 : 0;
  auto at = [&](int ki, int kj) { return grid[std::size_t(kj) * gw + ki]; };
  for (int kj = 0; kj + 1 < std::max(2, gh); ++kj)
    for (int ki = 0; ki + 1 < std::max(2, gw); ++ki) {
      const int ki1 = std::min(ki + 1, gw - 1), kj1 = std::min(kj + 1, gh - 1);
      const int i0 = gx(ki), i1 = gx(ki1), j0 = gy(kj), j1 = gy(kj1);
      const std::uint8_t a = at(ki, kj);
      if (a == at(ki1, kj) && a == at(ki, kj1) && a == at(ki1, kj1)) {
        if (a)
          for (int j = j0; j <= j1; ++j) std::fill_n(mask.begin() + std::ptrdiff_t(std::size_t(j) * w + i0), i1 - i0 + 1, 1);
        continue;
      }
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) mask[std::size_t(j) * w + i] = inside(i, j) ? 1 : 0;
    }
  return mask;
}

}  // namespace

SliceImage renderSlice(const Volume& volume, const SlicePlane& plane, const Box& bounds, const Vec3& cursor,
                       const SliceLook& look) {
  SliceImage s;
  s.plane = plane;
  const Vec3 sp = volume.spacing();
  s.texelMm = std::max(1e-3, std::min({sp.x, sp.y, sp.z}));
  double u0, u1, v0, v1;
  extentAlong(bounds, plane.right, u0, u1);
  extentAlong(bounds, plane.up, v0, v1);
  // Texel counts (clamped: a slice of a 1024^3 volume at its own spacing is 1024^2 texels).
  const int w = std::clamp(int(std::ceil((u1 - u0) / s.texelMm)), 1, 4096);
  const int h = std::clamp(int(std::ceil((v1 - v0) / s.texelMm)), 1, 4096);
  s.originWorld = plane.right * u0 + plane.up * v1 + plane.normal * dot(cursor, plane.normal);
  // The axes' signs: `right` may point to -x; u0 is then the most negative coordinate along it.
  s.rgba = Image(w, h);
  const Mat4 voxelFromWorld = volume.voxelFromWorld();
  // Texel (0, 0)'s centre and the steps to the next texel right and down, in voxel space.
  const Vec3 w0 = s.originWorld + plane.right * (0.5 * s.texelMm) - plane.up * (0.5 * s.texelMm);
  const Vec3 p0 = voxelFromWorld.transformPoint(w0);
  const Vec3 di = voxelFromWorld.transformVector(plane.right * s.texelMm);
  const Vec3 dj = voxelFromWorld.transformVector(-plane.up * s.texelMm);
  const std::size_t n = std::size_t(w) * std::size_t(h);
  std::vector<float> grey(n, 0.f), nearest(n, 0.f);
  std::vector<std::uint8_t> inside(n, 0);
  dispatchVoxelType(volume.type(), [&](auto tag) {
    using T = decltype(tag);
    if (!sampleVoxelPlane<T>(volume, p0, di, dj, w, h, grey, nearest, inside))
      sampleSlice<T>(volume, p0, di, dj, w, h, grey, nearest, inside);
  });
  const double lo = look.wl.level - 0.5 * look.wl.window, inv = 1.0 / std::max(1e-9, look.wl.window);
  const bool overlay = look.tf && look.overlayOpacity > 0.f && !look.tf->bands.empty();
  // The overlay's band per value from a table over the value range (kBins steps: one per value
  // of a 12-bit layered volume or a CT in HU), instead of every band's trapezoid per texel.
  constexpr int kBins = 4096;
  std::vector<std::int8_t> bandOf;
  const double vlo = look.valueLo, vspan = look.valueHi - look.valueLo;
  if (overlay && vspan > 0) {
    bandOf.resize(kBins + 1);
    for (int b = 0; b <= kBins; ++b) bandOf[std::size_t(b)] = std::int8_t(overlayBand(*look.tf, float(vlo + vspan * b / kBins)));
  }
  auto bandAt = [&](float v) {
    if (bandOf.empty()) return overlayBand(*look.tf, v);
    const double f = (double(v) - vlo) / vspan * kBins;
    if (!(f >= -0.5) || f > kBins + 0.5) return overlayBand(*look.tf, v);
    return int(bandOf[std::size_t(std::lround(std::clamp(f, 0.0, double(kBins))))]);
  };
  std::vector<std::uint8_t> inLens;
  if (look.footprint.enabled) inLens = footprintMask(look.footprint, s, w, h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const std::size_t t = std::size_t(j) * std::size_t(w) + std::size_t(i);
      Rgba8& px = s.rgba.at(i, j);
      if (!inside[t]) {
        px = Rgba8{0, 0, 0, 0};
        continue;
      }
      const double g = std::clamp((double(grey[t]) - lo) * inv, 0.0, 1.0);
      double r = g, gr = g, b = g;
      if (overlay) {
        const int band = bandAt(nearest[t]);
        const bool shown = band >= 0 && (!look.bandVisible || std::size_t(band) >= look.bandVisible->size() ||
                                         (*look.bandVisible)[std::size_t(band)] != 0);
        if (shown) {
          const Trapezoid& c = look.tf->bands[std::size_t(band)].shape;
          const double a = look.overlayOpacity;
          r = (1 - a) * r + a * c.r;
          gr = (1 - a) * gr + a * c.g;
          b = (1 - a) * b + a * c.b;
        }
      }
      px = Rgba8{toByte(r), toByte(gr), toByte(b), 255};
    }
  // The footprint's outline: lens texels with a neighbour outside the lens.
  if (!inLens.empty())
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        if (!inLens[std::size_t(j) * w + i]) continue;
        auto out = [&](int a, int b) { return a < 0 || b < 0 || a >= w || b >= h || !inLens[std::size_t(b) * w + a]; };
        if (out(i - 1, j) || out(i + 1, j) || out(i, j - 1) || out(i, j + 1)) s.rgba.at(i, j) = Rgba8{255, 220, 40, 255};
      }
  return s;
}

}  // namespace ll::app
