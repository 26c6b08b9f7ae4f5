#include "mri/bands.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "mri/stats.hpp"

namespace ll::mri {

void BandSet::validate() const {
  if (bands.empty()) throw InputError("", "bands", "expected at least one band");
  for (const Band& b : bands)
    if (b.lo < 1 || b.lo > b.hi || b.hi > 4095)
      throw InputError("", "bands", "band " + b.name + " must satisfy 1 <= lo <= hi <= 4095, got [" +
                                        std::to_string(b.lo) + ", " + std::to_string(b.hi) + "]");
  for (std::size_t a = 0; a < bands.size(); ++a)
    for (std::size_t c = a + 1; c < bands.size(); ++c)
      if (!(bands[a].hi < bands[c].lo || bands[c].hi < bands[a].lo))
        throw InputError("", "bands", "bands " + bands[a].name + " and " + bands[c].name + " overlap");
  if (!(lowPercentile >= 0 && lowPercentile < highPercentile && highPercentile <= 100))
    throw InputError("", "bands", "expected 0 <= low percentile < high percentile <= 100");
}

LayeredVolume remapBands(const FloatGrid& img, const MaskGrid& labels, const BandSet& bs) {
  bs.validate();
  LL_CHECK(img.dims == labels.dims);
  LayeredVolume out;
  out.layers = Grid<std::uint16_t>::like(img);
  for (const Band& b : bs.bands) {
    std::vector<float> vals;
    for (std::int64_t n = 0; n < img.size(); ++n)
      if (labels[n] == b.label && std::isfinite(img[n])) vals.push_back(img[n]);
    BandMapping m{b.name, b.label, b.lo, b.hi, 0, 0, std::int64_t(vals.size())};
    if (!vals.empty()) {
      auto p = percentiles(vals, {bs.lowPercentile, bs.highPercentile});
      m.srcLo = p[0];
      m.srcHi = p[1];
    }
    const double span = m.srcHi - m.srcLo;
    for (std::int64_t n = 0; n < img.size(); ++n) {
      if (labels[n] != b.label) continue;
      // A tissue with a single value maps to the band's middle.
      double t = span > 0 ? (double(img[n]) - m.srcLo) / span : 0.5;
      if (!std::isfinite(t)) t = 0.5;
      t = std::clamp(t, 0.0, 1.0);
      out.layers[n] = std::uint16_t(std::lround(double(b.lo) + t * double(b.hi - b.lo)));
    }
    out.mapping.push_back(m);
  }
  return out;
}

std::pair<std::uint16_t, std::uint16_t> parseBandLimits(const std::string& text, const std::string& field) {
  long lo = -1, hi = -1;
  char tail = 0;
  const bool ok = std::sscanf(text.c_str(), "%ld,%ld%c", &lo, &hi, &tail) == 2;
  if (!ok || lo < 1 || hi > 4095 || lo > hi)
    throw InputError("", field, "expected LO,HI with 1 <= LO <= HI <= 4095, got '" + text + "'");
  return {std::uint16_t(lo), std::uint16_t(hi)};
}

Volume layerByLabels(const Volume& intensity, const Volume& labels, const BandSet& bands) {
  std::uint8_t maxLabel = 0;
  for (const Band& b : bands.bands) maxLabel = std::max(maxLabel, b.label);
  const LayeredVolume lv = remapBands(toFloatGrid(intensity), labelsOnGrid(labels, intensity, maxLabel), bands);
  return toVolume(lv.layers, intensity, VoxelType::UInt16);
}

bool looksLayered(const Volume& v, const BandSet& bands) {
  const ValueRange r = v.valueRange();
  if (r.min < 0 || r.max > 4095 || v.type() == VoxelType::Float32) return false;
  std::vector<std::int64_t> perBand(bands.bands.size(), 0);
  std::int64_t outside = 0, nonzero = 0;
  for (std::int64_t i = 0; i < v.voxelCount(); ++i) {
    const double x = v.valueAt(i);
    if (x == 0) continue;
    ++nonzero;
    bool in = false;
    for (std::size_t b = 0; b < bands.bands.size(); ++b)
      if (x >= bands.bands[b].lo && x <= bands.bands[b].hi) {
        ++perBand[b];
        in = true;
        break;
      }
    outside += !in;
  }
  const auto used = std::count_if(perBand.begin(), perBand.end(), [](std::int64_t n) { return n > 0; });
  return nonzero > 0 && outside == 0 && used >= 2;
}

}  // namespace ll::mri
