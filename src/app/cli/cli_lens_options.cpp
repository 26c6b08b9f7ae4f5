#include "app/cli/cli_lens_options.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "lens/lens_tf.hpp"
#include "render/kernel/camera_setup.hpp"

namespace ll::cli {

namespace {

std::vector<double> parseNumbers(const std::string& s, const std::string& field, const std::string& expect) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t pos = 0;
      double x = std::stod(item, &pos);
      if (pos != item.size() || !std::isfinite(x)) throw std::invalid_argument(item);
      v.push_back(x);
    } catch (const std::exception&) {
      throw InputError("", field, "expected " + expect + ", got '" + s + "'");
    }
  }
  return v;
}

const std::string& pick(const std::vector<std::string>& v, std::size_t i) { return v[i < v.size() ? i : v.size() - 1]; }

}  // namespace

void addLensOptions(CLI::App& sub, LensCliOptions& o) {
  sub.add_option("--lens", o.lenses, "Lens X,Y,R[,SOFT] in pixels (repeatable, up to 4)");
  sub.add_option("--layer", o.layers, "Band shown inside the lens: name or index (repeatable, one per lens)");
  sub.add_option("--lens-mode", o.modes, "select|cutaway|xray (repeatable, one per lens)");
  sub.add_option("--lens-shape", o.shape, "circle|rect")->capture_default_str();
  sub.add_option("--lens-depth", o.depth, "Lens depth range A,B in mm from the volume centre along the view");
  sub.add_option("--lens-boost", o.boost, "Opacity factor of the selected band inside the lens")->capture_default_str();
  sub.add_option("--lens-xray", o.xray, "Opacity factor of the other bands in xray mode")->capture_default_str();
  sub.add_option("--context-fade", o.fade, "Opacity factor of the context outside the lenses")->capture_default_str();
  sub.add_option("--sampling", o.sampling, "auto|trilinear|labels (label-aware for layered MRI)")->capture_default_str();
}

LensSet makeLensSet(const LensCliOptions& o, const TransferFunction& tf, int width, int height, double focalDepth) {
  LensSet set;
  if (!(o.fade >= 0.f && o.fade <= 1.f)) throw InputError("", "--context-fade", "expected a factor in [0, 1]");
  set.contextFade = o.fade;
  if (o.lenses.empty() && o.layers.empty() && o.modes.empty()) {
    if (!o.depth.empty()) throw InputError("", "--lens-depth", "expected --lens or --layer with it");
    return set;
  }
  std::vector<std::string> specs = o.lenses;
  if (specs.empty()) {  // --layer alone: one lens in the centre, a quarter of the image across
    std::ostringstream s;
    s << 0.5 * width << ',' << 0.5 * height << ',' << 0.25 * std::min(width, height) << ','
      << 0.02 * std::min(width, height);
    specs.push_back(s.str());
  }
  if (specs.size() > std::size_t(kMaxLenses))
    throw InputError("", "--lens", "expected at most " + std::to_string(kMaxLenses) + " lenses");
  if (tf.bands.empty()) throw InputError("", "--layer", "the transfer function has no bands");
  if (o.layers.size() > specs.size()) throw InputError("", "--layer", "expected at most one --layer per --lens");
  if (o.modes.size() > specs.size()) throw InputError("", "--lens-mode", "expected at most one --lens-mode per --lens");
  LensShape shape;
  if (o.shape == "circle") shape = LensShape::Circle;
  else if (o.shape == "rect" || o.shape == "rounded-rect") shape = LensShape::RoundedRect;
  else throw InputError("", "--lens-shape", "expected circle|rect, got '" + o.shape + "'");
  if (!(o.boost > 0.f && o.boost <= 100.f)) throw InputError("", "--lens-boost", "expected a factor in (0, 100]");
  if (!(o.xray >= 0.f && o.xray <= 1.f)) throw InputError("", "--lens-xray", "expected a factor in [0, 1]");
  double d0 = 0, d1 = 0;
  if (!o.depth.empty()) {
    auto v = parseNumbers(o.depth, "--lens-depth", "A,B (mm, A < B)");
    if (v.size() != 2 || !(v[0] < v[1])) throw InputError("", "--lens-depth", "expected A,B (mm, A < B), got '" + o.depth + "'");
    d0 = std::max(0.0, focalDepth + v[0]);
    d1 = focalDepth + v[1];
    if (!(d1 > d0)) throw InputError("", "--lens-depth", "the range lies behind the camera");
  }
  std::string names;
  for (const auto& b : tf.bands) names += (names.empty() ? "" : "|") + b.name;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    auto v = parseNumbers(specs[i], "--lens", "X,Y,R[,SOFT] in pixels");
    if (v.size() != 3 && v.size() != 4) throw InputError("", "--lens", "expected X,Y,R[,SOFT] in pixels, got '" + specs[i] + "'");
    if (!(v[2] > 0)) throw InputError("", "--lens", "expected a radius > 0 pixels, got '" + specs[i] + "'");
    if (v.size() == 4 && !(v[3] >= 0 && v[3] <= v[2]))
      throw InputError("", "--lens", "expected a soft border in [0, R] pixels, got '" + specs[i] + "'");
    Lens l;
    l.cx = float(v[0]);
    l.cy = float(v[1]);
    l.radius = float(v[2]);
    l.soft = v.size() == 4 ? float(v[3]) : 0.f;
    l.shape = shape;
    l.corner = 0.25f * l.radius;
    l.boost = o.boost;
    l.xray = o.xray;
    l.depthNear = float(d0);
    l.depthFar = float(d1);
    if (!o.layers.empty()) {
      l.band = findBand(tf, pick(o.layers, i));
      if (l.band < 0) throw InputError("", "--layer", "expected a band of '" + tf.name + "' (" + names + " or 0.." +
                                                          std::to_string(tf.bands.size() - 1) + "), got '" + pick(o.layers, i) + "'");
    } else {
      l.band = int(tf.bands.size()) - 1;  // the innermost band
    }
    if (!o.modes.empty() && !parseLensMode(pick(o.modes, i), l.mode))
      throw InputError("", "--lens-mode", "expected select|cutaway|xray, got '" + pick(o.modes, i) + "'");
    set.add(l);
  }
  return set;
}

render::LabelBandsView labelBandsFor(const std::string& sampling, const TransferFunction& tf) {
  render::LabelBandsView v;
  bool on;
  if (sampling == "auto") on = tf.mode == TfMode::Disjoint;
  else if (sampling == "labels" || sampling == "label") on = true;
  else if (sampling == "trilinear") on = false;
  else throw InputError("", "--sampling", "expected auto|trilinear|labels, got '" + sampling + "'");
  if (!on) return v;
  LabelIntervals l = labelIntervalsFrom(tf);
  for (int j = 0; j < l.count && j < render::LabelBandsView::kMax; ++j) {
    v.lo[j] = l.lo[j];
    v.hi[j] = l.hi[j];
    v.count = j + 1;
  }
  return v;
}

void applyLensOptions(const LensCliOptions& o, RenderSetup& s) {
  render::Camera cam = render::makeViewCamera(s.view, s.renderer->geometry());
  Vec3 centre;
  double r;
  render::volumeSphere(s.renderer->geometry(), centre, r);
  double focal = dot(Vec3f(centre) - cam.position, cam.forward);
  s.renderer->setLenses(makeLensSet(o, s.tf, s.view.width, s.view.height, focal));
  s.renderer->setLabelBands(labelBandsFor(o.sampling, s.tf));
}

}  // namespace ll::cli
