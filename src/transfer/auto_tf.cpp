#include "transfer/auto_tf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/error.hpp"

namespace ll {

namespace {

struct Peak {
  int bin;
  double prominence;
};

// Local maxima of L with their topographic prominence; beyond the histogram's ends the
// (log) count is 0, so a peak at an edge is measured against 0 on that side.
std::vector<Peak> findPeaks(const std::vector<double>& L) {
  const int n = int(L.size());
  std::vector<Peak> peaks;
  for (int i = 0; i < n; ++i) {
    bool left = i == 0 || L[std::size_t(i)] > L[std::size_t(i - 1)];
    bool right = i == n - 1 || L[std::size_t(i)] >= L[std::size_t(i + 1)];
    if (!left || !right) continue;
    double ml = L[std::size_t(i)], mr = L[std::size_t(i)];
    int j = i;
    while (j > 0 && L[std::size_t(j - 1)] <= L[std::size_t(i)]) ml = std::min(ml, L[std::size_t(--j)]);
    if (j == 0) ml = 0.0;
    j = i;
    while (j < n - 1 && L[std::size_t(j + 1)] <= L[std::size_t(i)]) mr = std::min(mr, L[std::size_t(++j)]);
    if (j == n - 1) mr = 0.0;
    peaks.push_back({i, L[std::size_t(i)] - std::max(ml, mr)});
  }
  return peaks;
}

// Otsu's threshold: the bin index t that best splits counts into [0, t) and [t, n).
int otsu(const std::vector<double>& h) {
  double total = 0, sum = 0;
  for (std::size_t i = 0; i < h.size(); ++i) total += h[i], sum += double(i) * h[i];
  double wb = 0, sb = 0, best = -1;
  int bt = 0;
  for (std::size_t i = 0; i + 1 < h.size(); ++i) {
    wb += h[i];
    sb += double(i) * h[i];
    double wf = total - wb;
    if (wb <= 0 || wf <= 0) continue;
    double mb = sb / wb, mf = (sum - sb) / wf;
    double v = wb * wf * (mb - mf) * (mb - mf);
    if (v > best) best = v, bt = int(i) + 1;
  }
  return bt;
}

int argminBetween(const std::vector<double>& L, int a, int b) {
  int best = a;
  for (int i = a; i <= b; ++i)
    if (L[std::size_t(i)] < L[std::size_t(best)]) best = i;
  return best;
}

Rgbaf palette(double t) {
  // skin -> muscle red -> ivory bone, by rank of the band.
  const Rgbaf stops[3] = {{0.93f, 0.72f, 0.62f, 0}, {0.80f, 0.30f, 0.25f, 0}, {1.0f, 0.96f, 0.88f, 0}};
  t = std::clamp(t, 0.0, 1.0) * 2.0;
  int i = std::min(int(t), 1);
  float f = float(t - i);
  const Rgbaf &a = stops[i], &b = stops[i + 1];
  return Rgbaf{a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f, 0};
}

}  // namespace

TransferFunction autoTransferFunction(const Histogram& hist, const AutoTfOptions& o) {
  const int n = int(hist.counts.size());
  LL_CHECK_LE(8, n);
  const double w = hist.binWidth();
  auto value = [&](double bin) { return float(hist.lo + (bin + 0.5) * w); };  // bin centre

  std::vector<double> h(hist.counts.begin(), hist.counts.end());
  // Smooth with a Gaussian, then take logs: the log makes a small tissue peak next to a huge
  // air/background spike visible, and the smoothing keeps noise from making peaks.
  const int r = std::max(1, int(std::ceil(3 * o.smoothBins)));
  std::vector<double> k(std::size_t(2 * r + 1));
  double ks = 0;
  for (int i = -r; i <= r; ++i) ks += k[std::size_t(i + r)] = std::exp(-0.5 * (i / o.smoothBins) * (i / o.smoothBins));
  std::vector<double> hs(static_cast<std::size_t>(n), 0.0), L(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    double s = 0;
    for (int j = -r; j <= r; ++j) {
      int q = i + j;
      if (q >= 0 && q < n) s += h[std::size_t(q)] * k[std::size_t(j + r)];  // zero beyond the ends
    }
    hs[std::size_t(i)] = s / ks;
    L[std::size_t(i)] = std::log1p(hs[std::size_t(i)]);
  }

  std::vector<int> kept;
  for (const Peak& p : findPeaks(L))
    if (p.prominence >= o.prominence) kept.push_back(p.bin);

  // Background: a peak at the very bottom of the range (air at -1024 HU, zeros around an MRI
  // head). Everything below Otsu's threshold (or the valley after the peak, whichever is higher)
  // gets no band; MRI noise around the head lies below it too.
  int fgStart = 0;
  if (kept.size() >= 2 && kept[0] <= int(o.backgroundEdge * n)) {
    int valley = argminBetween(L, kept[0], kept[1]);
    fgStart = std::max(otsu(h), valley);
    std::vector<int> rest;
    for (int b : kept)
      if (b > fgStart) rest.push_back(b);
    kept = rest;
  }
  double fgMass = 0;
  for (int i = fgStart; i < n; ++i) fgMass += h[std::size_t(i)];

  TransferFunction tf;
  tf.name = "auto";
  tf.mode = TfMode::Overlapping;
  if (kept.empty()) {
    // No peak stands out: one band over the middle half of the foreground.
    double acc = 0, q25 = fgStart, q75 = n - 1;
    bool got25 = false, got75 = false;
    for (int i = fgStart; i < n; ++i) {
      acc += h[std::size_t(i)];
      if (!got25 && acc >= 0.25 * fgMass) q25 = i, got25 = true;
      if (!got75 && acc >= 0.75 * fgMass) q75 = i, got75 = true;
    }
    Rgbaf c = palette(0.5);
    tf.bands.push_back({"tissue", Trapezoid{value(fgStart), value(q25), value(q75), value(n - 1), c.r, c.g, c.b, 0.3f}});
    tf.description = "automatic: one band (no histogram peak stood out)";
    return tf;
  }

  const int m = int(kept.size());
  const std::size_t ms = static_cast<std::size_t>(m);
  std::vector<double> b0(ms, 0.0), b1(ms, 0.0), b2(ms, 0.0), b3(ms, 0.0);
  std::vector<int> valleys;  // between kept[i] and kept[i+1]
  for (int i = 0; i + 1 < m; ++i) valleys.push_back(argminBetween(L, kept[std::size_t(i)], kept[std::size_t(i + 1)]));
  for (int i = 0; i < m; ++i) {
    const int p = kept[std::size_t(i)];
    const double peak = hs[std::size_t(p)];
    const int lb = i == 0 ? fgStart : valleys[std::size_t(i - 1)];
    const int rb = i == m - 1 ? n - 1 : valleys[std::size_t(i)];
    int hl = p, hr = p;
    while (hl > lb && hs[std::size_t(hl - 1)] >= 0.5 * peak) --hl;
    while (hr < rb && hs[std::size_t(hr + 1)] >= 0.5 * peak) ++hr;
    b1[std::size_t(i)] = std::max(double(hl), p - 0.5 * (p - lb));
    b2[std::size_t(i)] = std::min(double(hr), p + 0.5 * (rb - p));
    if (i == 0) {
      int fl = p;
      while (fl > fgStart && hs[std::size_t(fl - 1)] >= o.footFraction * peak) --fl;
      b0[0] = fl;
    }
    if (i == m - 1) {
      // The last peak's right foot ends where the count falls below footFraction of the peak or
      // where the log-histogram stops falling (less than 5 % per bin): there a tail begins (CT
      // bone is a plateau of ~1 % of the soft-tissue peak per bin, a fixed fraction alone would
      // swallow it).
      int fr = hr;
      while (fr < n - 1 && hs[std::size_t(fr + 1)] >= o.footFraction * peak &&
             L[std::size_t(fr)] - L[std::size_t(fr + 1)] >= o.footSlope)
        ++fr;
      b3[std::size_t(i)] = fr;
    }
  }
  // Neighbours cross over [b2_i, b1_{i+1}]: ramp down and ramp up over the same interval.
  for (int i = 0; i + 1 < m; ++i) {
    b3[std::size_t(i)] = b1[std::size_t(i + 1)];
    b0[std::size_t(i + 1)] = b2[std::size_t(i)];
  }

  // Tail above the last peak's foot.
  const int foot = int(b3[std::size_t(m - 1)]);
  double tailMass = 0;
  for (int i = foot + 1; i < n; ++i) tailMass += h[std::size_t(i)];
  const bool tail = fgMass > 0 && tailMass >= o.tailFraction * fgMass && foot < n - 2;
  struct Proto {
    std::string name;
    double b0, b1, b2, b3;
  };
  std::vector<Proto> protos;
  for (int i = 0; i < m; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "peak%d", i + 1);
    protos.push_back({name, b0[std::size_t(i)], b1[std::size_t(i)], b2[std::size_t(i)], b3[std::size_t(i)]});
  }
  if (tail) {
    // Plateau from the tail's 30th percentile to its 99th: a dense tissue is a broad plateau
    // in the histogram (CT bone spans 300..2000 HU), not a peak.
    double acc = 0, q30 = foot + 1, q99 = n - 1;
    bool g30 = false, g99 = false;
    for (int i = foot + 1; i < n; ++i) {
      acc += h[std::size_t(i)];
      if (!g30 && acc >= 0.30 * tailMass) q30 = i, g30 = true;
      if (!g99 && acc >= 0.99 * tailMass) q99 = i, g99 = true;
    }
    protos.push_back({"dense", double(foot), q30, std::max(q30, q99), double(n - 1)});
  }

