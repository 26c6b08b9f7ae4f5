// layerlens.Renderer's core: a CpuRenderer (prepared volume, bricks, gradients and tables kept
// between frames) behind a mutex, rendering with the GIL released. Two renderers render in
// parallel from two Python threads; two calls on one renderer take turns.
#include <array>
#include <cstring>
#include <mutex>
#include <vector>

#include "bindings.hpp"
#include "core/error.hpp"
#include "core/names.hpp"
#include "scene/clip.hpp"
#include "scene/input.hpp"
#include "scene/sampling.hpp"
#include "core/image.hpp"
#include "lens/lens_tf.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "render/kernel/camera_setup.hpp"

namespace ll::py_bind {

namespace {

// The CLI's name tables (beside the enums): the same names, aliases and error text.
render::NamedView parseView(const std::string& s) { return parseName(render::kNamedViewNames, s, "view"); }
render::SimdLevel parseSimd(const std::string& s) { return parseName(render::kSimdLevelNames, s, "simd"); }

struct ViewArgs {
  std::string view = "anterior";
  double azimuth = 0, elevation = 0, zoom = scene::kDefaultZoom;
  bool ortho = false;
  int width = 512, height = 512;
};

render::ViewSpec viewSpecOf(const ViewArgs& a) {
  render::ViewSpec v;
  v.view = parseView(a.view);
  v.azimuthDeg = a.azimuth;
  v.elevationDeg = a.elevation;
  if (!(a.zoom > 0)) throw InputError("", "zoom", "expected a positive number");
  v.zoom = a.zoom;
  v.projection = a.ortho ? render::Projection::Orthographic : render::Projection::Perspective;
  if (a.width < 1 || a.height < 1 || a.width > 16384 || a.height > 16384)
    throw InputError("", "size", "expected (width, height) with 1..16384 pixels each");
  v.width = a.width;
  v.height = a.height;
  return v;
}

void checkSettings(const render::RenderSettings& s) {
  if (!(s.stepVoxels > 0.f) || s.stepVoxels > 64.f)
    throw InputError("", "step", "expected a sample distance in (0, 64] voxels");
  if (s.opacityUnitVoxels < 0.f)
    throw InputError("", "opacity_unit", "expected a distance >= 0 voxels (0: the TF's)");
  if (!(s.earlyTermination > 0.f && s.earlyTermination <= 1.f))
    throw InputError("", "ert", "expected an opacity in (0, 1]");
  if (s.downsample < 1 || s.downsample > 64) throw InputError("", "downsample", "expected 1..64");
  if (!(s.stepScale > 0.f)) throw InputError("", "step_scale", "expected a positive factor");
}

// The one place the bindings name a backend: the frame loop below uses only what every
// renderer offers (TF, lenses, label bands, geometry, render, threads, SIMD level).
using Backend = render::CpuRenderer;
std::unique_ptr<Backend> makeBackend(VolumePtr volume, const render::CpuRendererOptions& o) {
  return std::make_unique<Backend>(std::move(volume), o);
}

class PyRenderer {
 public:
  PyRenderer(VolumePtr volume, const TransferFunction& tf, int threads, const std::string& simd,
             const std::string& gradients, bool packets)
      : volume_(std::move(volume)) {
    if (!volume_ || volume_->empty()) throw InputError("", "volume", "expected a non-empty volume");
    render::CpuRendererOptions o;
    if (threads < 0) throw InputError("", "threads", "expected >= 0 (0: all cores)");
    o.threads = threads;
    o.simd = parseSimd(simd);
    if (gradients == "precomputed")
      o.gradients = render::GradientMode::Precomputed;
    else if (gradients == "onthefly")
      o.gradients = render::GradientMode::OnTheFly;
    else
      throw InputError("", "gradients", "expected precomputed|onthefly, got '" + gradients + "'");
    o.packets = packets;
    const TransferFunction prepared = preparedTransferFunction(tf, *volume_);
    py::gil_scoped_release nogil;
    r_ = makeBackend(volume_, o);
    r_->setTransferFunction(prepared);
  }

  VolumePtr volume() const { return volume_; }
  TransferFunction tf() {
    std::lock_guard<std::mutex> lock(mu_);  // the frame holding it never waits for the GIL
    return r_->transferFunction();
  }

  void setTf(const TransferFunction& tf) {
    TransferFunction prepared = preparedTransferFunction(tf, *volume_);
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> lock(mu_);
    r_->setTransferFunction(prepared);
  }

