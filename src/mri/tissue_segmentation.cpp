#include "mri/tissue_segmentation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "mri/parallel.hpp"
#include "mri/stats.hpp"

namespace ll::mri {
namespace {

constexpr int kMaxClasses = 8;

void gauss1d(std::vector<double>& a, std::int64_t nx, std::int64_t ny, std::int64_t nz, int axis, double sigma) {
  const int rad = std::max(1, int(std::ceil(3.0 * sigma)));
  std::vector<double> k(static_cast<std::size_t>(2 * rad + 1));
  for (int t = -rad; t <= rad; ++t) k[std::size_t(t + rad)] = std::exp(-0.5 * t * t / (sigma * sigma));
  const std::int64_t len = axis == 0 ? nx : (axis == 1 ? ny : nz);
  const std::int64_t stride = axis == 0 ? 1 : (axis == 1 ? nx : nx * ny);
  std::vector<double> line(static_cast<std::size_t>(len)), out(static_cast<std::size_t>(len));
  for (std::int64_t z = 0; z < nz; ++z)
    for (std::int64_t y = 0; y < ny; ++y)
      for (std::int64_t x = 0; x < nx; ++x) {
        std::int64_t c = axis == 0 ? x : (axis == 1 ? y : z);
        if (c) continue;
        std::int64_t base = (z * ny + y) * nx + x;
        for (std::int64_t q = 0; q < len; ++q) line[std::size_t(q)] = a[std::size_t(base + q * stride)];
        for (std::int64_t q = 0; q < len; ++q) {
          double s = 0;
          for (int t = -rad; t <= rad; ++t) {
            std::int64_t p = q + t;
            if (p >= 0 && p < len) s += k[std::size_t(t + rad)] * line[std::size_t(p)];  // zero padding
          }
          out[std::size_t(q)] = s;
        }
        for (std::int64_t q = 0; q < len; ++q) a[std::size_t(base + q * stride)] = out[std::size_t(q)];
      }
}

}  // namespace

FloatGrid smoothWeighted(const FloatGrid& f, const FloatGrid& w, double fwhmMm) {
  // Coarse grid: blocks of about 4 mm (at least one voxel).
  std::array<std::int64_t, 3> b{}, n{};
  for (int a = 0; a < 3; ++a) {
    b[std::size_t(a)] = std::max<std::int64_t>(1, std::int64_t(std::lround(4.0 / f.spacing[a])));
    n[std::size_t(a)] = (f.dims[a] + b[std::size_t(a)] - 1) / b[std::size_t(a)];
  }
  const std::size_t cn = std::size_t(n[0] * n[1] * n[2]);
  std::vector<double> wf(cn, 0.0), ww(cn, 0.0);
  for (std::int64_t k = 0; k < f.nz(); ++k)
    for (std::int64_t j = 0; j < f.ny(); ++j)
      for (std::int64_t i = 0; i < f.nx(); ++i) {
        const std::int64_t v = f.index(i, j, k);
        if (!(w[v] > 0)) continue;
        std::size_t c = std::size_t(((k / b[2]) * n[1] + j / b[1]) * n[0] + i / b[0]);
        wf[c] += double(w[v]) * double(f[v]);
        ww[c] += double(w[v]);
      }
  const double sigmaMm = fwhmMm / (2.0 * std::sqrt(2.0 * std::log(2.0)));
  for (int a = 0; a < 3; ++a) {
    double s = sigmaMm / (double(b[std::size_t(a)]) * f.spacing[a]);
    gauss1d(wf, n[0], n[1], n[2], a, s);
    gauss1d(ww, n[0], n[1], n[2], a, s);
  }
  double wmax = 0;
  for (double x : ww) wmax = std::max(wmax, x);
  std::vector<float> coarse(cn, 0.f);
  for (std::size_t c = 0; c < cn; ++c) coarse[c] = ww[c] > 1e-6 * wmax ? float(wf[c] / ww[c]) : 0.f;
  // Trilinear interpolation back; coarse sample c sits at the centre of its block.
  FloatGrid cg(Dims{n[0], n[1], n[2]}, Vec3(double(b[0]) * f.spacing.x, double(b[1]) * f.spacing.y,
                                            double(b[2]) * f.spacing.z));
  cg.v = std::move(coarse);
  FloatGrid out = FloatGrid::like(f);
  for (std::int64_t k = 0; k < f.nz(); ++k)
    for (std::int64_t j = 0; j < f.ny(); ++j)
      for (std::int64_t i = 0; i < f.nx(); ++i) {
        Vec3 p((double(i) - 0.5 * double(b[0] - 1)) * f.spacing.x, (double(j) - 0.5 * double(b[1] - 1)) * f.spacing.y,
               (double(k) - 0.5 * double(b[2] - 1)) * f.spacing.z);
        out(i, j, k) = sampleMm(cg, p);
      }
  return out;
}

SegmentationResult segmentTissues(const FloatGrid& img, const MaskGrid& mask, const SegmentationOptions& o,
                                  const Sinks& sinks) {
  const int K = o.classes;
  const bool logDom = o.logIntensities, noPi = !o.classPriors;
  if (K < 2 || K > kMaxClasses) throw InputError("", "-n", "number of classes must be 2..8, got " + std::to_string(K));
  LL_CHECK(img.dims == mask.dims);
  // Compact list of the voxels to classify.
  std::vector<std::int64_t> vox;
  std::vector<std::int32_t> compact(std::size_t(img.size()), -1);
  for (std::int64_t n = 0; n < img.size(); ++n)
    if (mask[n] && std::isfinite(img[n])) {
      compact[std::size_t(n)] = std::int32_t(vox.size());
      vox.push_back(n);
    }
  const auto N = std::int64_t(vox.size());
  if (N < std::int64_t(K) * 10) throw InputError("", "mask", "too few brain voxels to segment (" + std::to_string(N) + ")");
  std::vector<float> y(static_cast<std::size_t>(N)), yc(static_cast<std::size_t>(N));
  for (std::int64_t c = 0; c < N; ++c) y[std::size_t(c)] = yc[std::size_t(c)] = img[vox[std::size_t(c)]];
  sinks.report("segmentation", 0.0);
  // Feature the class Gaussians live on: log(y + 1) like FAST, or y.
  std::vector<float> lx(static_cast<std::size_t>(N));
  auto refreshFeature = [&] {
    for (std::int64_t c = 0; c < N; ++c)
      lx[std::size_t(c)] = logDom ? float(std::log(std::max(0.f, yc[std::size_t(c)]) + 1.0)) : yc[std::size_t(c)];
  };
  refreshFeature();

  // --- k-means initialisation on the intensities (centres at evenly spaced quantiles).
  std::vector<double> mu(static_cast<std::size_t>(K)), sd(static_cast<std::size_t>(K)), pi(std::size_t(K), 1.0 / K);
  {
    std::vector<float> tmp = y;
    std::vector<double> ps;
    for (int k = 0; k < K; ++k) ps.push_back(100.0 * (double(k) + 0.5) / double(K));
    mu = percentiles(tmp, ps);
    for (int it = 0; it < 30; ++it) {
      std::vector<double> s(std::size_t(K), 0), s2(std::size_t(K), 0), cnt(std::size_t(K), 0);
      for (float x : y) {
        int best = 0;
        for (int k = 1; k < K; ++k)
          if (std::fabs(x - mu[std::size_t(k)]) < std::fabs(x - mu[std::size_t(best)])) best = k;
        s[std::size_t(best)] += x;
        s2[std::size_t(best)] += double(x) * x;
        cnt[std::size_t(best)] += 1;
      }
      for (int k = 0; k < K; ++k) {
        if (cnt[std::size_t(k)] < 1) continue;
        mu[std::size_t(k)] = s[std::size_t(k)] / cnt[std::size_t(k)];
        double var = s2[std::size_t(k)] / cnt[std::size_t(k)] - mu[std::size_t(k)] * mu[std::size_t(k)];
        sd[std::size_t(k)] = std::sqrt(std::max(var, 1e-6));
        pi[std::size_t(k)] = cnt[std::size_t(k)] / double(N);
      }
    }
  }
  const double linRange = std::max(1e-6, mu.back() - mu.front());
  for (auto& s : sd) s = std::max(s, 1e-3 * linRange);
  if (logDom)  // k-means ran on the intensities; carry the classes to log(y + 1) (delta method)
    for (int k = 0; k < K; ++k) {
      sd[std::size_t(k)] /= std::max(mu[std::size_t(k)], 0.0) + 1.0;
      mu[std::size_t(k)] = std::log(std::max(mu[std::size_t(k)], 0.0) + 1.0);
    }
  const double range = std::max(1e-6, mu.back() - mu.front());
  for (auto& s : sd) s = std::max(s, 1e-3 * range);

  // --- 26-neighbourhood with weights 1 / distance in mm (FAST's), or (min spacing) / distance.
  struct Nb { int di, dj, dk; std::int64_t off; float w; };
  std::vector<Nb> nbs;
  const double smin = std::min({img.spacing.x, img.spacing.y, img.spacing.z});
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (!di && !dj && !dk) continue;
        double d = length(Vec3(di * img.spacing.x, dj * img.spacing.y, dk * img.spacing.z));
        nbs.push_back({di, dj, dk, (std::int64_t(dk) * img.ny() + dj) * img.nx() + di, float(o.weightsPerMm ? 1.0 / d : smin / d)});
      }

