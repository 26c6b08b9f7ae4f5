#include "app/cli/cli_render_options.hpp"

#include <chrono>
#include <cstdio>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "io/volume_io.hpp"
#include "transfer/auto_tf.hpp"
#include "transfer/tf_io.hpp"

namespace ll::cli {

void addRenderOptions(CLI::App& sub, RenderCliOptions& o) {
  sub.add_option("volume", o.volume, "Volume file or DICOM folder")->required();
  sub.add_option("--tf", o.tf, "Transfer function: preset name (ct-head, mri-t1, ...) or file (JSON or the VTK harness .txt); default: automatic from the histogram");
  sub.add_option("--size", o.size, "Image size WxH, or N for NxN")->capture_default_str();
  sub.add_option("--view", o.view, "anterior|posterior|left|right|superior|inferior")->capture_default_str();
  sub.add_option("--azimuth", o.azimuth, "Degrees about the view-up axis (right-hand rule)")->capture_default_str();
  sub.add_option("--elevation", o.elevation, "Degrees up about the camera's right axis")->capture_default_str();
  sub.add_option("--zoom", o.zoom, "Zoom factor (> 1 magnifies)")->capture_default_str();
  sub.add_option("--shading", o.shading, "Phong shading on|off")->capture_default_str();
  sub.add_option("--step", o.step, "Sample distance in voxels of the smallest spacing")->capture_default_str();
  sub.add_option("--opacity-unit", o.opacityUnit, "Opacity unit distance in voxels (0: the TF's, default 1)");
  sub.add_flag("--ortho", o.ortho, "Orthographic projection");
  sub.add_option("--background", o.background, "black|white|gray|transparent|R,G,B (0..255)")->capture_default_str();
  sub.add_option("--gradients", o.gradients, "precomputed|onthefly")->capture_default_str();
  sub.add_option("--simd", o.simd, "auto|scalar|avx2|avx512")->capture_default_str();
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
  sub.add_option("--cuda-volume", o.cudaVolume, "CUDA volume storage: linear (software trilinear, as the CPU) | texture (hardware filtering)")
      ->capture_default_str();
}

namespace {

std::vector<double> numbers(const std::string& s, const std::string& field) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t pos = 0;
      v.push_back(std::stod(item, &pos));
      if (pos != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("", field, "expected comma-separated numbers, got '" + s + "'");
    }
  }
  return v;
}

Rgbaf parseBackground(const std::string& s) {
  if (s == "black") return {0, 0, 0, 1};
  if (s == "white") return {1, 1, 1, 1};
  if (s == "gray" || s == "grey") return {0.5f, 0.5f, 0.5f, 1};
  if (s == "transparent" || s == "none") return {0, 0, 0, 0};
  auto v = numbers(s, "--background");
  if (v.size() != 3) throw InputError("", "--background", "expected black|white|gray|transparent|R,G,B, got '" + s + "'");
  for (double c : v)
    if (c < 0 || c > 255) throw InputError("", "--background", "expected components in 0..255, got '" + s + "'");
  return {float(v[0] / 255), float(v[1] / 255), float(v[2] / 255), 1};
}

render::NamedView parseView(const std::string& s) {
  using render::NamedView;
  if (s == "anterior" || s == "front") return NamedView::Anterior;
  if (s == "posterior" || s == "back") return NamedView::Posterior;
  if (s == "left") return NamedView::Left;
  if (s == "right") return NamedView::Right;
  if (s == "superior" || s == "top") return NamedView::Superior;
  if (s == "inferior" || s == "bottom") return NamedView::Inferior;
  throw InputError("", "--view", "expected anterior|posterior|left|right|superior|inferior, got '" + s + "'");
}

}  // namespace

