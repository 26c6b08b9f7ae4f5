#include "mri/brain_extraction.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "mri/morphology.hpp"
#include "mri/parallel.hpp"
#include "mri/stats.hpp"

namespace ll::mri {
namespace {

// Head statistics (Smith 2002, Sect. 2.1): robust range, background threshold, centre of
// gravity, equivalent radius and the median brain-ish intensity.
struct HeadStats {
  double t2 = 0, t98 = 0, t = 0, tm = 0, radius = 0;
  Vec3 cog{};
};

// Top-of-head guard for long necks: only voxels within this distance below the top of the
// head count for the centre and radius (a brain spans ~120 mm; chin to vertex ~230 mm).
constexpr double kHeadWindowMm = 180.0;

HeadStats headStats(const FloatGrid& img, Vec3 sup, std::optional<Vec3> centreMm) {
  HeadStats h;
  std::vector<float> vals;
  vals.reserve(std::size_t(img.size()));
  for (float x : img.v)
    if (std::isfinite(x)) vals.push_back(x);
  auto p = percentiles(vals, {2.0, 98.0});
  h.t2 = p[0];
  h.t98 = p[1];
  h.t = h.t2 + 0.1 * (h.t98 - h.t2);
  const Vec3 sp = img.spacing;
  // Height of each head voxel along "superior"; the top is a high percentile (noise-proof).
  std::vector<float> heights;
  for (std::int64_t k = 0; k < img.nz(); ++k)
    for (std::int64_t j = 0; j < img.ny(); ++j)
      for (std::int64_t i = 0; i < img.nx(); ++i)
        if (img(i, j, k) > h.t)
          heights.push_back(float(dot(Vec3(double(i) * sp.x, double(j) * sp.y, double(k) * sp.z), sup)));
  const double top = heights.empty() ? 0.0 : percentile(heights, 99.9);
  double wsum = 0, count = 0;
  Vec3 acc{};
  for (std::int64_t k = 0; k < img.nz(); ++k)
    for (std::int64_t j = 0; j < img.ny(); ++j)
      for (std::int64_t i = 0; i < img.nx(); ++i) {
        double x = img(i, j, k);
        if (!(x > h.t)) continue;
        Vec3 pm(double(i) * sp.x, double(j) * sp.y, double(k) * sp.z);
        if (dot(pm, sup) < top - kHeadWindowMm) continue;
        double w = std::min(x, h.t98) - h.t2;
        acc = acc + pm * w;
        wsum += w;
        count += 1;
      }
  if (wsum <= 0) throw InputError("", "intensities", "no head voxels above the background threshold");
  h.cog = centreMm ? *centreMm : acc / wsum;
  h.radius = std::cbrt(3.0 * count * img.voxelVolumeMm3() / (4.0 * std::numbers::pi));
  std::vector<float> inner;
  const double r2 = h.radius * h.radius;
  for (std::int64_t k = 0; k < img.nz(); ++k)
    for (std::int64_t j = 0; j < img.ny(); ++j)
      for (std::int64_t i = 0; i < img.nx(); ++i) {
        double x = img(i, j, k);
        Vec3 d = Vec3(double(i) * sp.x, double(j) * sp.y, double(k) * sp.z) - h.cog;
        if (x > h.t2 && x < h.t98 && dot(d, d) < r2) inner.push_back(float(x));
      }
  h.tm = inner.empty() ? 0.5 * (h.t + h.t98) : percentile(inner, 50.0);
  return h;
}

struct SurfaceParams {
  double bt = 0.5, gradient = 0.0;
  double rmin = 3.33, rmax = 10.0;  // mm, Smith 2002
  double stiffness = 1.0;            // > 1 on a retry: radii scaled up early, back to 1 by 3/4 of the run
  bool edge = false;                 // the edge refinement's threshold (see BrainExtractionOptions)
  int iterations = 1000;
};

double meanEdgeLength(const SurfaceMesh& m) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    for (int o : m.neighbours[v])
      if (std::size_t(o) > v) { s += length(m.vertices[v] - m.vertices[std::size_t(o)]); ++n; }
  return n ? s / double(n) : 0.0;
}

void computeNormals(const SurfaceMesh& m, std::vector<Vec3>& normals) {
  normals.assign(m.vertices.size(), Vec3{});
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    Vec3 n{};
    for (int t : m.vertexTriangles[v]) {
      const auto& tri = m.triangles[std::size_t(t)];
      const Vec3 a = m.vertices[std::size_t(tri[0])], b = m.vertices[std::size_t(tri[1])],
                 c = m.vertices[std::size_t(tri[2])];
      n = n + cross(b - a, c - a);
    }
    normals[v] = normalize(n);
  }
}