  // View depth (mm) of the volume centre: lens depth ranges are given relative to it.
  double focalDepth(const ViewArgs& a) const {  // geometry() is fixed at construction
    render::Camera cam = render::makeViewCamera(viewSpecOf(a), r_->geometry());
    Vec3 centre;
    double radius;
    render::volumeSphere(r_->geometry(), centre, radius);
    return dot(Vec3f(centre) - cam.position, cam.forward);
  }

  py::tuple render(const ViewArgs& a, const render::RenderSettings& settingsIn, const std::vector<Lens>& lenses,
                   float contextFade, const std::string& labels, const std::vector<std::array<double, 4>>& clip) {
    const render::ViewSpec spec = viewSpecOf(a);
    checkSettings(settingsIn);
    render::RenderSettings settings = settingsIn;
    settings.clip = scene::clipPlanesOf(scene::centredClips(clip, "clip"), volume_->worldBounds());
    if (lenses.size() > std::size_t(kMaxLenses))
      throw InputError("", "lenses", "expected at most " + std::to_string(kMaxLenses) + " lenses");
    if (!(contextFade >= 0.f && contextFade <= 1.f))
      throw InputError("", "context_fade", "expected a factor in [0, 1]");
    auto img = std::make_unique<Image>();
    render::FrameStats st;
    {
      // Everything that reads the TF happens under the renderer's lock: a tf assignment from
      // another thread waits for the frame (and the frame for it).
      py::gil_scoped_release nogil;
      std::lock_guard<std::mutex> lock(mu_);
      const TransferFunction& tf = r_->transferFunction();
      LensSet set;
      set.contextFade = contextFade;
      for (std::size_t i = 0; i < lenses.size(); ++i) {
        const Lens& l = lenses[i];
        const std::string at = "lenses[" + std::to_string(i) + "]";
        if (!(l.radius > 0.f)) throw InputError("", at + ".r", "expected a radius > 0 pixels");
        if (!(l.soft >= 0.f && l.soft <= l.radius))
          throw InputError("", at + ".soft", "expected a soft border in [0, r] pixels");
        if (l.band < 0 || l.band >= int(tf.bands.size()))
          throw InputError(
              "", at + ".layer",
              "expected a band of '" + tf.name + "' (0.." + std::to_string(int(tf.bands.size()) - 1) + ")");
        if (!(l.boost > 0.f && l.boost <= 100.f))
          throw InputError("", at + ".boost", "expected a factor in (0, 100]");
        if (!(l.xray >= 0.f && l.xray <= 1.f))
          throw InputError("", at + ".xray", "expected a factor in [0, 1]");
        set.add(l);
      }
      r_->setLenses(set);
      r_->setLabelBands(scene::labelBandsFor(labels, tf, "labels"));
      render::Camera cam = render::makeViewCamera(spec, r_->geometry());
      st = r_->render(cam, settings, *img);
    }
    const py::ssize_t h = img->height(), w = img->width();
    Image* raw = img.release();
    py::capsule owner(raw, [](void* p) { delete static_cast<Image*>(p); });
    py::array_t<std::uint8_t> px({h, w, py::ssize_t(4)}, {w * 4, py::ssize_t(4), py::ssize_t(1)},
                                 reinterpret_cast<std::uint8_t*>(raw->data()), owner);
    py::dict stats;
    stats["ms"] = st.ms;
    stats["rays"] = st.rays;
    stats["samples"] = st.samples;
    stats["skipped"] = st.skipped;
    stats["shaded"] = st.shaded;
    stats["skipped_share"] = st.skippedShare();
    stats["width"] = st.width;
    stats["height"] = st.height;
    stats["simd"] = r_->isaName();
    return py::make_tuple(px, stats);
  }

  int threads() const { return r_->threads(); }
  std::string simd() const { return r_->isaName(); }