  std::vector<float> q(static_cast<std::size_t>(N * K)), qn(static_cast<std::size_t>(N * K));
  auto posterior = [&](bool useMrf) {
    parallelFor(N, o.threads, [&](std::int64_t b, std::int64_t e) {
      std::array<double, kMaxClasses> lp{}, u{};
      for (std::int64_t c = b; c < e; ++c) {
        u.fill(0.0);
        if (useMrf) {
          const std::int64_t v = vox[std::size_t(c)];
          const std::int64_t i = v % img.nx(), j = (v / img.nx()) % img.ny(), k = v / (img.nx() * img.ny());
          for (const Nb& nb : nbs) {
            if (!img.inside(i + nb.di, j + nb.dj, k + nb.dk)) continue;
            const std::int32_t m = compact[std::size_t(v + nb.off)];
            if (m < 0) continue;
            for (int t = 0; t < K; ++t) u[std::size_t(t)] += nb.w * (1.0 - q[std::size_t(m) * K + std::size_t(t)]);
          }
        }
        double mx = -1e300;
        const double x = lx[std::size_t(c)];
        for (int t = 0; t < K; ++t) {
          const double z = (x - mu[std::size_t(t)]) / sd[std::size_t(t)];
          lp[std::size_t(t)] = (noPi ? 0.0 : std::log(pi[std::size_t(t)] + 1e-12)) - std::log(sd[std::size_t(t)]) - 0.5 * z * z -
                               o.beta * u[std::size_t(t)];
          mx = std::max(mx, lp[std::size_t(t)]);
        }
        double s = 0;
        for (int t = 0; t < K; ++t) s += (lp[std::size_t(t)] = std::exp(lp[std::size_t(t)] - mx));
        for (int t = 0; t < K; ++t) qn[std::size_t(c) * K + std::size_t(t)] = float(lp[std::size_t(t)] / s);
      }
    });
    q.swap(qn);
  };
  auto mstep = [&](bool linear = false) {
    std::vector<double> s(std::size_t(K), 0), s2(std::size_t(K), 0), w(std::size_t(K), 0);
    for (std::int64_t c = 0; c < N; ++c)
      for (int t = 0; t < K; ++t) {
        const double p = q[std::size_t(c) * K + std::size_t(t)], x = linear ? yc[std::size_t(c)] : lx[std::size_t(c)];
        s[std::size_t(t)] += p * x;
        s2[std::size_t(t)] += p * x * x;
        w[std::size_t(t)] += p;
      }
    for (int t = 0; t < K; ++t) {
      if (w[std::size_t(t)] < 1) continue;
      mu[std::size_t(t)] = s[std::size_t(t)] / w[std::size_t(t)];
      const double rg = linear ? linRange : range;
      sd[std::size_t(t)] = std::sqrt(std::max(s2[std::size_t(t)] / w[std::size_t(t)] - mu[std::size_t(t)] * mu[std::size_t(t)],
                                              1e-6 * rg * rg));
      pi[std::size_t(t)] = w[std::size_t(t)] / double(N);
    }
    if (o.tiedVariance) {
      double num = 0, den = 0;
      for (int t = 0; t < K; ++t) { num += w[std::size_t(t)] * sd[std::size_t(t)] * sd[std::size_t(t)]; den += w[std::size_t(t)]; }
      for (auto& x : sd) x = std::sqrt(num / std::max(den, 1.0));
    }
  };

