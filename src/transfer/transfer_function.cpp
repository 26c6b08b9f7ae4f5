#include "transfer/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "core/error.hpp"
#include "core/volume.hpp"

namespace ll {

std::vector<Trapezoid> TransferFunction::shapes() const {
  std::vector<Trapezoid> s;
  s.reserve(bands.size());
  for (const auto& b : bands) s.push_back(b.shape);
  return s;
}

Rgbaf TransferFunction::evaluate(float value) const {
  std::vector<Trapezoid> s = shapes();
  return evaluateTrapezoids(s.data(), int(s.size()), mode, value);
}

int TransferFunction::bandIndex(const std::string& n) const {
  for (std::size_t i = 0; i < bands.size(); ++i)
    if (bands[i].name == n) return int(i);
  return -1;
}

void TransferFunction::support(float& lo, float& hi) const {
  lo = std::numeric_limits<float>::max();
  hi = std::numeric_limits<float>::lowest();
  for (const auto& b : bands) {
    if (b.shape.opacity <= 0.f) continue;
    lo = std::min(lo, b.shape.b0);
    hi = std::max(hi, b.shape.b3);
  }
  if (lo > hi) lo = hi = 0.f;
}

bool bandsOverlap(const Trapezoid& a, const Trapezoid& b) {
  if (a.opacity <= 0.f || b.opacity <= 0.f) return false;
  const Trapezoid& first = a.b0 <= b.b0 ? a : b;
  const Trapezoid& second = a.b0 <= b.b0 ? b : a;
  if (first.b3 < second.b0) return false;
  if (first.b3 > second.b0) return true;
  // They touch at one value v = first.b3 = second.b0: both are non-zero there only if both
  // flanks are steps (a ramp is 0 at its outer end).
  return first.b2 == first.b3 && second.b0 == second.b1;
}

namespace {

std::string bandField(std::size_t i, const char* key) {
  return "bands[" + std::to_string(i) + "]" + (key && *key ? std::string(".") + key : std::string());
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

void validateTransferFunction(const TransferFunction& tf, const std::string& file) {
  if (!(tf.opacityUnitVoxels > 0.f) || !std::isfinite(tf.opacityUnitVoxels))
    throw InputError(file, "opacityUnitVoxels", "expected a finite number > 0, got " + num(tf.opacityUnitVoxels));
  std::set<std::string> names;
  for (std::size_t i = 0; i < tf.bands.size(); ++i) {
    const Band& band = tf.bands[i];
    const Trapezoid& t = band.shape;
    if (band.name.empty()) throw InputError(file, bandField(i, "name"), "expected a non-empty name");
    if (!names.insert(band.name).second)
      throw InputError(file, bandField(i, "name"), "band names must be unique, '" + band.name + "' repeats");
    const float bs[4] = {t.b0, t.b1, t.b2, t.b3};
    const char* bk[4] = {"b0", "b1", "b2", "b3"};
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(bs[k])) throw InputError(file, bandField(i, bk[k]), "expected a finite number");
    for (int k = 1; k < 4; ++k)
      if (bs[k] < bs[k - 1])
        throw InputError(file, bandField(i, bk[k]),
                         std::string("expected b0 <= b1 <= b2 <= b3, but ") + bk[k] + " = " + num(bs[k]) + " < " +
                             bk[k - 1] + " = " + num(bs[k - 1]));
    if (tf.units == TfUnits::Fraction && (t.b0 < 0.f || t.b3 > 1.f))
      throw InputError(file, bandField(i, t.b0 < 0.f ? "b0" : "b3"), "units \"fraction\": expected values in [0, 1]");
    if (tf.units == TfUnits::Percentile && (t.b0 < 0.f || t.b3 > 100.f))
      throw InputError(file, bandField(i, t.b0 < 0.f ? "b0" : "b3"),
                       "units \"percentile\": expected values in [0, 100]");
    if (!(t.opacity >= 0.f && t.opacity <= 1.f))
      throw InputError(file, bandField(i, "opacity"), "expected a number in [0, 1], got " + num(t.opacity));
    const float c[3] = {t.r, t.g, t.b};
    for (int k = 0; k < 3; ++k)
      if (!(c[k] >= 0.f && c[k] <= 1.f))
        throw InputError(file, bandField(i, "color") + "[" + std::to_string(k) + "]",
                         "expected a number in [0, 1], got " + num(c[k]));
  }
  if (tf.mode == TfMode::Disjoint)
    for (std::size_t i = 0; i < tf.bands.size(); ++i)
      for (std::size_t j = i + 1; j < tf.bands.size(); ++j)
        if (bandsOverlap(tf.bands[i].shape, tf.bands[j].shape))
          throw InputError(file, bandField(j, ""),
                           "mode \"disjoint\": band '" + tf.bands[j].name + "' overlaps band '" + tf.bands[i].name +
                               "' (" + bandField(i, "") + "); disjoint bands must not share a non-zero value");
}

namespace {

// Value below which a fraction q (0..1) of the voxels above the minimum lie.
struct PercentileMap {
  Histogram h;
  std::vector<double> cum;  // cumulative counts, excluding bin 0 voxels at exactly the minimum
  double total = 0;
  PercentileMap(const Volume& v) {
    ValueRange r = v.valueRange();
    double lo = r.min, hi = r.max > r.min ? r.max : r.min + 1.0;
    // One bin per integer for integer-like ranges (fine enough), at most 65536.
    std::size_t bins = std::size_t(std::clamp(std::ceil(hi - lo) + 1.0, 256.0, 65536.0));
    h = v.histogram(bins, lo, hi + (hi - lo) / double(bins));
    cum.resize(h.counts.size() + 1, 0.0);
    for (std::size_t b = 0; b < h.counts.size(); ++b) {
      // The minimum value is background by convention (0 outside the head, -1024 air, padding).
      double c = (b == 0) ? 0.0 : double(h.counts[b]);
      cum[b + 1] = cum[b] + c;
    }
    total = cum.back();
  }
  double at(double q) const {
    if (total <= 0) return h.lo;
    double target = std::clamp(q, 0.0, 1.0) * total;
    auto it = std::lower_bound(cum.begin() + 1, cum.end(), target);
    std::size_t b = std::size_t(it - cum.begin()) - 1;
    b = std::min(b, h.counts.size() - 1);
    double inBin = h.counts[b] > 0 && b > 0 ? (target - cum[b]) / double(h.counts[b]) : 0.0;
    return h.lo + (double(b) + std::clamp(inBin, 0.0, 1.0)) * h.binWidth();
  }
};

}  // namespace

TransferFunction resolveUnits(const TransferFunction& tf, const Volume& volume) {
  if (tf.units == TfUnits::Data) return tf;
  TransferFunction out = tf;
  out.units = TfUnits::Data;
  if (tf.units == TfUnits::Fraction) {
    ValueRange r = volume.valueRange();
    auto map = [&](float f) { return float(r.min + double(f) * (r.max - r.min)); };
    for (auto& b : out.bands) {
      b.shape.b0 = map(b.shape.b0);
      b.shape.b1 = map(b.shape.b1);
      b.shape.b2 = map(b.shape.b2);
      b.shape.b3 = map(b.shape.b3);
    }
  } else {
    PercentileMap pm(volume);
    for (auto& b : out.bands) {
      float v[4] = {b.shape.b0, b.shape.b1, b.shape.b2, b.shape.b3};
      for (float& x : v) x = float(pm.at(double(x) / 100.0));
      for (int k = 1; k < 4; ++k) v[k] = std::max(v[k], v[k - 1]);  // keep the order after rounding
      b.shape.b0 = v[0];
      b.shape.b1 = v[1];
      b.shape.b2 = v[2];
      b.shape.b3 = v[3];
    }
  }
  return out;
}

}  // namespace ll