 private:
  VolumePtr volume_;
  std::unique_ptr<render::Renderer> r_;  // the CPU backend's (simd: "auto" defers to LAYERLENS_ISA)
  std::mutex mu_;
};

}  // namespace

void registerRender(py::module_& m) {
  py::class_<render::RenderSettings>(m, "_RenderSettings")
      .def(py::init<>())
      .def_readwrite("step", &render::RenderSettings::stepVoxels)
      .def_readwrite("opacity_unit", &render::RenderSettings::opacityUnitVoxels)
      .def_readwrite("shading", &render::RenderSettings::shading)
      .def_property(
          "phong",
          [](const render::RenderSettings& s) {
            return std::array<float, 4>{s.phong.ambient, s.phong.diffuse, s.phong.specular, s.phong.power};
          },
          [](render::RenderSettings& s, std::array<float, 4> p) {
            s.phong = {p[0], p[1], p[2], p[3]};
          })
      .def_readwrite("gradient_ref", &render::RenderSettings::gradientRefFraction)
      .def_readwrite("ert", &render::RenderSettings::earlyTermination)
      .def_readwrite("jitter", &render::RenderSettings::jitter)
      .def_readwrite("skip", &render::RenderSettings::emptySpaceSkipping)
      .def_readwrite("preintegrated", &render::RenderSettings::preintegrated)
      .def_property(
          "background",
          [](const render::RenderSettings& s) {
            return std::array<float, 4>{s.background.r, s.background.g, s.background.b, s.background.a};
          },
          [](render::RenderSettings& s, std::array<float, 4> c) {
            s.background = {c[0], c[1], c[2], c[3]};
          })
      .def_readwrite("downsample", &render::RenderSettings::downsample)
      .def_readwrite("step_scale", &render::RenderSettings::stepScale);

  py::class_<Lens>(m, "_LensParams")
      .def(py::init<>())
      .def_readwrite("x", &Lens::cx)
      .def_readwrite("y", &Lens::cy)
      .def_readwrite("r", &Lens::radius)
      .def_readwrite("soft", &Lens::soft)
      .def_property(
          "shape", [](const Lens& l) { return l.shape == LensShape::Circle ? "circle" : "rect"; },
          [](Lens& l, const std::string& s) {
            if (s == "circle")
              l.shape = LensShape::Circle;
            else if (s == "rect" || s == "rounded-rect")
              l.shape = LensShape::RoundedRect;
            else
              throw InputError("", "shape", "expected circle|rect, got '" + s + "'");
          })
      .def_readwrite("aspect", &Lens::aspect)
      .def_readwrite("corner", &Lens::corner)
      .def_readwrite("depth_near", &Lens::depthNear)
      .def_readwrite("depth_far", &Lens::depthFar)
      .def_readwrite("band", &Lens::band)
      .def_property(
          "mode", [](const Lens& l) { return std::string(lensModeName(l.mode)); },
          [](Lens& l, const std::string& s) {
            if (!parseLensMode(s, l.mode))
              throw InputError("", "mode", "expected select|cutaway|xray, got '" + s + "'");
          })
      .def_readwrite("boost", &Lens::boost)
      .def_readwrite("xray", &Lens::xray);

  py::class_<ViewArgs>(m, "_ViewArgs")
      .def(py::init<>())
      .def_readwrite("view", &ViewArgs::view)
      .def_readwrite("azimuth", &ViewArgs::azimuth)
      .def_readwrite("elevation", &ViewArgs::elevation)
      .def_readwrite("zoom", &ViewArgs::zoom)
      .def_readwrite("ortho", &ViewArgs::ortho)
      .def_readwrite("width", &ViewArgs::width)
      .def_readwrite("height", &ViewArgs::height);

  py::class_<PyRenderer>(m, "_Renderer")
      .def(py::init<VolumePtr, const TransferFunction&, int, const std::string&, const std::string&, bool>(),
           py::arg("volume"), py::arg("tf"), py::arg("threads") = 0, py::arg("simd") = "auto",
           py::arg("gradients") = "precomputed", py::arg("packets") = true)
      .def_property_readonly("volume", &PyRenderer::volume)
      .def_property("tf", &PyRenderer::tf, &PyRenderer::setTf)
      .def_property_readonly("threads", &PyRenderer::threads)
      .def_property_readonly("simd", &PyRenderer::simd)
      .def("focal_depth", &PyRenderer::focalDepth, py::arg("view"))
      .def("render", &PyRenderer::render, py::arg("view"), py::arg("settings"), py::arg("lenses"),
           py::arg("context_fade"), py::arg("labels"), py::arg("clip"));
  m.def(
      "band_index", [](const TransferFunction& tf, const std::string& s) { return findBand(tf, s); },
      py::arg("tf"), py::arg("name_or_index"),
      "Band index from a name (case-insensitive) or an index; -1 if neither.");
}

}  // namespace ll::py_bind