  SegmentationResult r;
  r.bias = FloatGrid::like(img, 1.f);
  posterior(false);
  for (int it = 0; it < o.iterations; ++it) {
    mstep();
    if (o.biasCorrection && it >= 1) {
      // Bias residual in the log domain from the original intensities (non-cumulative, Wells).
      FloatGrid res = FloatGrid::like(img), wt = FloatGrid::like(img);
      for (std::int64_t c = 0; c < N; ++c) {
        double m = 0, w = 0;
        for (int t = 0; t < K; ++t) {
          const double p = q[std::size_t(c) * K + std::size_t(t)];
          if (logDom) {  // the class sd is already relative (log scale): weight 1 / sigma_log^2
            m += p * std::expm1(mu[std::size_t(t)]);
            w += p / (sd[std::size_t(t)] * sd[std::size_t(t)]);
          } else {
            m += p * mu[std::size_t(t)];
            w += p * mu[std::size_t(t)] * mu[std::size_t(t)] / (sd[std::size_t(t)] * sd[std::size_t(t)]);
          }
        }
        const double x = y[std::size_t(c)];
        if (x > 0 && m > 0) {
          res[vox[std::size_t(c)]] = float(std::log(x / m));
          wt[vox[std::size_t(c)]] = float(w);
        }
      }
      FloatGrid lb = smoothWeighted(res, wt, o.biasFwhmMm);
      // Keep the field's weighted mean at 0 so the class means do not drift.
      double s = 0, sw = 0;
      for (std::int64_t c = 0; c < N; ++c) { s += double(wt[vox[std::size_t(c)]]) * lb[vox[std::size_t(c)]]; sw += wt[vox[std::size_t(c)]]; }
      const float off = sw > 0 ? float(s / sw) : 0.f;
      for (std::int64_t n = 0; n < img.size(); ++n) r.bias[n] = std::exp(lb[n] - off);
      for (std::int64_t c = 0; c < N; ++c) yc[std::size_t(c)] = float(y[std::size_t(c)] / r.bias[vox[std::size_t(c)]]);
      refreshFeature();
      mstep();
    }
    posterior(true);
    r.iterationsRun = it + 1;
    sinks.report("segmentation", double(it + 1) / double(o.iterations + 1));
  }
  mstep(true);  // the mixel model works on the intensities themselves (as FAST's PVE step)

