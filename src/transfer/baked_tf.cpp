#include "transfer/baked_tf.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace ll {

int BakedTf::autoSize(float lo, float hi) {
  return int(std::clamp(std::ceil(double(hi) - double(lo)) + 1.0, 256.0, 4096.0));
}

int BakedTf::autoSize(const TransferFunction& tf, float lo, float hi) {
  int n = autoSize(lo, hi);
  // Linear interpolation of smoothstep over a ramp of width w with entry spacing h errs by at
  // most max|g''| h^2 / 8 = 6 h^2 / (8 w^2), times the band's opacity; keep it under 5e-4.
  double h = (double(hi) - double(lo)) / double(n - 1);
  for (const auto& b : tf.bands) {
    const Trapezoid& t = b.shape;
    if (t.opacity <= 0.f || t.ramp != RampShape::Smooth) continue;
    for (double w : {double(t.b1) - double(t.b0), double(t.b3) - double(t.b2)})
      if (w > 0) h = std::min(h, w * std::sqrt(8.0 * 5e-4 / (6.0 * double(t.opacity))));
  }
  double want = std::ceil((double(hi) - double(lo)) / h) + 1.0;
  return int(std::clamp(want, double(n), 16384.0));
}

BakedTf::BakedTf(const TransferFunction& tf, float lo, float hi, const BakeOptions& o) : tf_(tf), lo_(lo), hi_(hi) {
  LL_CHECK(tf.units == TfUnits::Data);
  if (!(hi_ > lo_)) hi_ = lo_ + 1.f;
  size_ = o.size > 0 ? o.size : autoSize(tf, lo_, hi_);
  LL_CHECK_LE(2, size_);
  std::vector<Trapezoid> shapes = tf.shapes();
  const int k = int(shapes.size());
  entries_.resize(std::size_t(size_));
  if (o.perBand) bandEntries_.resize(std::size_t(size_) * std::size_t(k));
  for (int i = 0; i < size_; ++i) {
    float v = lo_ + (hi_ - lo_) * float(i) / float(size_ - 1);
    entries_[std::size_t(i)] = evaluateTrapezoids(shapes.data(), k, tf.mode, v);
    if (o.perBand)
      for (int j = 0; j < k; ++j) {
        const Trapezoid& t = shapes[std::size_t(j)];
        float a = trapezoidWeight(t, v) * t.opacity;
        bandEntries_[std::size_t(j) * std::size_t(size_) + std::size_t(i)] = Rgbaf{t.r, t.g, t.b, std::min(a, 1.f)};
      }
  }
  if (o.preintegrated) {
    LL_CHECK_LE(2, o.preintSize);
    bakePreintegrated(o.preintSize);
  }
}

namespace {

// Cumulative integrals over value of the extinction tau(v) = -ln(1 - alpha(v)) (per opacity
// unit of length) and of colour * tau, on a fine regular grid. With them the optical depth of a
// segment whose value runs linearly from u0 to u1 is exact up to the grid's trapezoid rule,
// however thin a band is compared to |u1 - u0| -- the point of pre-integration.
struct Cumulative {
  float lo = 0, hi = 1;
  int n = 0;
  std::vector<double> T, R, G, B;  // integrals from lo
  std::vector<float> tau;
  std::vector<Rgbaf> col;

  template <class Eval>
  Cumulative(float lo_, float hi_, int n_, Eval eval) : lo(lo_), hi(hi_), n(n_) {
    T.assign(std::size_t(n), 0.0);
    R = G = B = T;
    tau.resize(std::size_t(n));
    col.resize(std::size_t(n));
    // 1 - 1e-6 caps tau at ~13.8 per unit: an opacity of 1 stays "1 to 6 digits" after
    // any segment of at least one unit, without infinities.
    for (int i = 0; i < n; ++i) {
      Rgbaf e = eval(lo + (hi - lo) * float(i) / float(n - 1));
      float a = std::min(e.a, 1.f - 1e-6f);
      tau[std::size_t(i)] = float(-std::log1p(-double(a)));
      col[std::size_t(i)] = e;
    }
    const double dv = double(hi - lo) / double(n - 1);
    for (int i = 1; i < n; ++i) {
      const std::size_t a = std::size_t(i - 1), b = std::size_t(i);
      T[b] = T[a] + 0.5 * dv * (double(tau[a]) + double(tau[b]));
      R[b] = R[a] + 0.5 * dv * (double(tau[a]) * col[a].r + double(tau[b]) * col[b].r);
      G[b] = G[a] + 0.5 * dv * (double(tau[a]) * col[a].g + double(tau[b]) * col[b].g);
      B[b] = B[a] + 0.5 * dv * (double(tau[a]) * col[a].b + double(tau[b]) * col[b].b);
    }
  }
  // Linear interpolation of a cumulative array at value v.
  double at(const std::vector<double>& c, double v) const {
    double t = (v - lo) / double(hi - lo) * double(n - 1);
    t = std::clamp(t, 0.0, double(n - 1));
    int i = std::min(int(t), n - 2);
    double f = t - i;
    return c[std::size_t(i)] + (c[std::size_t(i + 1)] - c[std::size_t(i)]) * f;
  }
  float tauAt(double v, Rgbaf& c) const {
    double t = std::clamp((v - lo) / double(hi - lo) * double(n - 1), 0.0, double(n - 1));
    int i = std::min(int(t), n - 2);
    float f = float(t - i);
    const Rgbaf& a = col[std::size_t(i)];
    const Rgbaf& b = col[std::size_t(i + 1)];
    c = Rgbaf{a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f, 0.f};
    return tau[std::size_t(i)] + (tau[std::size_t(i + 1)] - tau[std::size_t(i)]) * f;
  }

