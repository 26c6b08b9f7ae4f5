#include "lens/lens_tf.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace ll {

std::vector<float> lensBandScale(const TransferFunction& tf, const Lens& lens) {
  const int n = int(tf.bands.size());
  std::vector<float> s(std::size_t(n), 0.f);
  const float boost = lens.boost > 0.f ? lens.boost : 1.f;
  for (int j = 0; j < n; ++j) {
    float v = 0.f;
    switch (lens.mode) {
      case LensMode::Select: v = j == lens.band ? boost : 0.f; break;
      case LensMode::Cutaway: v = j < lens.band ? 0.f : (j == lens.band ? boost : 1.f); break;
      case LensMode::XRay: v = j == lens.band ? boost : std::clamp(lens.xray, 0.f, 1.f); break;
    }
    s[std::size_t(j)] = v;
  }
  return s;
}

TransferFunction lensTransferFunction(const TransferFunction& tf, const Lens& lens) {
  TransferFunction out = tf;
  out.name = tf.name + "+lens";
  out.bands.clear();
  std::vector<float> s = lensBandScale(tf, lens);
  for (std::size_t j = 0; j < tf.bands.size(); ++j) {
    Band b = tf.bands[j];
    b.shape.opacity = std::min(1.f, b.shape.opacity * s[j]);
    if (b.shape.opacity > 0.f) out.bands.push_back(b);
  }
  return out;
}

TransferFunction fadedTransferFunction(const TransferFunction& tf, float fade) {
  TransferFunction out = tf;
  if (fade == 1.f) return out;
  fade = std::clamp(fade, 0.f, 1.f);
  for (auto& b : out.bands) b.shape.opacity *= fade;
  return out;
}

int findBand(const TransferFunction& tf, const std::string& key) {
  auto lower = [](std::string s) {
    for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  const std::string k = lower(key);
  for (std::size_t j = 0; j < tf.bands.size(); ++j)
    if (lower(tf.bands[j].name) == k) return int(j);
  if (!key.empty() && std::all_of(key.begin(), key.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    long i = std::strtol(key.c_str(), nullptr, 10);
    if (i >= 0 && i < long(tf.bands.size())) return int(i);
  }
  return -1;
}

LabelIntervals labelIntervalsFrom(const TransferFunction& tf) {
  LabelIntervals l;
  for (const auto& b : tf.bands) {
    if (l.count >= LabelIntervals::kMax) break;
    l.lo[l.count] = b.shape.b0;
    l.hi[l.count] = b.shape.b3;
    ++l.count;
  }
  return l;
}

const char* lensModeName(LensMode m) { return nameOf(kLensModeNames, m); }

bool parseLensMode(const std::string& s, LensMode& out) { return lookupName(kLensModeNames, s, out); }

}  // namespace ll
