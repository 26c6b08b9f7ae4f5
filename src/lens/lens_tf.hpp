#pragma once
// Host side of the lens: the transfer functions that apply inside a lens's ROI and outside all
// of them. The renderer bakes them exactly like the context TF (BakedTf, then the step
// correction), so the lens adds no second copy of the trapezoid or combination math: inside a
// lens a sample is classified by the same evaluateTrapezoids() with other band opacities.
#include <string>
#include <vector>

#include "core/names.hpp"
#include "lens/lens.hpp"
#include "transfer/transfer_function.hpp"

namespace ll {

// Per-band opacity factors the lens applies inside its ROI (size = tf.bands.size()).
std::vector<float> lensBandScale(const TransferFunction& tf, const Lens& lens);

// The TF inside the ROI: tf with every band's opacity scaled by lensBandScale() (clamped to 1);
// bands scaled to 0 are removed, so their colours do not bleed into the table where nothing is
// visible. Same mode, units and opacity unit as tf.
TransferFunction lensTransferFunction(const TransferFunction& tf, const Lens& lens);

// The context TF outside every ROI: every opacity times fade (fade == 1: tf itself).
TransferFunction fadedTransferFunction(const TransferFunction& tf, float fade);

// Band index from a name (case-insensitive) or a 0-based index; -1 if neither.
int findBand(const TransferFunction& tf, const std::string& nameOrIndex);

// Value intervals of the bands for label-aware sampling: label j + 1 is band j's support
// [b0, b3]; values in no band are label 0 (background or a gap). For a disjoint TF (the layered
// MRI) the supports are the tissues' bands, so the labels need no label map.
struct LabelIntervals {
  static constexpr int kMax = 8;
  float lo[kMax]{}, hi[kMax]{};
  int count = 0;
};
LabelIntervals labelIntervalsFrom(const TransferFunction& tf);

// LensMode and LensShape (lens.hpp, host-device) spelled for users (--lens-mode, --lens-shape).
inline constexpr NameEntry<LensMode> kLensModeNames[] = {
    {"select", LensMode::Select}, {"cutaway", LensMode::Cutaway}, {"xray", LensMode::XRay}, {"x-ray", LensMode::XRay}};
inline constexpr NameEntry<LensShape> kLensShapeNames[] = {
    {"circle", LensShape::Circle}, {"rect", LensShape::RoundedRect}, {"rounded-rect", LensShape::RoundedRect}};

const char* lensModeName(LensMode m);
bool parseLensMode(const std::string& s, LensMode& out);

}  // namespace ll