  // One unit-length segment from value sf to sb, split into m sub-segments; each sub-segment's
  // optical depth and tau-weighted colour come from the cumulative integrals, and the
  // sub-segments are composited front to back (this keeps the self-attenuation in the segment).
  Rgbaf segment(double sf, double sb, int m) const {
    double C[3] = {0, 0, 0}, A = 0;
    for (int k = 0; k < m; ++k) {
      double u0 = sf + (sb - sf) * double(k) / m, u1 = sf + (sb - sf) * double(k + 1) / m;
      double depth, cr, cg, cb;
      double dT = at(T, u1) - at(T, u0);
      if (std::fabs(u1 - u0) * double(n - 1) < 1e-3 * double(hi - lo)) {
        Rgbaf c;
        double tu = tauAt(0.5 * (u0 + u1), c);
        depth = tu / m;
        cr = c.r, cg = c.g, cb = c.b;
      } else {
        depth = dT / (u1 - u0) / m;
        if (std::fabs(dT) > 1e-12) {
          cr = (at(R, u1) - at(R, u0)) / dT;
          cg = (at(G, u1) - at(G, u0)) / dT;
          cb = (at(B, u1) - at(B, u0)) / dT;
        } else {
          Rgbaf c;
          tauAt(0.5 * (u0 + u1), c);
          cr = c.r, cg = c.g, cb = c.b;
        }
      }
      double a = -std::expm1(-std::max(depth, 0.0));
      double w = (1.0 - A) * a;
      C[0] += w * cr;
      C[1] += w * cg;
      C[2] += w * cb;
      A += w;
    }
    if (A > 1e-9) return Rgbaf{float(C[0] / A), float(C[1] / A), float(C[2] / A), float(std::min(A, 1.0))};
    Rgbaf c;
    tauAt(0.5 * (sf + sb), c);
    return Rgbaf{c.r, c.g, c.b, 0.f};
  }
};

void fillPreint(const Cumulative& cum, float lo, float hi, int n, Rgbaf* out) {
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double sf = lo + (hi - lo) * double(i) / double(n - 1);
      double sb = lo + (hi - lo) * double(j) / double(n - 1);
      // Enough sub-segments to follow the colour across the value change (32 at most).
      int m = 1 + std::min(31, std::abs(i - j));
      out[std::size_t(i) * std::size_t(n) + std::size_t(j)] = cum.segment(sf, sb, m);
    }
}

}  // namespace

void BakedTf::bakePreintegrated(int n) {
  preintSize_ = n;
  std::vector<Trapezoid> shapes = tf_.shapes();
  const int k = int(shapes.size());
  // Fine grid: 4 samples per entry of the larger table, at least 4096, at most 16384.
  const int fine = std::clamp(4 * std::max(size_, n), 4096, 16384);
  const std::size_t nn = std::size_t(n) * std::size_t(n);
  preint_.resize(nn);
  Cumulative all(lo_, hi_, fine, [&](float v) { return evaluateTrapezoids(shapes.data(), k, tf_.mode, v); });
  fillPreint(all, lo_, hi_, n, preint_.data());
  if (!bandEntries_.empty()) {
    bandPreint_.resize(nn * std::size_t(k));
    for (int j = 0; j < k; ++j) {
      const Trapezoid& t = shapes[std::size_t(j)];
      Cumulative one(lo_, hi_, fine, [&](float v) {
        return Rgbaf{t.r, t.g, t.b, std::min(1.f, trapezoidWeight(t, v) * t.opacity)};
      });
      fillPreint(one, lo_, hi_, n, bandPreint_.data() + std::size_t(j) * nn);
    }
  }
}

TfTableView BakedTf::view() const {
  TfTableView v;
  v.entries = entries_.data();
  v.size = size_;
  v.lo = lo_;
  v.hi = hi_;
  v.opacityUnit = tf_.opacityUnitVoxels;
  v.bandEntries = bandEntries_.empty() ? nullptr : bandEntries_.data();
  v.bandCount = bandEntries_.empty() ? 0 : int(tf_.bands.size());
  v.preint = preint_.empty() ? nullptr : preint_.data();
  v.preintSize = preint_.empty() ? 0 : preintSize_;
  v.bandPreint = bandPreint_.empty() ? nullptr : bandPreint_.data();
  return v;
}

}  // namespace ll
