#include "app/viewer/core/session.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "app/controller/view_mapping.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "render/kernel/lens_classifier.hpp"
#include "transfer/tf_io.hpp"

namespace ll::app {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "layerlens-session";

json vec3(const Vec3& v) { return json::array({v.x, v.y, v.z}); }

const char* shapeName(LensShape s) { return s == LensShape::Circle ? "circle" : "rect"; }

// Field-checked reading: every error names the file and the JSON path of the field.
struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& field, const std::string& what) const { throw InputError(file, field, what); }

  const json& need(const json& o, const char* key, const std::string& path) const {
    auto it = o.find(key);
    if (it == o.end()) fail(path + key, "missing");
    return *it;
  }
  void keys(const json& o, const std::set<std::string>& allowed, const std::string& path) const {
    if (!o.is_object()) fail(path.empty() ? "(root)" : path.substr(0, path.size() - 1), "expected an object");
    for (auto it = o.begin(); it != o.end(); ++it)
      if (!allowed.count(it.key())) fail(path + it.key(), "unknown key");
  }
  double num(const json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, std::string("expected a number, got ") + j.type_name());
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(field, "expected a finite number");
    return v;
  }
  double num(const json& o, const char* key, const std::string& path, double lo, double hi) const {
    const double v = num(need(o, key, path), path + key);
    if (v < lo || v > hi) fail(path + key, "expected a number in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(v));
    return v;
  }
  int integer(const json& o, const char* key, const std::string& path, int lo, int hi) const {
    const json& j = need(o, key, path);
    if (!j.is_number_integer()) fail(path + key, std::string("expected an integer, got ") + j.type_name());
    const long long v = j.get<long long>();
    if (v < lo || v > hi) fail(path + key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return int(v);
  }
  bool boolean(const json& o, const char* key, const std::string& path) const {
    const json& j = need(o, key, path);
    if (!j.is_boolean()) fail(path + key, std::string("expected true or false, got ") + j.type_name());
    return j.get<bool>();
  }
  std::string str(const json& o, const char* key, const std::string& path) const {
    const json& j = need(o, key, path);
    if (!j.is_string()) fail(path + key, std::string("expected a string, got ") + j.type_name());
    return j.get<std::string>();
  }
  std::vector<double> numbers(const json& o, const char* key, const std::string& path, std::size_t n) const {
    const json& j = need(o, key, path);
    if (!j.is_array() || j.size() != n) fail(path + key, "expected an array of " + std::to_string(n) + " numbers");
    std::vector<double> v;
    for (std::size_t i = 0; i < n; ++i) v.push_back(num(j[i], path + key + "[" + std::to_string(i) + "]"));
    return v;
  }
  Vec3 vec(const json& o, const char* key, const std::string& path) const {
    auto v = numbers(o, key, path, 3);
    return {v[0], v[1], v[2]};
  }
  template <class E, std::size_t N>
  E name(const json& o, const char* key, const std::string& path, const NameEntry<E> (&names)[N]) const {
    const std::string s = str(o, key, path);
    for (const auto& e : names)
      if (s == e.name) return e.value;
    std::string list;
    for (const auto& e : names) list += (list.empty() ? "" : ", ") + std::string(e.name);
    fail(path + key, "expected one of " + list + ", got '" + s + "'");
  }
  static std::string fmt(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  }
};

json clipJson(const render::ClipPlanes& c) {
  json a = json::array();
  for (int i = 0; i < c.count; ++i)
    a.push_back({{"normal", json::array({c.planes[i].normal.x, c.planes[i].normal.y, c.planes[i].normal.z})},
                 {"offset", c.planes[i].offset}});
  return a;
}

constexpr NameEntry<render::Projection> kProjectionNames[] = {{"perspective", render::Projection::Perspective},
                                                              {"orthographic", render::Projection::Orthographic}};
constexpr NameEntry<LensShape> kShapeNames[] = {{"circle", LensShape::Circle}, {"rect", LensShape::Rectangle}};
constexpr NameEntry<LensMode> kModeNames[] = {
    {"select", LensMode::Select}, {"cutaway", LensMode::CutAway}, {"xray", LensMode::XRay}};

}  // namespace