  // --- Labels (hard MRF posterior, or the PVE argmax) and partial-volume fractions (mixel model).
  r.labels = MaskGrid::like(img);
  r.pve.assign(std::size_t(K), FloatGrid::like(img));
  constexpr int kSteps = 10;
  const double piMix = 0.5 / K;  // prior of each two-class mixture relative to a pure class ~ 1/K
  for (std::int64_t c = 0; c < N; ++c) {
    const std::int64_t v = vox[std::size_t(c)];
    int best = 0;
    for (int t = 1; t < K; ++t)
      if (q[std::size_t(c) * K + std::size_t(t)] > q[std::size_t(c) * K + std::size_t(best)]) best = t;
    r.labels[v] = std::uint8_t(best + 1);
    const double x = yc[std::size_t(c)];
    std::array<double, kMaxClasses> f{};
    double z = 0;
    auto g = [](double x0, double m, double s) { const double d = (x0 - m) / s; return std::exp(-0.5 * d * d) / s; };
    for (int t = 0; t < K; ++t) {
      const double l = pi[std::size_t(t)] * g(x, mu[std::size_t(t)], sd[std::size_t(t)]);
      f[std::size_t(t)] += l;
      z += l;
    }
    for (int t = 0; t + 1 < K; ++t)
      for (int m = 1; m < kSteps; ++m) {
        const double a = double(m) / kSteps;
        const double mm = (1 - a) * mu[std::size_t(t)] + a * mu[std::size_t(t) + 1];
        const double ss = std::sqrt((1 - a) * sd[std::size_t(t)] * sd[std::size_t(t)] + a * sd[std::size_t(t) + 1] * sd[std::size_t(t) + 1]);
        const double l = piMix / (kSteps - 1) * g(x, mm, ss);
        f[std::size_t(t)] += l * (1 - a);
        f[std::size_t(t) + 1] += l * a;
        z += l;
      }
    if (!(z > 0)) {  // far outside every class: all to the nearest class
      f.fill(0.0);
      f[std::size_t(x < mu[0] ? 0 : K - 1)] = 1.0;
      z = 1.0;
    }
    for (int t = 0; t < K; ++t) r.pve[std::size_t(t)][v] = float(f[std::size_t(t)] / z);
    if (o.labelsFromPve) {
      int bp = 0;
      for (int t = 1; t < K; ++t)
        if (f[std::size_t(t)] > f[std::size_t(bp)]) bp = t;
      r.labels[v] = std::uint8_t(bp + 1);
    }
  }
  r.corrected = FloatGrid::like(img);
  for (std::int64_t n = 0; n < img.size(); ++n) r.corrected[n] = img[n] / r.bias[n];
  r.mean = mu;
  r.sd = sd;
  r.prior = pi;
  sinks.report("segmentation", 1.0);
  return r;
}

}  // namespace ll::mri
