#include "app/cli/cli_render_options.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/error.hpp"
#include "core/names.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "render/cuda/cuda_renderer.hpp"
#include "scene/clip.hpp"
#include "scene/parse.hpp"

namespace ll::cli {

void addRenderOptions(CLI::App& sub, RenderCliOptions& o) {
  sub.add_option("INPUT", o.volume, "Volume file, DICOM folder, `layerlens mri` output folder, or layers.nii.gz")
      ->required();
  scene::addReadOptions(sub, o.read);
  sub.add_option("--tf", o.tf,
                 "Transfer function: preset name (ct-head, mri-t1, mri-layers, ...), file (JSON or the VTK harness "
                 ".txt), or 'auto'; default: the input's (`layerlens info` says which and why)");
  sub.add_option("--size", o.size, "Image size WxH, or N for NxN")->capture_default_str();
  sub.add_option("--view", o.view, choiceList(render::kNamedViewNames) + " (default: anterior)");
  sub.add_option("--azimuth", o.azimuth, "Degrees about the view-up axis (right-hand rule)")->capture_default_str();
  sub.add_option("--elevation", o.elevation, "Degrees up about the camera's right axis")->capture_default_str();
  sub.add_option("--zoom", o.zoom, "Zoom factor, > 1 magnifies (default 1.25: the head fills the image)");
  sub.add_option("--shading", o.shading, "Phong shading on|off")->capture_default_str();
  sub.add_option("--step", o.step, "Sample distance in voxels of the smallest spacing")->capture_default_str();
  sub.add_option("--opacity-unit", o.opacityUnit, "Opacity unit distance in voxels (0: the TF's, default 1)");
  sub.add_flag("--ortho", o.ortho, "Orthographic projection");
  sub.add_option("--background", o.background, "black|white|gray|transparent|R,G,B (0..255)")->capture_default_str();
  sub.add_option("--gradients", o.gradients, choiceList(render::kGradientModeNames))->capture_default_str();
  sub.add_option("--isa,--simd", o.isa,
                 choiceList(render::kSimdLevelNames) +
                     ": instruction set of the CPU renderer; auto: LAYERLENS_ISA if set, else the best the CPU has; "
                     "one the CPU or the build lacks is an error")
      ->capture_default_str();
  sub.add_flag("--no-skip", o.noSkip, "Disable empty-space skipping");
  sub.add_flag("--no-packets", o.noPackets, "AVX2/AVX-512: march one ray at a time instead of in ray packets (for comparisons)");
  sub.add_flag("--no-jitter", o.noJitter, "Disable the per-pixel jittered ray start");
  sub.add_flag("--preintegrated", o.preintegrated,
               "Pre-integrated classification (Engel 2001): keeps thin layers at a large --step (plain TF, CPU backend)");
  sub.add_option("--ert", o.ert, "Early ray termination opacity")->capture_default_str();
  sub.add_option("--phong", o.phong, "Phong coefficients ka,kd,ks,power (default 0.2,0.7,0.3,10)");
  sub.add_option("--downsample", o.downsample, "Render at 1/N resolution and upscale")->check(CLI::PositiveNumber);
  sub.add_flag("--coarse", o.coarse, "Progressive mode's interactive quality (half resolution, double step)");
  sub.add_option("--backend", o.backend, "cpu|cuda|auto (cuda and auto fall back to the CPU, with a message, without a GPU)")
      ->capture_default_str();
  sub.add_option("--cuda-volume", o.cudaVolume,
                 choiceList(render::kCudaVolumeStorageNames) +
                     ": CUDA volume storage (linear: software trilinear, as the CPU; texture: hardware filtering)")
      ->capture_default_str();
  sub.add_option("--clip", o.clip,
                 "Clip plane NX,NY,NZ[,D]: keeps the side the normal N points to of the plane through the volume's "
                 "centre shifted D mm along N (the volume's own RAS+ frame, as the viewer's free planes; repeatable, "
                 "up to 3)");
  addLensOptions(sub, o.lens);
}

namespace {

Rgbaf parseBackground(const std::string& s) {
  if (s == "black") return {0, 0, 0, 1};
  if (s == "white") return {1, 1, 1, 1};
  if (s == "gray" || s == "grey") return {0.5f, 0.5f, 0.5f, 1};
  if (s == "transparent" || s == "none") return {0, 0, 0, 0};
  auto v = scene::parseNumberList(s, "--background", "black|white|gray|transparent|R,G,B", 3, 3);
  for (double c : v)
    if (c < 0 || c > 255) throw InputError("", "--background", "expected components in 0..255, got '" + s + "'");
  return {float(v[0] / 255), float(v[1] / 255), float(v[2] / 255), 1};
}

// --clip's specs as (nx, ny, nz, d), D 0 where left out.
std::vector<std::array<double, 4>> parseClipSpecs(const std::vector<std::string>& specs) {
  std::vector<std::array<double, 4>> out;
  for (const std::string& spec : specs) {
    const auto v = scene::parseNumberList(spec, "--clip", "NX,NY,NZ[,D]", 3, 4);
    out.push_back({v[0], v[1], v[2], v.size() > 3 ? v[3] : 0.0});
  }
  return out;
}

}  // namespace

RenderSetup makeRenderSetup(const RenderCliOptions& o, int threads, bool quiet) {
  RenderSetup r;
  // Parse everything cheap before reading the volume, so bad options fail fast.
  const scene::Size2 size = scene::parseSize(o.size, "--size");
  if (!o.view.empty()) (void)parseName(render::kNamedViewNames, o.view, "--view");
  if (o.zoom < 0 || !std::isfinite(o.zoom)) throw InputError("", "--zoom", "expected a positive number");
  r.view.projection = o.ortho ? render::Projection::Orthographic : render::Projection::Perspective;
  r.view.width = size.width;
  r.view.height = size.height;
  auto& s = r.settings;
  if (o.shading == "on") s.shading = true;
  else if (o.shading == "off") s.shading = false;
  else throw InputError("", "--shading", "expected on|off, got '" + o.shading + "'");
  if (!(o.step > 0.f) || o.step > 64.f) throw InputError("", "--step", "expected a sample distance in (0, 64] voxels");
  s.stepVoxels = o.step;
  if (o.opacityUnit < 0.f) throw InputError("", "--opacity-unit", "expected a positive distance in voxels");
  s.opacityUnitVoxels = o.opacityUnit;
  s.background = parseBackground(o.background);
  s.emptySpaceSkipping = !o.noSkip;
  s.jitter = !o.noJitter;
  s.preintegrated = o.preintegrated;
  if (!(o.ert > 0.f && o.ert <= 1.f)) throw InputError("", "--ert", "expected an opacity in (0, 1]");
  s.earlyTermination = o.ert;
  if (!o.phong.empty()) {
    auto v = scene::parseNumberList(o.phong, "--phong", "ka,kd,ks,power", 4, 4);
    s.phong = render::PhongParams{float(v[0]), float(v[1]), float(v[2]), float(v[3])};
  }
  s.downsample = o.downsample;
  if (o.coarse) s = render::coarseSettings(s);
  const std::vector<scene::CentredClip> clips = scene::centredClips(parseClipSpecs(o.clip), "--clip");  // before reading
  render::CpuRendererOptions ro;
  ro.threads = threads;
  ro.packets = !o.noPackets;
  ro.gradients = parseName(render::kGradientModeNames, o.gradients, "--gradients");
  ro.simd = render::resolveIsa(parseName(render::kSimdLevelNames, o.isa, "--isa"));
  if (o.backend != "cpu" && o.backend != "cuda" && o.backend != "auto")
    throw InputError("", "--backend", "expected cpu|cuda|auto, got '" + o.backend + "'");
  render::CudaRendererOptions co;
  co.gradients = ro.gradients;
  co.storage = parseName(render::kCudaVolumeStorageNames, o.cudaVolume, "--cuda-volume");
  const io::ReadOptions read = scene::toReadOptions(o.read);
  // The renderer's own data (host tables and gradients, or the GPU's buffers) within --mem-cap-gib too.
  ro.memoryCap = co.memoryCap = scene::rendererMemoryCap(o.read);

  auto t0 = std::chrono::steady_clock::now();
  r.input = scene::resolveInput(o.volume, read, o.tf);
  if (!quiet)
    if (std::string note = r.input.frameNote(); !note.empty()) std::fprintf(stderr, "layerlens: note: %s\n", note.c_str());
  r.volume = r.input.volume;
  r.tf = r.input.tf;
  s.clip = scene::clipPlanesOf(clips, r.volume->worldBounds());
  r.view.view = o.view.empty() ? r.input.view.view : parseName(render::kNamedViewNames, o.view, "--view");
  r.view.azimuthDeg = r.input.view.azimuthDeg + o.azimuth;
  r.view.elevationDeg = r.input.view.elevationDeg + o.elevation;
  r.view.zoom = o.zoom > 0 ? o.zoom : r.input.view.zoom;
  auto t1 = std::chrono::steady_clock::now();
  if (o.backend != "cpu") {
    // No GPU is not an error: say so and render on the CPU.
    std::string why;
    if (render::cudaAvailable(&why)) {
      try {
        r.renderer = std::make_unique<render::CudaRenderer>(r.volume, co);
      } catch (const render::CudaError& e) {
        why = e.what();
      } catch (const InputError& e) {
        // A GPU without the free memory is a GPU that cannot take this volume: the CPU renders
        // it. Over --mem-cap-gib is the user's limit: refused as on the CPU.
        if (e.field() != "device memory") throw;
        why = e.what();
      }
    }
    if (r.renderer && o.preintegrated)
      std::fprintf(stderr, "layerlens: --preintegrated: the CUDA backend renders post-classified (1-D table)\n");
    if (!r.renderer) std::fprintf(stderr, "layerlens: --backend %s: %s; using the CPU backend\n", o.backend.c_str(), why.c_str());
  }
  if (!r.renderer) r.renderer = std::make_unique<render::CpuRenderer>(r.volume, ro);
  r.renderer->setTransferFunction(r.tf);
  {
    render::Camera cam = render::makeViewCamera(r.view, r.renderer->geometry());
    Vec3 centre;
    double radius;
    render::volumeSphere(r.renderer->geometry(), centre, radius);
    const double focal = dot(Vec3f(centre) - cam.position, cam.forward);
    r.renderer->setLenses(makeLensSet(o.lens, r.tf, r.view.width, r.view.height, focal));
    r.renderer->setLabelBands(labelBandsFor(o.lens.sampling, r.tf));
  }
  auto t2 = std::chrono::steady_clock::now();
  r.loadMs = std::chrono::duration<double, std::milli>(t1 - t0).count();
  r.setupMs = std::chrono::duration<double, std::milli>(t2 - t1).count();
  return r;
}

render::FrameStats renderFrame(RenderSetup& s, const render::Camera& camera, Image& out) {
  return renderFrame(s, camera, Mat4::identity(), out);
}

render::FrameStats renderFrame(RenderSetup& s, const render::Camera& camera, const Mat4& worldFromModel, Image& out) {
  return s.renderer->render(camera, worldFromModel, s.settings, out);
}

std::string backendLabel(const RenderSetup& s) { return s.renderer->description(); }

}  // namespace ll::cli
