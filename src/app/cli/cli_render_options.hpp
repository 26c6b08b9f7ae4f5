#pragma once
// The render option set, shared by `layerlens render` and `layerlens bench` (so what render can
// draw bench can time): the input and its read options, TF, image size, view, quality, lenses,
// sampling, pre-integration, clip planes, the coarse (progressive) mode and the backend.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "app/cli/cli_lens_options.hpp"
#include "core/volume.hpp"
#include "render/common/renderer.hpp"
#include "render/kernel/camera_setup.hpp"
#include "render/kernel/render_params.hpp"
#include "scene/input.hpp"
#include "scene/read_options_cli.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::cli {

struct RenderCliOptions {
  std::string volume;
  scene::ReadCliOptions read;
  LensCliOptions lens;
  std::string tf;  // preset name, file, or "auto"; empty: the input's default (scene::resolveInput)
  std::string size = "512x512";
  std::string view;  // empty: the input's default (anterior)
  double azimuth = 0, elevation = 0;
  double zoom = 0;  // 0: the input's default (scene::kDefaultZoom)
  std::string shading = "on";
  float step = 0.5f;
  float opacityUnit = 0.f;
  bool ortho = false;
  std::string background = "black";
  std::string gradients = "precomputed";
  std::string isa = "auto";  // --isa (alias --simd); auto: LAYERLENS_ISA, else the best the CPU has
  bool noSkip = false, noJitter = false, preintegrated = false, noPackets = false;
  float ert = 0.99f;
  std::string phong;  // "ka,kd,ks,power"
  int downsample = 1;
  bool coarse = false;
  std::string backend = "cpu";         // cpu|cuda|auto (issue 9): cuda/auto fall back to the CPU without a GPU
  std::string cudaVolume = "linear";   // linear (software trilinear, = CPU) | texture (hardware filtering)
  std::vector<std::string> clip;       // --clip NX,NY,NZ[,D], up to render::kMaxClipPlanes
};

// Adds the whole set (input, reading, lens and render options) to `sub`.
void addRenderOptions(CLI::App& sub, RenderCliOptions& o);

// Everything a command needs to draw frames, built from the options (throws ll::InputError).
struct RenderSetup {
  scene::ResolvedInput input;  // the volume, its TF and why, band names, frames
  std::shared_ptr<const Volume> volume;  // = input.volume
  TransferFunction tf;                   // = input.tf
  // The CPU renderer, or the CUDA one when --backend cuda|auto found a GPU; it holds the TF,
  // lens and label state.
  std::unique_ptr<render::Renderer> renderer;
  render::ViewSpec view;
  render::RenderSettings settings;
  double loadMs = 0, setupMs = 0;
};

// Reads the input, sets TF, lenses and sampling. Notes (frames, backend fallback) go to stderr
// unless quiet.
RenderSetup makeRenderSetup(const RenderCliOptions& o, int threads, bool quiet = false);

// One frame of s.renderer with s.settings. FrameStats::ms is the kernel time (CUDA events) on
// the GPU, the wall time of the frame on the CPU.
render::FrameStats renderFrame(RenderSetup& s, const render::Camera& camera, Image& out);
// The same with a model pose (worldFromModel: the gesture/mouse-driven turn and shift of the head).
render::FrameStats renderFrame(RenderSetup& s, const render::Camera& camera, const Mat4& worldFromModel, Image& out);
// The renderer's description ("cpu avx512, 2 threads", "cuda NVIDIA H100 ..."), for logs.
std::string backendLabel(const RenderSetup& s);

}  // namespace ll::cli