// The share of "brain extraction" progress of surface run k (0-based) when `expected` runs are
// typical (one, plus the re-centring runs): equal parts of the first 90 %; runs beyond those
// (stiffer retries, the fallback threshold, refinement) halve what is left, so the percent
// keeps moving and never goes back.
std::pair<double, double> runSpan(int k, int expected) {
  auto at = [expected](int i) { return i <= expected ? 0.9 * double(i) / double(expected) : 1.0 - 0.1 * std::pow(0.5, i - expected); };
  return {at(k), at(k + 1)};
}

void deform(const FloatGrid& img, const HeadStats& h, Vec3 sup, const SurfaceParams& sp, SurfaceMesh& mesh,
            int threads, const Sinks& sinks, std::pair<double, double> span) {
  const double d1 = 20.0, d2 = d1 / 2.0, step = std::min(1.0, std::min({img.spacing.x, img.spacing.y, img.spacing.z}));
  const int n1 = int(d1 / step), n2 = int(d2 / step);
  std::vector<Vec3> normals, next(mesh.vertices.size());
  const auto nv = std::int64_t(mesh.vertices.size());
  for (int it = 0; it < sp.iterations; ++it) {
    // Smith 2002 retry: a much smoother surface in the early iterations (where folds form),
    // relaxing to the normal smoothness so the final surface still follows the brain.
    const double relax = std::max(0.0, 1.0 - double(it) / (0.75 * double(sp.iterations)));
    const double scale = 1.0 + (sp.stiffness - 1.0) * relax;
    const double rmin = sp.rmin * scale, rmax = sp.rmax * scale;
    const double E = 6.0 / (1.0 / rmin - 1.0 / rmax);
    const double F = 0.5 * (1.0 / rmin + 1.0 / rmax);
    computeNormals(mesh, normals);
    const double l = meanEdgeLength(mesh);
    parallelFor(nv, threads, [&](std::int64_t b, std::int64_t e) {
      for (std::int64_t v = b; v < e; ++v) {
        const Vec3 p = mesh.vertices[std::size_t(v)], n = normals[std::size_t(v)];
        Vec3 mean{};
        const auto& nb = mesh.neighbours[std::size_t(v)];
        for (int o : nb) mean = mean + mesh.vertices[std::size_t(o)];
        mean = mean / double(nb.size());
        const Vec3 s = mean - p;
        const double sn = dot(s, n);
        const Vec3 snv = n * sn, st = s - snv;
        const double rinv = 2.0 * std::fabs(sn) / (l * l);
        const double f2 = 0.5 * (1.0 + std::tanh(E * (rinv - F)));
        // Intensity term: profile inward along the normal.
        double imin = h.tm, imax = h.t;
        for (int q = 0; q <= n1; ++q) {
          double x = sampleMm(img, p - n * (double(q) * step));
          imin = std::min(imin, x);
          if (q <= n2) imax = std::max(imax, x);
        }
        imin = std::max(h.t2, imin);
        imax = std::min(h.tm, imax);
        double bt = sp.bt;
        if (sp.gradient != 0.0) bt = std::clamp(bt + sp.gradient * dot(p - h.cog, sup) / h.radius, 0.0, 1.0);
        // Paper: the edge lies a fraction bt of the way from t2 up to Imax. Edge threshold: from
        // the background threshold t instead, so bt of the way from "not head" to the local
        // brain intensity. With t2 ~ 0 (air) the paper's edge sits out in the CSF, which on a T1
        // is far brighter than air; tm still caps Imax, so the edge stays below grey matter
        // even under a strong bias field (a cap at t98 instead stalled the surface inside the
        // dark side's GM on the biased phantom).
        const double dark = sp.edge ? h.t : h.t2;
        const double tl = (imax - dark) * bt + dark;
        const double denom = imax - h.t2;
        const double f3 = denom > 0 ? 2.0 * (imin - tl) / denom : 0.0;
        next[std::size_t(v)] = p + st * 0.5 + snv * f2 + n * (0.05 * f3 * l);
      }
    });
    mesh.vertices.swap(next);
    if (it % 50 == 0)
      sinks.report("brain extraction", span.first + (span.second - span.first) * double(it) / double(sp.iterations));
  }
}