std::string sessionToJson(const Session& s) {
  json j;
  j["format"] = kFormat;
  j["version"] = kSessionVersion;
  j["input"] = s.input.string();
  j["frame"] = s.frame;
  j["tf"] = json::parse(transferFunctionToJson(s.tf));
  json vis = json::array();
  for (auto v : s.bandVisible) vis.push_back(v != 0);
  j["bandVisible"] = vis;
  const ViewState& v = s.view;
  j["model"] = {{"rotation", json::array({v.model.rotation.w, v.model.rotation.x, v.model.rotation.y, v.model.rotation.z})},
                {"translation", vec3(v.model.translation)}};
  const CameraState& c = v.camera;
  j["camera"] = {{"azimuthDeg", c.azimuthDeg}, {"elevationDeg", c.elevationDeg}, {"zoom", c.zoom},
                 {"panX", c.panX},             {"panY", c.panY},                 {"fovYDeg", c.fovYDeg},
                 {"projection", s.projection == render::Projection::Perspective ? "perspective" : "orthographic"}};
  json lenses = json::array();
  for (const LensState& l : v.lenses)
    lenses.push_back({{"x", l.x},
                      {"y", l.y},
                      {"radius", l.radius},
                      {"shape", shapeName(l.shape)},
                      {"mode", lensModeName(l.mode)},
                      {"softBorder", l.softBorder},
                      {"layer", l.layer},
                      {"enabled", l.enabled},
                      {"depthNear", l.depthNear},
                      {"depthFar", l.depthFar}});
  j["lenses"] = lenses;
  j["activeLens"] = v.activeLens;
  j["layer"] = v.layer;
  const render::RenderSettings& r = s.settings;
  j["render"] = {{"width", s.width},
                 {"height", s.height},
                 {"stepVoxels", r.stepVoxels},
                 {"opacityUnitVoxels", r.opacityUnitVoxels},
                 {"shading", r.shading},
                 {"phong", json::array({r.phong.ambient, r.phong.diffuse, r.phong.specular, r.phong.power})},
                 {"gradientRefFraction", r.gradientRefFraction},
                 {"earlyTermination", r.earlyTermination},
                 {"jitter", r.jitter},
                 {"emptySpaceSkipping", r.emptySpaceSkipping},
                 {"preintegrated", r.preintegrated},
                 {"background", json::array({r.background.r, r.background.g, r.background.b, r.background.a})},
                 {"quality", s.progressive.quality},
                 {"clipPlanes", clipJson(r.clip)}};
  const SliceState& sl = s.slices;
  j["slices"] = {{"layout", nameOf(kLayoutNames, sl.layout)},
                 {"convention", nameOf(kConventionNames, sl.convention)},
                 {"window", sl.wl.window},
                 {"level", sl.wl.level},
                 {"overlayOpacity", sl.overlayOpacity},
                 {"showFootprint", sl.showFootprint},
                 {"lookHere", sl.lookHere},
                 {"lookHereDepthMm", sl.lookHereDepthMm},
                 {"cursor", vec3(sl.cursor)}};
  return j.dump(2) + "\n";
}