RenderSetup makeRenderSetup(const RenderCliOptions& o, int threads) {
  RenderSetup r;
  // Parse everything cheap before reading the volume, so bad options fail fast.
  int w = 0, h = 0;
  {
    // "WxH", or one number for a square image ("512").
    char x = 0;
    std::stringstream ss(o.size);
    bool ok = bool(ss >> w);
    if (ok && ss.eof()) h = w;
    else ok = ok && (ss >> x >> h) && (x == 'x' || x == 'X') && ss.eof();
    if (!ok || w <= 0 || h <= 0 || w > 16384 || h > 16384)
      throw InputError("", "--size", "expected WxH (or N for NxN) with 1..16384 pixels each, got '" + o.size + "'");
  }
  r.view.view = parseView(o.view);
  r.view.azimuthDeg = o.azimuth;
  r.view.elevationDeg = o.elevation;
  if (!(o.zoom > 0)) throw InputError("", "--zoom", "expected a positive number");
  r.view.zoom = o.zoom;
  r.view.projection = o.ortho ? render::Projection::Orthographic : render::Projection::Perspective;
  r.view.width = w;
  r.view.height = h;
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
    auto v = numbers(o.phong, "--phong");
    if (v.size() != 4) throw InputError("", "--phong", "expected ka,kd,ks,power");
    s.phong = render::PhongParams{float(v[0]), float(v[1]), float(v[2]), float(v[3])};
  }
  s.downsample = o.downsample;
  if (o.coarse) s = render::coarseSettings(s);
  render::CpuRendererOptions ro;
  ro.threads = threads;
  ro.packets = !o.noPackets;
  if (o.gradients == "precomputed") ro.gradients = render::GradientMode::Precomputed;
  else if (o.gradients == "onthefly") ro.gradients = render::GradientMode::OnTheFly;
  else throw InputError("", "--gradients", "expected precomputed|onthefly, got '" + o.gradients + "'");
  if (o.simd == "auto") ro.simd = render::SimdLevel::Auto;
  else if (o.simd == "scalar") ro.simd = render::SimdLevel::Scalar;
  else if (o.simd == "avx2") ro.simd = render::SimdLevel::Avx2;
  else if (o.simd == "avx512") ro.simd = render::SimdLevel::Avx512;
  else throw InputError("", "--simd", "expected auto|scalar|avx2|avx512, got '" + o.simd + "'");
  if (o.backend != "cpu" && o.backend != "cuda" && o.backend != "auto")
    throw InputError("", "--backend", "expected cpu|cuda|auto, got '" + o.backend + "'");
  render::CudaRendererOptions co;
  co.gradients = ro.gradients;
  if (o.cudaVolume == "linear") co.storage = render::CudaVolumeStorage::Linear;
  else if (o.cudaVolume == "texture") co.storage = render::CudaVolumeStorage::Texture;
  else throw InputError("", "--cuda-volume", "expected linear|texture, got '" + o.cudaVolume + "'");

  auto t0 = std::chrono::steady_clock::now();
  TransferFunction tf;
  if (!o.tf.empty()) tf = loadTransferFunction(o.tf);  // before the (slow) volume read
  r.volume = std::make_shared<const Volume>(io::readVolume(o.volume));
  if (r.volume->empty()) throw InputError(o.volume, "dims", "expected a non-empty volume");
  auto t1 = std::chrono::steady_clock::now();
  r.tf = o.tf.empty() ? autoTransferFunction(*r.volume) : resolveUnits(tf, *r.volume);
  r.renderer = std::make_unique<render::CpuRenderer>(r.volume, ro);
  r.renderer->setTransferFunction(r.tf);
  if (o.backend != "cpu") {
    // No GPU is not an error: say so and render on the CPU.
    std::string why;
    if (render::cudaAvailable(&why)) {
      try {
        r.cuda = std::make_unique<render::CudaRenderer>(r.volume, co);
        r.cuda->setTransferFunction(r.tf);
      } catch (const render::CudaError& e) {
        r.cuda.reset();
        why = e.what();
      }
    }
    if (r.cuda && o.preintegrated)
      std::fprintf(stderr, "layerlens: --preintegrated: the CUDA backend renders post-classified (1-D table)\n");
    if (!r.cuda) std::fprintf(stderr, "layerlens: --backend %s: %s; using the CPU backend\n", o.backend.c_str(), why.c_str());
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
  if (!s.cuda) return s.renderer->render(camera, worldFromModel, s.settings, out);
  // The CPU renderer holds the lens and label state (commands set it there); copying it is
  // cheap: the CUDA renderer re-uploads a lens table only when its band, mode or step changes.
  s.cuda->setLenses(s.renderer->lenses());
  s.cuda->setLabelBands(s.renderer->labelBands());
  return s.cuda->render(camera, worldFromModel, s.settings, out);
}

std::string backendLabel(const RenderSetup& s) {
  if (s.cuda) return "cuda " + s.cuda->deviceInfo().name;
  return std::string("cpu ") + render::simdLevelName(s.renderer->simdLevel());
}

}  // namespace ll::cli
