// `layerlens figures --ct CT --mri LAYERED_OR_T1 -o DIR`: the paper's Fig. 6 and Fig. 7 on real
// scans (docs/lens.md). The figures, contact sheet and page are report::writeFigures; this file
// reads the options and the two inputs.
//
// The MRI input is a layered volume (a `layerlens mri` output folder, a layers file with its
// layers.json beside it, or any volume whose values lie in the 12-bit bands), or a T1: then the
// MRI pipeline (ll::mri) makes the layered volume first; if that fails the T1 is shown with
// mri-t1 and the page says so. --labels SEG band-remaps --mri's intensities by an existing label
// map (FAST: 1 CSF, 2 GM, 3 WM) instead of segmenting.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "app/cli/cli_lens_options.hpp"
#include "app/cli/commands.hpp"
#include "core/error.hpp"
#include "scene/input.hpp"
#include "scene/parse.hpp"
#include "core/names.hpp"
#include "io/volume_io.hpp"
#include "mri/bands.hpp"
#include "mri/outputs.hpp"
#include "mri/pipeline.hpp"
#include "report/figures.hpp"
#include "transfer/tf_io.hpp"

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
};

// The view names of every command (the table beside the enum, render/kernel/camera_setup.hpp).
render::NamedView viewOf(const std::string& s, const char* field) { return parseName(render::kNamedViewNames, s, field); }

// The two inputs: --ct with ct-head; --mri (+ --labels) as a layered volume with its TF, made
// by the MRI pipeline from a T1 when it is not layered. The one place that turns the figure
// inputs' paths into volumes and TFs.
std::pair<report::FigureScan, report::LayeredScan> readInputs(const FiguresArgs& a, const Context& ctx,
                                                              const Sinks& sinks) {
  report::FigureScan ct;
  sinks.info("reading " + a.ct);
  ct.source = a.ct;
  // Through the input resolver, as every command reads its input (a file or a DICOM folder);
  // Fig. 6 needs the ct-head bands (bone, muscle, skin) whatever the default would be.
  const scene::ResolvedInput ctIn = scene::resolveInput(a.ct, {}, "ct-head");
  if (ctIn.modality != scene::Modality::Ct)
    sinks.warn(a.ct + " does not look like a CT in Hounsfield units; Fig. 6 uses ct-head anyway");
  ct.volume = ctIn.volume;
  ct.tf = ctIn.tf;

  report::LayeredScan m;
  sinks.info("reading " + a.mri);
  m.source = a.mri;
  // The resolver reads a file, a DICOM folder, a `layerlens mri` folder or layers.nii.gz with
  // the layers.json beside it (its bands).
  const scene::InputVolume mriIn = scene::readInput(a.mri);
  const fs::path p = mriIn.volumePath;
  const std::optional<mri::LayersInfo> layers = a.labels.empty() ? mriIn.layers : std::nullopt;
  const Volume& v = *mriIn.volume;
  const mri::BandSet bands;
  m.tf = loadTransferFunction("mri-layers");
  m.layered = true;
  if (!a.labels.empty()) {
    m.volume = std::make_shared<const Volume>(mri::layerByLabels(v, io::readVolume(a.labels), bands));
    m.how = "layered volume: the intensities of " + p.filename().string() +
            " band-remapped by the labels of " + fs::path(a.labels).filename().string() +
            " (no segmentation run)";
  } else if (layers) {
    m.tf = scene::fitTransferFunctionToBands(loadTransferFunction(layers->tfPreset), layers->bands);
    m.volume = mriIn.volume;
    m.how =
        "layered volume " + p.filename().string() + " (bands from " + layers->json.filename().string() + ")";
  } else if (mri::looksLayered(v, bands)) {
    m.volume = mriIn.volume;
    m.how = "layered volume " + p.filename().string();
  } else {
    sinks.info(
        "the MRI is not layered: running the MRI pipeline (brain extraction, bias, segmentation, bands)");
    try {
      const auto t0 = std::chrono::steady_clock::now();
      mri::PipelineOptions po;
      po.threads = ctx.threads;
      m.volume = std::make_shared<const Volume>(mri::layerT1(v, po, ctx.sinks()));
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.1f s",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      m.how = "T1 " + p.filename().string() + " layered by the MRI pipeline (" + buf + ")";
    } catch (const std::exception& e) {
      sinks.warn(std::string("the MRI pipeline failed (") + e.what() +
                 "); showing the T1 with mri-t1 instead");
      m.volume = mriIn.volume;
      m.tf = resolveUnits(loadTransferFunction("mri-t1"), *m.volume);
      m.layered = false;
      m.how = std::string("WARNING: the MRI pipeline failed (") + e.what() +
              "); the raw T1 is shown with mri-t1, " + "so Fig. 7 shows its bands, not CSF/GM/WM";
    }
  }
  if (m.layered) m.labelBands = labelBandsFor("labels", m.tf);
  return {std::move(ct), std::move(m)};
}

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
  // Every input is checked before the first figure is written, so a wrong path does not leave
  // half a page behind.
  for (auto [path, field] :
       {std::pair{&a.ct, "--ct"}, std::pair{&a.mri, "--mri"}, std::pair{&a.labels, "--labels"}})
    if (!path->empty() && !fs::exists(*path)) throw InputError(*path, field, "no such file or folder");
  // "layerlens figures: ..." lines and the progress bar through the run's reporter.
  const Sinks sinks = ctx.sinks();
  auto [ct, mri] = readInputs(a, ctx, sinks);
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
  sub->callback([a, &ctx] { ctx.run = [a, &ctx] { return runFigures(*a, ctx); }; });
}

}  // namespace ll::cli