Session parseSession(const std::string& text, const std::filesystem::path& file) {
  Reader rd{file.string()};
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range (406) for a number past double's range
    throw InputError(file.string(), "", std::string("expected JSON: ") + e.what());
  }
  rd.keys(j, {"format", "version", "input", "frame", "tf", "bandVisible", "model", "camera", "lenses", "activeLens", "layer",
              "render", "slices"},
          "");
  if (rd.str(j, "format", "") != kFormat) rd.fail("format", std::string("expected \"") + kFormat + "\"");
  const int version = rd.integer(j, "version", "", 0, 1 << 30);
  if (version != kSessionVersion)
    rd.fail("version", "expected " + std::to_string(kSessionVersion) + " (this LayerLens reads session version " +
                           std::to_string(kSessionVersion) + "), got " + std::to_string(version));
  Session s;
  s.input = rd.str(j, "input", "");
  if (s.input.empty()) rd.fail("input", "expected the path of the volume");
  if (s.input.is_relative()) s.input = file.parent_path() / s.input;
  s.frame = rd.integer(j, "frame", "", 0, 1 << 20);
  // The TF through the transfer module's own parser: its errors name the TF's fields.
  s.tf = parseTransferFunction(rd.need(j, "tf", "").dump(), file.string() + " (tf)");
  const json& vis = rd.need(j, "bandVisible", "");
  if (!vis.is_array() || vis.size() != s.tf.bands.size())
    rd.fail("bandVisible", "expected an array of " + std::to_string(s.tf.bands.size()) + " booleans (one per band)");
  for (std::size_t i = 0; i < vis.size(); ++i) {
    if (!vis[i].is_boolean()) rd.fail("bandVisible[" + std::to_string(i) + "]", "expected true or false");
    s.bandVisible.push_back(vis[i].get<bool>() ? 1 : 0);
  }
  ViewState& v = s.view;
  const json& model = rd.need(j, "model", "");
  rd.keys(model, {"rotation", "translation"}, "model.");
  auto q = rd.numbers(model, "rotation", "model.", 4);
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::fabs(qn - 1.0) > 1e-3) rd.fail("model.rotation", "expected a unit quaternion [w, x, y, z]");
  v.model.rotation = Quat{q[0], q[1], q[2], q[3]};
  v.model.translation = rd.vec(model, "translation", "model.");
  const json& cam = rd.need(j, "camera", "");
  rd.keys(cam, {"azimuthDeg", "elevationDeg", "zoom", "panX", "panY", "fovYDeg", "projection"}, "camera.");
  v.camera.azimuthDeg = rd.num(cam, "azimuthDeg", "camera.", -1e6, 1e6);
  v.camera.elevationDeg = rd.num(cam, "elevationDeg", "camera.", -90, 90);
  v.camera.zoom = rd.num(cam, "zoom", "camera.", 1e-3, 1e3);
  v.camera.panX = rd.num(cam, "panX", "camera.", -1e6, 1e6);
  v.camera.panY = rd.num(cam, "panY", "camera.", -1e6, 1e6);
  v.camera.fovYDeg = rd.num(cam, "fovYDeg", "camera.", 1, 170);
  s.projection = rd.name(cam, "projection", "camera.", kProjectionNames);
  const int bands = int(s.tf.bands.size());
  const json& lenses = rd.need(j, "lenses", "");
  if (!lenses.is_array() || lenses.size() > std::size_t(kMaxLenses))
    rd.fail("lenses", "expected an array of at most " + std::to_string(kMaxLenses) + " lenses");
  v.lenses.clear();
  for (std::size_t i = 0; i < lenses.size(); ++i) {
    const std::string p = "lenses[" + std::to_string(i) + "].";
    const json& o = lenses[i];
    rd.keys(o, {"x", "y", "radius", "shape", "mode", "softBorder", "layer", "enabled", "depthNear", "depthFar"}, p);
    LensState l;
    l.x = rd.num(o, "x", p, -10, 10);
    l.y = rd.num(o, "y", p, -10, 10);
    l.radius = rd.num(o, "radius", p, 1e-4, 10);
    l.shape = rd.name(o, "shape", p, kShapeNames);
    l.mode = rd.name(o, "mode", p, kModeNames);
    l.softBorder = rd.num(o, "softBorder", p, 0, 1);
    l.layer = rd.integer(o, "layer", p, 0, std::max(0, bands - 1));
    l.enabled = rd.boolean(o, "enabled", p);
    l.depthNear = rd.num(o, "depthNear", p, 0, 1e7);
    l.depthFar = rd.num(o, "depthFar", p, 0, 1e7);
    v.lenses.push_back(l);
  }
  v.activeLens = rd.integer(j, "activeLens", "", 0, std::max(0, int(v.lenses.size()) - 1));
  v.layer = rd.integer(j, "layer", "", 0, std::max(0, bands - 1));
  v.layerCount = std::max(1, bands);
  const json& r = rd.need(j, "render", "");
  rd.keys(r, {"width", "height", "stepVoxels", "opacityUnitVoxels", "shading", "phong", "gradientRefFraction",
              "earlyTermination", "jitter", "emptySpaceSkipping", "preintegrated", "background", "quality",
              "clipPlanes"},
          "render.");
  s.width = rd.integer(r, "width", "render.", 1, 16384);
  s.height = rd.integer(r, "height", "render.", 1, 16384);
  render::RenderSettings& st = s.settings;
  st.stepVoxels = float(rd.num(r, "stepVoxels", "render.", 0.01, 16));
  st.opacityUnitVoxels = float(rd.num(r, "opacityUnitVoxels", "render.", 0, 1e4));
  st.shading = rd.boolean(r, "shading", "render.");
  auto ph = rd.numbers(r, "phong", "render.", 4);
  st.phong = render::PhongParams{float(ph[0]), float(ph[1]), float(ph[2]), float(ph[3])};
  st.gradientRefFraction = float(rd.num(r, "gradientRefFraction", "render.", 0, 1e3));
  st.earlyTermination = float(rd.num(r, "earlyTermination", "render.", 0, 1));
  st.jitter = rd.boolean(r, "jitter", "render.");
  st.emptySpaceSkipping = rd.boolean(r, "emptySpaceSkipping", "render.");
  st.preintegrated = rd.boolean(r, "preintegrated", "render.");
  auto bg = rd.numbers(r, "background", "render.", 4);
  for (int i = 0; i < 4; ++i)
    if (bg[std::size_t(i)] < 0 || bg[std::size_t(i)] > 1) rd.fail("render.background", "expected RGBA values in [0, 1]");
  st.background = Rgbaf{float(bg[0]), float(bg[1]), float(bg[2]), float(bg[3])};
  s.progressive.quality = float(rd.num(r, "quality", "render.", 0.0625, 1));
  const json& clip = rd.need(r, "clipPlanes", "render.");
  if (!clip.is_array() || clip.size() > std::size_t(render::kMaxClipPlanes))
    rd.fail("render.clipPlanes", "expected an array of at most " + std::to_string(render::kMaxClipPlanes) + " planes");
  for (std::size_t i = 0; i < clip.size(); ++i) {
    const std::string p = "render.clipPlanes[" + std::to_string(i) + "].";
    rd.keys(clip[i], {"normal", "offset"}, p);
    const Vec3 n = rd.vec(clip[i], "normal", p);
    if (std::fabs(length(n) - 1.0) > 1e-3) rd.fail(p + "normal", "expected a unit vector");
    render::ClipPlane& cp = st.clip.planes[st.clip.count++];
    cp.normal = Vec3f(n);
    cp.offset = float(rd.num(clip[i], "offset", p, -1e7, 1e7));
  }
  const json& sl = rd.need(j, "slices", "");
  rd.keys(sl, {"layout", "convention", "window", "level", "overlayOpacity", "showFootprint", "lookHere", "lookHereDepthMm",
               "cursor"},
          "slices.");
  s.slices.layout = rd.name(sl, "layout", "slices.", kLayoutNames);
  s.slices.convention = rd.name(sl, "convention", "slices.", kConventionNames);
  s.slices.wl.window = rd.num(sl, "window", "slices.", 1e-9, 1e12);
  s.slices.wl.level = rd.num(sl, "level", "slices.", -1e12, 1e12);
  s.slices.overlayOpacity = float(rd.num(sl, "overlayOpacity", "slices.", 0, 1));
  s.slices.showFootprint = rd.boolean(sl, "showFootprint", "slices.");
  s.slices.lookHere = rd.boolean(sl, "lookHere", "slices.");
  s.slices.lookHereDepthMm = rd.num(sl, "lookHereDepthMm", "slices.", 0, 1e5);
  s.slices.cursor = rd.vec(sl, "cursor", "slices.");
  return s;
}

