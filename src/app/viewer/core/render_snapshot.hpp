#pragma once
// Everything the render thread needs for one frame, copied by value at a frame boundary: the
// GUI thread edits its own copy and submits a snapshot; the render thread never reads GUI state.
#include <cstdint>
#include <vector>

#include "core/image.hpp"
#include "core/math.hpp"
#include "lens/lens.hpp"
#include "render/kernel/render_params.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::app {

// How the viewer drives the renderer's progressive mode (render::RenderSettings::downsample and
// stepScale): the first pass of a new snapshot at 1/coarseFactor resolution and coarseStepScale
// times the step, then passes at half the divisor (step scale 1) down to the sharpest one.
struct ProgressiveOptions {
  bool enabled = true;
  int coarseFactor = 4;
  float coarseStepScale = 2.f;
  float quality = 1.f;  // resolution scale of the sharpest pass (1, 0.5, 0.25)
  // A view that keeps moving stays coarse: when a snapshot came less than settleMs after the one
  // before it, its refinement waits until settleMs have passed without a newer one (0: refine at
  // once). Refinement passes started between frames of a drag are cancelled anyway; their
  // cores are the GUI thread's.
  float settleMs = 0.f;
};

struct RenderSnapshot {
  std::uint64_t generation = 0;   // increases with every change
  render::Camera camera;          // world frame; width/height: the render view at full quality
  Mat4 worldFromModel = Mat4::identity();  // model pose (rotation about the volume centre, shift)
  TransferFunction tf;
  std::uint64_t tfGeneration = 0;  // increases when tf changes (the renderer re-bakes only then)
  std::vector<std::uint8_t> bandVisible;  // per band; 0 hides the band everywhere
  LensSet lenses;                 // in full-resolution pixels of `camera`, each with its band
  render::RenderSettings settings;
  ProgressiveOptions progressive;
};

}  // namespace ll::app
