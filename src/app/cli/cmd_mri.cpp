// `layerlens mri T1 -o OUTDIR`: T1 head MRI -> brain mask, tissues, partial volumes, bias-
// corrected image, layered 12-bit volume + layers.json and a QC picture (docs/mri.md).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "app/cli/commands.hpp"
#include "core/error.hpp"
#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "mri/input_check.hpp"
#include "scene/input.hpp"
#include "scene/parse.hpp"
#include "scene/read_options_cli.hpp"
#include "mri/outputs.hpp"
#include "mri/pipeline.hpp"

namespace ll::cli {
namespace {

struct MriArgs {
  std::string input, outDir, centre, mask, bias = "n4", csf = "1,1892", gm = "1900,3013", wm = "3020,4095";
  std::string percentiles = "0.5,99.5";
  double f = 0.5, g = 0.0, beta = 0.1, biasFwhm = 20.0;
  bool skipExtraction = false, noQc = false;
  int classes = 3, threads = -1, iterations = 15;
  scene::ReadCliOptions read;
};

Vec3 parseCentre(const std::string& text) {
  const std::vector<double> c = scene::parseNumberList(text, "-c", "the centre as X,Y,Z voxel indices", 3, 3);
  return {c[0], c[1], c[2]};
}

std::pair<double, double> parsePercentiles(const std::string& text) {
  const std::vector<double> p =
      scene::parseNumberList(text, "--robust-range", "LOW,HIGH percentiles with 0 <= LOW < HIGH <= 100", 2, 2);
  if (!(p[0] >= 0 && p[0] < p[1] && p[1] <= 100))
    throw InputError("", "--robust-range", "expected LOW,HIGH percentiles with 0 <= LOW < HIGH <= 100, got '" + text + "'");
  return {p[0], p[1]};
}

int runMri(const MriArgs& a, const Context& ctx) {
  const Sinks sinks = ctx.sinks();
  mri::PipelineOptions o;
  o.threads = a.threads >= 0 ? a.threads : ctx.threads;
  o.extraction.fractionalThreshold = a.f;
  o.extraction.verticalGradient = a.g;
  if (!(a.f > 0 && a.f < 1)) throw InputError("", "-f", "expected a fractional threshold in (0, 1)");
  if (!(a.g >= -1 && a.g <= 1)) throw InputError("", "-g", "expected a vertical gradient in [-1, 1]");
  if (!a.centre.empty()) o.extraction.centreVoxel = parseCentre(a.centre);
  o.skipExtraction = a.skipExtraction;
  auto bias = mri::parseBiasMethod(a.bias);
  if (!bias) throw InputError("", "--bias", "expected one of inloop, n4, both, none; got '" + a.bias + "'");
  o.bias = *bias;
  o.segmentation.classes = a.classes;
  o.segmentation.beta = a.beta;
  o.segmentation.iterations = a.iterations;
  o.segmentation.biasFwhmMm = a.biasFwhm;
  o.bands.bands[0] = {"csf", 1, mri::parseBandLimits(a.csf, "--csf").first, mri::parseBandLimits(a.csf, "--csf").second};
  o.bands.bands[1] = {"gm", 2, mri::parseBandLimits(a.gm, "--gm").first, mri::parseBandLimits(a.gm, "--gm").second};
  o.bands.bands[2] = {"wm", 3, mri::parseBandLimits(a.wm, "--wm").first, mri::parseBandLimits(a.wm, "--wm").second};
  std::tie(o.bands.lowPercentile, o.bands.highPercentile) = parsePercentiles(a.percentiles);
  o.bands.validate();

  if (ctx.progress) ctx.progress->setPlan(mri::pipelineStages(o, true));
  sinks.report("read", 0.0);
  const io::ReadOptions ro = scene::toReadOptions(a.read);
  o.memoryCap = ro.memoryCap;
  // Through the input resolver like every command: a file or a DICOM folder, frame N of a 4-D file.
  const scene::InputVolume in = scene::readInput(a.input, ro);
  if (const std::string note = in.frameNote(); !note.empty()) sinks.info(note);
  const Volume& input = *in.volume;
  sinks.report("read", 1.0);
  mri::checkMriInput(input, a.input, sinks);
  sinks.info(a.input + ": " + std::to_string(input.dims().x) + "x" + std::to_string(input.dims().y) + "x" +
             std::to_string(input.dims().z) + " " + std::string(voxelTypeName(input.type())) + ", " +
             input.orientationCode());
  if (!a.mask.empty()) {
    io::ReadOptions mo = ro;
    mo.frame = 0;  // the mask is 3-D whatever frame of the T1 is segmented
    Volume m = io::readVolume(a.mask, mo);
    if (!(m.dims() == input.dims()))
      throw InputError(a.mask, "dims", "expected the mask on the input's grid");
    o.mask = mri::maskAbove(m, 0.5);
  }
  mri::PipelineResult r = mri::runPipeline(mri::toFloatGrid(input), input.worldFromVoxel(), o, sinks);
  const mri::OutputWriters writers{[](const Volume& v, const std::filesystem::path& p) { io::writeVolume(v, p); },
                                   [](const Image& i, const std::filesystem::path& p) { io::writePng(i, p); }};
  mri::writePipelineOutputs(a.outDir, r, input, o, a.input, !a.noQc, writers, sinks);
  sinks.info(mri::timingSummary(r) + " outputs in " + a.outDir);
  return 0;
}

}  // namespace

void addMriCommand(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<MriArgs>();
  auto* sub = app.add_subcommand("mri", "T1 head MRI -> brain mask, CSF/GM/WM, partial volumes, layered volume, QC");
  sub->add_option("T1", a->input, "T1-weighted head MRI (NIfTI, NRRD, MetaImage, DICOM folder, ...)")->required();
  sub->add_option("-o,--output,--out", a->outDir, "Output folder")->required();
  scene::addReadOptions(*sub, a->read);
  sub->add_option("-f", a->f, "Fractional intensity threshold (0..1); smaller gives a larger brain")->capture_default_str();
  sub->add_option("-g", a->g, "Vertical gradient in f (-1..1); positive: larger brain at the bottom")->capture_default_str();
  sub->add_option("-c,--centre", a->centre, "Initial brain centre X,Y,Z in voxels");
  sub->add_flag("--skip-extraction", a->skipExtraction, "Input is already a brain: mask = voxels > 0");
  sub->add_option("-m,--mask", a->mask, "Use this brain mask (on the input's grid) instead of extraction");
  sub->add_option("-n,--classes", a->classes, "Number of tissue classes (2..8; bands need 3)")->capture_default_str();
  sub->add_option("--bias", a->bias, "Bias field: n4 (ITK N4, default: segments best), inloop (FAST-style), both, none")->capture_default_str();
  sub->add_option("--bias-fwhm", a->biasFwhm, "In-loop bias field smoothing FWHM in mm (FAST -l)")->capture_default_str();
  sub->add_option("-H,--beta", a->beta, "MRF smoothness (per neighbour weight)")->capture_default_str();
  sub->add_option("--iterations", a->iterations, "EM / MRF iterations")->capture_default_str();
  sub->add_option("--csf", a->csf, "CSF band LO,HI")->capture_default_str();
  sub->add_option("--gm", a->gm, "GM band LO,HI")->capture_default_str();
  sub->add_option("--wm", a->wm, "WM band LO,HI")->capture_default_str();
  sub->add_option("--robust-range", a->percentiles, "Per-tissue input percentiles LOW,HIGH mapped onto each band")
      ->capture_default_str();
  sub->add_option("--threads", a->threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-qc", a->noQc, "Do not write qc.png");
  sub->callback([a, &ctx] { ctx.run = [a, &ctx] { return runMri(*a, ctx); }; });
}

}  // namespace ll::cli