// Removes the dark pockets a smooth surface bridges over: mask voxels below `t` that are
// reachable from outside the mask through other such voxels, at most maxDepthMm deep. With the
// background threshold t: air in the sphenoid sinus, bone under the skull base (brain tissue
// on a T1 is never that dark). Then the largest component is kept and its holes filled, so
// dark ventricles stay in.
MaskGrid peelDarkPockets(const MaskGrid& in, const FloatGrid& img, double t, double maxDepthMm) {
  MaskGrid m = in;
  const std::int64_t nx = img.nx(), ny = img.ny(), nz = img.nz();
  const double step = std::min({img.spacing.x, img.spacing.y, img.spacing.z});
  const int maxDepth = std::max(1, int(std::floor(maxDepthMm / step + 1e-9)));
  std::vector<std::int64_t> front, next;
  auto dark = [&](std::int64_t n) { return m[n] && img[n] < t; };
  const std::int64_t off[6] = {1, -1, nx, -nx, nx * ny, -nx * ny};
  auto neighbourOk = [&](std::int64_t i, std::int64_t j, std::int64_t k, int d) {
    switch (d) {
      case 0: return i + 1 < nx;
      case 1: return i > 0;
      case 2: return j + 1 < ny;
      case 3: return j > 0;
      case 4: return k + 1 < nz;
      default: return k > 0;
    }
  };
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t i = 0; i < nx; ++i) {
        const std::int64_t n = img.index(i, j, k);
        if (!dark(n)) continue;
        for (int d = 0; d < 6; ++d)
          if (!neighbourOk(i, j, k, d) || !in[n + off[d]]) { front.push_back(n); break; }
      }
  // Layer 1 is the seeds; each round removes the next layer, maxDepth layers in all.
  for (std::int64_t n : front) m[n] = 0;
  for (int depth = 1; depth < maxDepth && !front.empty(); ++depth) {
    next.clear();
    for (std::int64_t n : front) {
      const std::int64_t i = n % nx, j = (n / nx) % ny, k = n / (nx * ny);
      for (int d = 0; d < 6; ++d)
        if (neighbourOk(i, j, k, d) && dark(n + off[d])) { m[n + off[d]] = 0; next.push_back(n + off[d]); }
    }
    front.swap(next);
  }
  return fillHoles(largestComponent(m));
}

// One surface run of the method: from the sphere at the head's centre, stiffer retries while
// the surface folds through itself, then BET -R style re-centring. Fills r.surface, r.mask,
// r.centreMm, r.selfIntersecting and counts r.passes.
void runSurface(const FloatGrid& img, HeadStats h, Vec3 sup, const SurfaceParams& sp, const SurfaceMesh& sphere,
                int recentre, int threads, const Sinks& sinks, BrainExtractionResult& r) {
  r.selfIntersecting = true;
  r.mask = MaskGrid{};
  std::int64_t prevVolume = 0;
  for (int pass = 0; pass <= recentre; ++pass) {
    SurfaceMesh mesh;
    bool crossed = true;
    // Stiffer retries only while there is no clean surface yet: a re-centring run gets one
    // try when the run before it was clean.
    const int tries = pass > 0 && !r.selfIntersecting ? 1 : 4;
    for (int stiff = 0; stiff < tries && crossed; ++stiff) {
      mesh = sphere;
      for (auto& v : mesh.vertices) v = h.cog + v * (0.5 * h.radius);
      SurfaceParams p = sp;
      // Retry with a stiffer surface: larger radii of curvature count as "too curved".
      p.stiffness = 1.0 + double(stiff);
      deform(img, h, sup, p, mesh, threads, sinks, runSpan(r.passes, 1 + recentre));
      ++r.passes;
      crossed = selfIntersects(mesh);
      sinks.info("brain extraction: pass " + std::to_string(pass) + " stiffness " + std::to_string(stiff) +
                 (crossed ? ": self-intersecting" : ": ok"));
    }
    MaskGrid mask = voxelise(mesh, img.dims, img.spacing);
    std::int64_t vol = 0;
    for (auto x : mask.v) vol += x;
    // A re-centred run that lost most of the brain is worse than the run before it: keep that.
    sinks.info("brain extraction: volume " + std::to_string(std::lround(double(vol) * img.voxelVolumeMm3() / 1000.0)) + " mL");
    if (pass > 0 && vol < prevVolume / 2) break;
    // ... and so is one that still folds through itself when the run before it did not.
    if (pass > 0 && crossed && !r.selfIntersecting) break;
    prevVolume = vol;
    r.selfIntersecting = crossed;
    r.surface = std::move(mesh);
    r.centreMm = h.cog;
    r.mask = std::move(mask);
    if (pass == recentre || crossed) break;  // re-centring on a folded surface does not help
    // Re-centre on the brain found (BET -R): a head COG pulled down by a neck or shifted by
    // a large face lands the sphere off-centre; the brain's own centre does not move.
    Vec3 acc{};
    double cnt = 0;
    for (std::int64_t k = 0; k < img.nz(); ++k)
      for (std::int64_t j = 0; j < img.ny(); ++j)
        for (std::int64_t i = 0; i < img.nx(); ++i)
          if (r.mask(i, j, k)) {
            acc = acc + Vec3(double(i) * img.spacing.x, double(j) * img.spacing.y, double(k) * img.spacing.z);
            cnt += 1;
          }
    if (cnt == 0) break;
    Vec3 c = acc / cnt;
    double moved = length(c - h.cog);
    h.cog = c;
    h.radius = std::cbrt(3.0 * cnt * img.voxelVolumeMm3() / (4.0 * std::numbers::pi)) * 1.0;
    if (moved < 1.0) break;
  }
}

}  // namespace

