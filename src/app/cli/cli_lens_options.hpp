#pragma once
// Lens options, part of the render option set (`layerlens render`, `layerlens bench`): issue 5,
// docs/lens.md. Lens positions and radii are pixels of the output image, everywhere.
//   --lens X,Y,R[,SOFT]   a lens centred at pixel (X, Y), radius R px, soft border px
//                         (repeatable, up to 4; --layer alone puts one lens in the centre)
//   --layer NAME|INDEX    the band each lens shows (repeatable: i-th for the i-th lens, the last
//                         one for the rest)
//   --lens-mode MODE      select|cutaway|xray (repeatable like --layer)
//   --lens-shape SHAPE    circle|rect (a rounded square of half width R)
//   --lens-depth A,B      ROI depth range, mm from the volume centre along the view (- = nearer)
//   --lens-boost F, --lens-xray F, --context-fade F
//   --sampling auto|trilinear|labels   label-aware sampling of layered volumes (auto: on for a
//                         layered input, whose TF is disjoint)
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "lens/lens.hpp"
#include "render/kernel/labeled_sampler.hpp"
#include "scene/sampling.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::cli {

struct LensCliOptions {
  std::vector<std::string> lenses, layers, modes;
  std::string shape = "circle";
  std::string depth;
  float boost = 1.f, xray = 0.15f, fade = 1.f;
  std::string sampling = "auto";
};

void addLensOptions(CLI::App& sub, LensCliOptions& o);

// The lens set for a camera (throws ll::InputError naming the option). focalDepth: view depth
// of the volume centre (--lens-depth is relative to it).
LensSet makeLensSet(const LensCliOptions& o, const TransferFunction& tf, int width, int height, double focalDepth);

// Label intervals for --sampling: scene::labelBandsFor (scene/sampling.hpp).
using scene::labelBandsFor;

}  // namespace ll::cli
