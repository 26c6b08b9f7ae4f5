// `layerlens tf`: list the presets, show what a transfer function does (RGBA at given values,
// a plot over a volume's histogram), and the automatic TF of a volume.
//
//   layerlens tf list
//   layerlens tf show [PRESET|FILE|auto] [--values v ...] [--json] [--volume INPUT [read options]]
//                                        [--plot out.png [--size WxH]] [--save out.json]
// Without a TF name, --volume's default TF (the one `render` and `view` use; scene::resolveInput).
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/cli/commands.hpp"
#include "core/error.hpp"
#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "scene/input.hpp"
#include "scene/parse.hpp"
#include "scene/read_options_cli.hpp"
#include "transfer/tf_io.hpp"
#include "transfer/tf_plot.hpp"

namespace ll::cli {

namespace {

struct TfShowArgs {
  std::string spec;
  std::vector<double> values;
  bool json = false;
  std::string volume, plot, save;
  std::string size = "960x420";
  scene::ReadCliOptions read;
};

const char* modeText(TfMode m) {
  return m == TfMode::Disjoint ? "disjoint" : (m == TfMode::Max ? "max" : "overlapping");
}
const char* unitsText(TfUnits u) {
  return u == TfUnits::Fraction ? "fraction of [min, max]" : (u == TfUnits::Percentile ? "percentile" : "data units");
}

int runList() {
  auto presets = listPresets();
  if (presets.empty()) {
    std::fprintf(stderr, "layerlens: no presets found (searched LAYERLENS_PRESETS and the install/source folders)\n");
    return 2;
  }
  std::size_t w = 4;
  for (const auto& p : presets) w = std::max(w, p.name.size());
  for (const auto& p : presets) std::printf("%-*s  %s\n", int(w), p.name.c_str(), p.description.c_str());
  return 0;
}

int runShow(const TfShowArgs& a, bool quiet) {
  const scene::Size2 plotSize = scene::parseSize(a.size, "--size", 200, 4000);
  if (a.volume.empty() && (a.spec.empty() || a.spec == "auto"))
    throw InputError("", "--volume", a.spec.empty() ? "expected a TF (preset, file or 'auto') or --volume INPUT"
                                                    : "the automatic TF ('auto') needs --volume INPUT");
  std::shared_ptr<const Volume> vol;
  TransferFunction tf;
  TfUnits fileUnits = TfUnits::Data;
  std::string why;
  if (!a.volume.empty()) {
    scene::ResolvedInput in = scene::resolveInput(a.volume, scene::toReadOptions(a.read), a.spec);
    if (std::string note = in.frameNote(); !note.empty() && !quiet) std::fprintf(stderr, "layerlens: note: %s\n", note.c_str());
    vol = in.volume;
    tf = in.tf;
    why = in.tfOrigin + ": " + in.why;
    fileUnits = a.spec.empty() || a.spec == "auto" ? tf.units : loadTransferFunction(a.spec).units;
  } else {
    tf = loadTransferFunction(a.spec);
    fileUnits = tf.units;
  }

  std::vector<double> values = a.values;
  if (values.empty())
    for (const auto& b : tf.bands) {
      const Trapezoid& t = b.shape;
      for (double v : {double(t.b0), 0.5 * (t.b0 + t.b1), double(t.b1), 0.5 * (t.b1 + t.b2), double(t.b2),
                       0.5 * (t.b2 + t.b3), double(t.b3)})
        values.push_back(v);
    }
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  std::vector<Trapezoid> shapes = tf.shapes();

  if (a.json) {
    nlohmann::json out;
    out["name"] = tf.name;
    out["description"] = tf.description;
    out["mode"] = modeText(tf.mode);
    out["units"] = tf.units == TfUnits::Data ? "data" : (tf.units == TfUnits::Fraction ? "fraction" : "percentile");
    if (!why.empty()) out["chosen"] = why;
    out["bands"] = nlohmann::json::array();
    for (const auto& b : tf.bands)
      out["bands"].push_back({{"name", b.name},
                              {"b", {b.shape.b0, b.shape.b1, b.shape.b2, b.shape.b3}},
                              {"color", {b.shape.r, b.shape.g, b.shape.b}},
                              {"opacity", b.shape.opacity},
                              {"ramp", b.shape.ramp == RampShape::Linear ? "linear" : "smooth"}});
    out["values"] = nlohmann::json::array();
    for (double v : values) {
      Rgbaf c = evaluateTrapezoids(shapes.data(), int(shapes.size()), tf.mode, float(v));
      nlohmann::json w = nlohmann::json::object();
      for (const auto& b : tf.bands) w[b.name] = trapezoidWeight(b.shape, float(v));
      out["values"].push_back({{"value", v}, {"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}, {"weights", w}});
    }
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("%s: %s\n", tf.name.c_str(), tf.description.c_str());
    if (!why.empty()) std::printf("for %s: %s\n", a.volume.c_str(), why.c_str());
    std::printf("mode %s, %s%s, opacity unit %g voxel(s)\n", modeText(tf.mode), unitsText(tf.units),
                (fileUnits != tf.units ? " (resolved against the volume)" : ""), double(tf.opacityUnitVoxels));
    std::printf("\n%-10s %10s %10s %10s %10s   %-18s %7s  %s\n", "band", "b0", "b1", "b2", "b3", "colour", "opacity",
                "ramp");
    for (const auto& b : tf.bands) {
      const Trapezoid& t = b.shape;
      char col[32];
      std::snprintf(col, sizeof col, "%.2f %.2f %.2f", double(t.r), double(t.g), double(t.b));
      std::printf("%-10s %10g %10g %10g %10g   %-18s %7g  %s\n", b.name.c_str(), double(t.b0), double(t.b1),
                  double(t.b2), double(t.b3), col, double(t.opacity), t.ramp == RampShape::Linear ? "linear" : "smooth");
    }
    std::printf("\n%12s %7s %7s %7s %7s   %s\n", "value", "r", "g", "b", "a", "band weights");
    for (double v : values) {
      Rgbaf c = evaluateTrapezoids(shapes.data(), int(shapes.size()), tf.mode, float(v));
      std::string w;
      for (const auto& b : tf.bands) {
        float x = trapezoidWeight(b.shape, float(v));
        if (x > 0) {
          char buf[64];
          std::snprintf(buf, sizeof buf, "%s%s=%.3f", w.empty() ? "" : " ", b.name.c_str(), double(x));
          w += buf;
        }
      }
      std::printf("%12g %7.4f %7.4f %7.4f %7.4f   %s\n", v, double(c.r), double(c.g), double(c.b), double(c.a),
                  w.empty() ? "-" : w.c_str());
    }
  }

  if (!a.plot.empty()) {
    std::optional<Histogram> h;
    if (vol) {
      ValueRange r = vol->valueRange();
      double hi = r.max > r.min ? r.max : r.min + 1;
      h = vol->histogram(std::size_t(std::clamp(int(std::ceil(hi - r.min)) + 1, 64, 1024)), r.min,
                         hi + (hi - r.min) * 1e-6);
    }
    TfPlotOptions po;
    po.width = plotSize.width;
    po.height = plotSize.height;
    io::writePng(plotTransferFunction(tf, h ? &*h : nullptr, po), a.plot);
    if (!a.json) std::printf("\nplot: %s\n", a.plot.c_str());
  }
  if (!a.save.empty()) {
    saveTransferFunction(tf, a.save);
    if (!a.json) std::printf("saved: %s\n", a.save.c_str());
  }
  return 0;
}

}  // namespace

void addTfCommand(CLI::App& app, Context& ctx) {
  auto* tf = app.add_subcommand("tf", "Transfer functions: list presets, show one, plot it over a histogram");
  tf->require_subcommand(1);

  auto* list = tf->add_subcommand("list", "Name the presets with a one-line description");
  list->callback([&ctx] { ctx.run = [] { return runList(); }; });

  auto args = std::make_shared<TfShowArgs>();
  auto* show = tf->add_subcommand("show", "Print RGBA at values and optionally plot the TF over a volume's histogram");
  show->add_option("tf", args->spec,
                   "Preset name, TF file (LayerLens JSON or VTK harness .txt/.json), or 'auto'; default: --volume's own");
  show->add_option("--values", args->values, "Values (data units) to evaluate at; default: each band's corners");
  show->add_flag("--json", args->json, "Print JSON instead of a table");
  show->add_option("--volume", args->volume,
                   "Input (file, DICOM folder, `layerlens mri` folder): its default TF, the histogram for --plot, "
                   "resolves fraction/percentile presets");
  scene::addReadOptions(*show, args->read);
  show->add_option("--plot", args->plot, "Write a PNG of the bands over the volume's log histogram");
  show->add_option("--size", args->size, "Plot size WxH, or N for NxN (200..4000 each)")->capture_default_str();
  show->add_option("--save", args->save, "Write the (resolved) TF as LayerLens JSON");
  show->callback([&ctx, args] { ctx.run = [args, &ctx] { return runShow(*args, ctx.quiet); }; });
}

}  // namespace ll::cli
