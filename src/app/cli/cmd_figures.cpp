// `layerlens figures --ct CT --mri LAYERED_OR_T1 -o DIR`: the paper's Fig. 6 and Fig. 7 on real
// scans (docs/lens.md). This file reads the options; the two inputs are read by
// report::readFigureCt / readFigureMri (report/figure_inputs.hpp: what an MRI input may be, and
// --labels), the figures, contact sheet and page are written by report::writeFigures.
#include <cstdio>
#include <filesystem>

#include "app/cli/commands.hpp"
#include "core/error.hpp"
#include "scene/parse.hpp"
#include "scene/read_options_cli.hpp"
#include "core/names.hpp"
#include "report/figure_inputs.hpp"
#include "report/figures.hpp"

namespace ll::cli {

namespace fs = std::filesystem;

namespace {

struct FiguresArgs {
  std::string ct, mri, labels, out;
  std::string size = "512";
  std::string ctView = "anterior", mriView = "left";
  double ctElevation = 10, mriElevation = 20, ctAzimuth = -25, mriAzimuth = -20;
  std::string lensFrac = "0.5,0.42,0.22";
  bool noOutline = false;
  double memCapGiB = 0;
};

// The view names of every command (the table beside the enum, render/kernel/camera_setup.hpp).
render::NamedView viewOf(const std::string& s, const char* field) { return parseName(render::kNamedViewNames, s, field); }

int runFigures(const FiguresArgs& a, const Context& ctx) {
  report::FiguresOptions o;
  const scene::Size2 size = scene::parseSize(a.size, "--size", 64, 4096);
  if (size.width != size.height) throw InputError("", "--size", "expected a square image (N or NxN) for the contact sheet");
  o.size = size.width;
  {
    const std::vector<double> lf =
        scene::parseNumberList(a.lensFrac, "--lens-at", "X,Y,R as fractions of the image size", 3, 3);
    if (!(lf[2] > 0 && lf[2] < 1))
      throw InputError("", "--lens-at", "expected X,Y,R as fractions of the image size, got '" + a.lensFrac + "'");
    o.lensX = lf[0], o.lensY = lf[1], o.lensR = lf[2];
  }
  o.ctView = {viewOf(a.ctView, "--ct-view"), a.ctAzimuth, a.ctElevation};
  o.mriView = {viewOf(a.mriView, "--mri-view"), a.mriAzimuth, a.mriElevation};
  o.outline = !a.noOutline;
  o.threads = ctx.threads;
  o.memoryCap = a.memCapGiB != 0 ? scene::memoryCapBytes(a.memCapGiB) : 0;  // 0: none given
  // Every input is checked before the first figure is written, so a wrong path does not leave
  // half a page behind.
  for (auto [path, field] :
       {std::pair{&a.ct, "--ct"}, std::pair{&a.mri, "--mri"}, std::pair{&a.labels, "--labels"}})
    if (!path->empty() && !fs::exists(*path)) throw InputError(*path, field, "no such file or folder");
  // "layerlens figures: ..." lines and the progress bar through the run's reporter.
  const Sinks sinks = ctx.sinks();
  const report::FigureScan ct = report::readFigureCt(a.ct, o.memoryCap, sinks);
  const report::LayeredScan mri = report::readFigureMri(a.mri, a.labels, ctx.threads, o.memoryCap, sinks);
  sinks.info(mri.how);
  report::writeFigures(ct, mri, o, a.out, sinks);
  return 0;
}

}  // namespace

void addFiguresCommand(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<FiguresArgs>();
  auto* sub = app.add_subcommand(
      "figures", "The paper's Fig. 6 (CT) and Fig. 7 (MRI) lens figures, PNGs + contact sheet");
  sub->add_option("--ct", a->ct, "Head CT (HU)")->required();
  sub->add_option("--mri", a->mri, "Layered MRI (layerlens mri folder, layers file + layers.json) or a T1")
      ->required();
  sub->add_option("--labels", a->labels,
                  "Label map for --mri (1 CSF, 2 GM, 3 WM): band-remap instead of segmenting");
  sub->add_option("-o,--output", a->out, "Output folder")->required();
  sub->add_option("--size", a->size, "Image size in pixels: N or NxN (square)")->capture_default_str();
  sub->add_option("--ct-view", a->ctView, "View of the CT")->capture_default_str();
  sub->add_option("--mri-view", a->mriView, "View of the MRI")->capture_default_str();
  sub->add_option("--ct-azimuth", a->ctAzimuth, "Degrees")->capture_default_str();
  sub->add_option("--mri-azimuth", a->mriAzimuth, "Degrees")->capture_default_str();
  sub->add_option("--ct-elevation", a->ctElevation, "Degrees")->capture_default_str();
  sub->add_option("--mri-elevation", a->mriElevation, "Degrees")->capture_default_str();
  sub->add_option("--lens-at", a->lensFrac, "Lens X,Y,R as fractions of the image size")
      ->capture_default_str();
  sub->add_flag("--no-outline", a->noOutline, "Do not draw the lens outline");
  scene::addMemoryCapOption(*sub, a->memCapGiB);
  sub->callback([a, &ctx] { ctx.run = [a, &ctx] { return runFigures(*a, ctx); }; });
}

}  // namespace ll::cli