Vec3 superiorInGridMm(const Mat4& w) {
  Vec3 s{};
  for (int c = 0; c < 3; ++c) {
    double len = length(w.column(c));
    s[c] = len > 0 ? w.m[2][c] / len : 0.0;
  }
  return normalize(s);
}

BrainExtractionResult extractBrain(const FloatGrid& img, Vec3 sup, const BrainExtractionOptions& o,
                                   const Sinks& sinks) {
  if (!(o.fractionalThreshold > 0 && o.fractionalThreshold < 1))
    throw InputError("", "-f", "fractional intensity threshold must be in (0, 1), got " +
                                   std::to_string(o.fractionalThreshold));
  std::optional<Vec3> centreMm;
  if (o.centreVoxel) {
    const Vec3 c = *o.centreVoxel;
    if (!img.inside(std::int64_t(std::lround(c.x)), std::int64_t(std::lround(c.y)), std::int64_t(std::lround(c.z))))
      throw InputError("", "-c", "centre lies outside the image grid");
    centreMm = mul(c, img.spacing);
  }
  HeadStats h = headStats(img, sup, centreMm);
  BrainExtractionResult r;
  r.t2 = h.t2;
  r.t98 = h.t98;
  r.t = h.t;
  r.tm = h.tm;
  r.radiusMm = h.radius;
  const SurfaceMesh sphere = icosphere(o.subdivisions);
  SurfaceParams sp;
  sp.bt = o.fractionalThreshold;
  sp.gradient = o.verticalGradient;
  sp.iterations = o.iterations;
  const int recentre = o.centreVoxel ? 0 : o.recentrePasses;
  // The edge threshold first (it matches the reference masks best, docs/mri.md). Where that
  // surface folds through itself even when stiffened (seen on an 8-bit scan with bright
  // orbital fat and sinuses), the paper's threshold, which is more forgiving, and the edge
  // refinement from its converged surface.
  sp.edge = o.edgeThreshold;
  runSurface(img, h, sup, sp, sphere, recentre, o.threads, sinks, r);
  if (sp.edge && r.selfIntersecting) {
    sinks.info("brain extraction: the edge-threshold surface folds; using the paper's threshold + refinement");
    sp.edge = false;
    runSurface(img, h, sup, sp, sphere, recentre, o.threads, sinks, r);
    // Edge refinement from the converged surface; a retry with a stiffer start, and dropped
    // if it still folds (the BET surface is kept).
    for (int stiff = 0; stiff < 2 && o.refineIterations > 0 && !r.selfIntersecting && !r.refined; ++stiff) {
      SurfaceMesh mesh = r.surface;
      SurfaceParams p = sp;
      p.edge = true;
      p.iterations = o.refineIterations;
      p.stiffness = 1.0 + 2.0 * double(stiff);
      deform(img, h, sup, p, mesh, o.threads, sinks, runSpan(r.passes, 1 + recentre));
      ++r.passes;
      const bool crossed = selfIntersects(mesh);
      sinks.info(std::string("brain extraction: edge refinement") + (crossed ? ": self-intersecting" : ": ok"));
      if (!crossed) {
        r.surface = std::move(mesh);
        r.mask = voxelise(r.surface, img.dims, img.spacing);
        r.refined = true;
      }
    }
  }
  r.mask = peelDarkPockets(r.mask, img, h.t, 15.0);
  // The surface's own edge threshold (with Imax = tm), applied to the voxels of a thin layer
  // under it: CSF in the sulcal openings and the fissure that the smooth surface bridges.
  if (o.edgeThreshold && o.edgePeelMm > 0)
    r.mask = peelDarkPockets(r.mask, img, h.t + o.fractionalThreshold * (h.tm - h.t), o.edgePeelMm);
  std::int64_t kept = 0;
  for (auto x : r.mask.v) kept += x;
  sinks.info("brain extraction: mask " + std::to_string(std::lround(double(kept) * img.voxelVolumeMm3() / 1000.0)) +
             " mL after removing dark pockets" + (o.edgeThreshold && o.edgePeelMm > 0 ? " and the edge layer" : ""));
  sinks.report("brain extraction", 1.0);
  return r;
}

}  // namespace ll::mri