  const int nb = int(protos.size());
  for (int i = 0; i < nb; ++i) {
    const Proto& p = protos[std::size_t(i)];
    double t = nb == 1 ? 0.5 : double(i) / double(nb - 1);
    float a = nb == 1 ? 0.3f : float(o.minOpacity * std::pow(double(o.maxOpacity / o.minOpacity), t));
    Rgbaf c = palette(t);
    // Bin centres, except that a band reaching the last bin covers the top value too.
    float v3 = p.b3 >= n - 1 ? float(hist.hi) : value(p.b3);
    Trapezoid z{value(p.b0), value(p.b1), value(p.b2), v3, c.r, c.g, c.b, a};
    z.b1 = std::max(z.b1, z.b0);
    z.b2 = std::max(z.b2, z.b1);
    z.b3 = std::max(z.b3, z.b2);
    tf.bands.push_back({p.name, z});
  }
  char d[160];
  std::snprintf(d, sizeof d, "automatic: %d histogram peak(s)%s above %g", m, tail ? " and a dense tail" : "",
                double(value(fgStart) - 0.5 * w));
  tf.description = d;
  return tf;
}

TransferFunction autoTransferFunction(const Volume& volume, const AutoTfOptions& o) {
  ValueRange r = volume.valueRange();
  double lo = r.min, hi = r.max;
  bool integer = volume.slope() == 1.0 && std::floor(volume.intercept()) == volume.intercept() &&
                 volume.type() != VoxelType::Float32;
  Histogram h;
  if (integer && hi - lo + 1 <= o.bins) {
    int bins = std::max(8, int(hi - lo + 1));
    h = volume.histogram(std::size_t(bins), lo - 0.5, lo - 0.5 + bins);  // one bin per value
  } else {
    if (!(hi > lo)) hi = lo + 1;
    h = volume.histogram(std::size_t(o.bins), lo, hi + (hi - lo) * 1e-6);
  }
  TransferFunction tf = autoTransferFunction(h, o);
  if (auto it = volume.meta().find("path"); it != volume.meta().end())
    tf.description += " of " + std::filesystem::path(it->second).filename().string();
  return tf;
}

}  // namespace ll