Session loadSession(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open the session file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseSession(ss.str(), file);
}

void saveSession(const Session& s, const std::filesystem::path& file) {
  const std::string text = sessionToJson(s);
  writeAtomically(file, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw Error(ErrorKind::Io, "cannot write " + tmp.string());
  });
}

RenderSnapshot snapshotFor(const ViewState& view, const TransferFunction& tf, const std::vector<std::uint8_t>& bandVisible,
                           const render::RenderSettings& settings, const ProgressiveOptions& progressive,
                           render::Projection projection, const Box& bounds, int width, int height) {
  RenderSnapshot snap;
  snap.tf = tf;
  snap.bandVisible = bandVisible;
  snap.settings = settings;
  snap.progressive = progressive;
  RenderView rv = renderViewFor(view, bounds, width, height, projection, int(tf.bands.size()));
  snap.camera = rv.camera;
  snap.worldFromModel = rv.worldFromModel;
  snap.lenses = rv.lenses;
  return snap;
}

RenderSnapshot snapshotFor(const Session& s, const Box& bounds) {
  return snapshotFor(s.view, s.tf, s.bandVisible, s.settings, s.progressive, s.projection, bounds, s.width, s.height);
}

bool lookHere(ViewState& view, const Box& bounds, int width, int height, render::Projection projection,
              const Vec3& cursorWorld, double depthBehindMm) {
  if (view.lenses.empty()) return false;
  const int a = std::clamp(view.activeLens, 0, int(view.lenses.size()) - 1);
  LensState& l = view.lenses[std::size_t(a)];
  if (!l.enabled) return false;
  RenderView rv = renderViewFor(view, bounds, width, height, projection, 1);
  const Vec3f shown = Vec3f(rv.worldFromModel.transformPoint(cursorWorld));
  float px = 0, py = 0, depth = 0;
  if (!render::projectToImage(rv.camera, shown, px, py, depth)) return false;
  l.x = double(px) / double(std::max(1, width));
  l.y = double(py) / double(std::max(1, height));
  // From the eye (the image plane of an orthographic camera: its depths start there) to just
  // behind the point: whatever of the other layers lies in front of it is cut away in the lens.
  l.depthNear = 0;
  l.depthFar = std::max(1e-3, double(depth) + std::max(0.0, depthBehindMm));
  return true;
}

}  // namespace ll::app
