#include "app/cli/cli_lens_options.hpp"

#include <algorithm>
#include <sstream>

#include "core/error.hpp"
#include "core/names.hpp"
#include "lens/lens_tf.hpp"
#include "scene/parse.hpp"

namespace ll::cli {

namespace {

const std::string& pick(const std::vector<std::string>& v, std::size_t i) { return v[i < v.size() ? i : v.size() - 1]; }

}  // namespace

void addLensOptions(CLI::App& sub, LensCliOptions& o) {
  const std::string g = "Lens";
  sub.add_option("--lens", o.lenses, "Lens X,Y,R[,SOFT] in pixels of the image (repeatable, up to 4)")->group(g);
  sub.add_option("--layer", o.layers, "Band shown inside the lens: name or index (repeatable, one per lens)")->group(g);
  sub.add_option("--lens-mode", o.modes, choiceList(kLensModeNames) + " (repeatable, one per lens)")->group(g);
  sub.add_option("--lens-shape", o.shape, choiceList(kLensShapeNames))->capture_default_str()->group(g);
  sub.add_option("--lens-depth", o.depth, "Lens depth range A,B in mm from the volume centre along the view")->group(g);
  sub.add_option("--lens-boost", o.boost, "Opacity factor of the selected band inside the lens")->capture_default_str()->group(g);
  sub.add_option("--lens-xray", o.xray, "Opacity factor of the other bands in xray mode")->capture_default_str()->group(g);
  sub.add_option("--context-fade", o.fade, "Opacity factor of the context outside the lenses")->capture_default_str()->group(g);
  sub.add_option("--sampling", o.sampling, "auto|trilinear|labels (auto: label-aware for a layered MRI)")
      ->capture_default_str()
      ->group(g);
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
  const LensShape shape = parseName(kLensShapeNames, o.shape, "--lens-shape");
  if (!(o.boost > 0.f && o.boost <= 100.f)) throw InputError("", "--lens-boost", "expected a factor in (0, 100]");
  if (!(o.xray >= 0.f && o.xray <= 1.f)) throw InputError("", "--lens-xray", "expected a factor in [0, 1]");
  double d0 = 0, d1 = 0;
  if (!o.depth.empty()) {
    auto v = scene::parseNumberList(o.depth, "--lens-depth", "A,B (mm, A < B)", 2, 2);
    if (!(v[0] < v[1])) throw InputError("", "--lens-depth", "expected A,B (mm, A < B), got '" + o.depth + "'");
    d0 = std::max(0.0, focalDepth + v[0]);
    d1 = focalDepth + v[1];
    if (!(d1 > d0)) throw InputError("", "--lens-depth", "the range lies behind the camera");
  }
  std::string names;
  for (const auto& b : tf.bands) names += (names.empty() ? "" : "|") + b.name;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    auto v = scene::parseNumberList(specs[i], "--lens", "X,Y,R[,SOFT] in pixels", 3, 4);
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
    if (!o.modes.empty()) l.mode = parseName(kLensModeNames, pick(o.modes, i), "--lens-mode");
    set.add(l);
  }
  return set;
}


}  // namespace ll::cli
