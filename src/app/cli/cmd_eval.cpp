// `layerlens eval skullstrip|tissue|bias|speed|all --data DIR`: scores the MRI pipeline on the
// shared reference scans and prints metric / target / measured (docs/mri.md).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/commands.hpp"
#include "core/error.hpp"
#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "mri/brain_extraction.hpp"
#include "mri/metrics.hpp"
#include "mri/morphology.hpp"
#include "mri/pipeline.hpp"
#include "mri/qc_image.hpp"

namespace ll::cli {
namespace {

namespace fs = std::filesystem;

struct EvalArgs {
  std::string what = "all", data, out = "eval-mri", bias;
  int threads = -1;
};

struct Row {
  std::string metric, target, measured;
  int pass = -1;  // -1 no target, 0 fail, 1 pass
};

struct Table {
  std::vector<Row> rows;
  void add(std::string m, std::string t, double v, int prec, bool pass) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", prec, v);
    rows.push_back({std::move(m), std::move(t), b, pass ? 1 : 0});
    std::fprintf(stderr, "  %s = %s\n", rows.back().metric.c_str(), b);
  }
  // A measured number without a target (the "ok" column stays empty).
  void report(std::string m, double v, int prec) {
    add(std::move(m), "(report)", v, prec, true);
    rows.back().pass = -1;
  }
  void info(std::string m, std::string v) { rows.push_back({std::move(m), "-", std::move(v), -1}); }
  void print() const {
    std::printf("| metric | target | measured | ok |\n|---|---|---|---|\n");
    for (const Row& r : rows)
      std::printf("| %s | %s | %s | %s |\n", r.metric.c_str(), r.target.c_str(), r.measured.c_str(),
                  r.pass < 0 ? "" : (r.pass ? "yes" : "**no**"));
  }
  bool allPass() const {
    for (const Row& r : rows)
      if (r.pass == 0) return false;
    return true;
  }
};

// FAST-style integer labels (0 background, 1 CSF, 2 GM, 3 WM) stored in any voxel type.
mri::MaskGrid labelMap(const Volume& v) {
  mri::FloatGrid g = mri::toFloatGrid(v);
  mri::MaskGrid m = mri::MaskGrid::like(g);
  for (std::int64_t n = 0; n < g.size(); ++n) m[n] = std::uint8_t(std::lround(std::clamp(g[n], 0.f, 255.f)));
  return m;
}

mri::MaskGrid toMask(const Volume& v, double threshold) {
  mri::FloatGrid g = mri::toFloatGrid(v);
  mri::MaskGrid m = mri::MaskGrid::like(g);
  for (std::int64_t n = 0; n < g.size(); ++n) m[n] = g[n] > threshold ? 1 : 0;
  return m;
}

void sameGrid(const Volume& a, const Volume& b, const std::string& what) {
  if (!(a.dims() == b.dims())) throw InputError(what, "dims", "reference is not on the input's grid");
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      if (std::fabs(a.worldFromVoxel().m[r][c] - b.worldFromVoxel().m[r][c]) > 1e-2)
        throw InputError(what, "worldFromVoxel", "reference geometry differs from the input's");
}

// User + system CPU time of this process (all threads): wall time alone is meaningless on a
// shared machine.
double processCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// The first three fields of /proc/loadavg ("?" where there is none).
std::string loadAverage() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return "?";
  double a = 0, b = 0, c = 0;
  const int n = std::fscanf(f, "%lf %lf %lf", &a, &b, &c);
  std::fclose(f);
  if (n != 3) return "?";
  char t[64];
  std::snprintf(t, sizeof t, "%.2f %.2f %.2f", a, b, c);
  return t;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Evaluator {
  fs::path data, out;
  int threads = 0;
  mri::PipelineOptions base;
  Table table;
  Sinks sinks;  // progress of the long stages (the command's reporter)

  Volume read(const std::string& rel) {
    fs::path p = data / rel;
    if (!fs::exists(p)) throw InputError(p.string(), "", "missing evaluation file (is --data the shared data folder?)");
    return io::readVolume(p);
  }
  void qc(const mri::FloatGrid& img, const mri::MaskGrid& mask, const mri::MaskGrid& labels, const Volume& like,
          const std::string& name) {
    fs::create_directories(out);
    io::writePng(mri::makeQcImage(img, mask, labels, like.worldFromVoxel()), out / name);
    std::fprintf(stderr, "  wrote %s\n", (out / name).string().c_str());
  }
  mri::BrainExtractionResult bet(const Volume& head) {
    mri::BrainExtractionOptions o = base.extraction;
    o.threads = threads;
    mri::FloatGrid g = mri::toFloatGrid(head);
    for (auto& x : g.v) if (!(x > 0)) x = 0;
    return mri::extractBrain(g, mri::superiorInGridMm(head.worldFromVoxel()), o, sinks);
  }

  void skullstrip() {
    std::fprintf(stderr, "skull stripping: MNI152 2 mm\n");
    {
      Volume head = read("groundtruth/skullstrip/mni152_t1_2mm_head.nii.gz");
      Volume ref = read("groundtruth/skullstrip/mni152_t1_2mm_brain_mask.nii.gz");
      sameGrid(head, ref, "mni152_t1_2mm_brain_mask.nii.gz");
      auto t0 = std::chrono::steady_clock::now();
      auto r = bet(head);
      const double s = seconds(t0);
      mri::MaskGrid raw = toMask(ref, 0.5), filled = mri::fillHoles(raw);
      const double vs = (head.spacing().x + head.spacing().y + head.spacing().z) / 3.0;
      table.add("MNI152 2 mm: Dice vs FSL mask, holes filled", ">= 0.95", mri::dice(r.mask, filled), 4,
                mri::dice(r.mask, filled) >= 0.95);
      table.report("MNI152 2 mm: Dice vs FSL mask, raw", mri::dice(r.mask, raw), 4);
      auto sd = mri::surfaceDistance(r.mask, filled);
      table.add("MNI152 2 mm: 95th pct surface distance (voxels)", "<= 2", sd.p95Mm / vs, 2, sd.p95Mm / vs <= 2.0);
      table.report("MNI152 2 mm: mean surface distance (voxels)", sd.meanMm / vs, 2);
      table.report("MNI152 2 mm: extraction time (s)", s, 2);
      qc(mri::toFloatGrid(head), r.mask, {}, head, "qc_mni152_2mm.png");
    }
    std::fprintf(stderr, "skull stripping: Colin27 1 mm\n");
    {
      Volume head = read("mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz");
      Volume ref = read("groundtruth/skullstrip/colin27_ch2bet_brain.nii.gz");
      sameGrid(head, ref, "colin27_ch2bet_brain.nii.gz");
      auto t0 = std::chrono::steady_clock::now();
      auto r = bet(head);
      const double s = seconds(t0);
      mri::MaskGrid m = toMask(ref, 0.0);
      table.add("Colin27 1 mm: Dice vs BET (ch2bet > 0)", ">= 0.95", mri::dice(r.mask, m), 4, mri::dice(r.mask, m) >= 0.95);
      auto sd = mri::surfaceDistance(r.mask, m);
      table.report("Colin27 1 mm: 95th pct surface distance (voxels = mm)", sd.p95Mm, 2);
      table.report("Colin27 1 mm: mean surface distance (voxels = mm)", sd.meanMm, 2);
      table.report("Colin27 1 mm: extraction time (s)", s, 2);
      qc(mri::toFloatGrid(head), r.mask, {}, head, "qc_colin27.png");
    }
    std::fprintf(stderr, "skull stripping: chris_t1 0.88 mm (look at the QC picture)\n");
    {
      Volume head = read("mri/chris_t1_head_with_skull.nii.gz");
      auto r = bet(head);
      std::int64_t n = 0;
      for (auto x : r.mask.v) n += x;
      char b[64];
      std::snprintf(b, sizeof b, "%.0f mL, QC: %s", double(n) * r.mask.voxelVolumeMm3() / 1000.0,
                    (out / "qc_chris_t1.png").string().c_str());
      table.info("chris_t1 0.88 mm: brain volume", b);
      qc(mri::toFloatGrid(head), r.mask, {}, head, "qc_chris_t1.png");
    }
  }

  mri::PipelineResult segmentOn(const Volume& brain, const mri::MaskGrid& mask, mri::BiasMethod bias) {
    mri::PipelineOptions o = base;
    o.threads = threads;
    o.mask = mask;
    o.bias = bias;
    return mri::runPipeline(mri::toFloatGrid(brain), brain.worldFromVoxel(), o, sinks);
  }

  void tissueFast(mri::BiasMethod bias, const std::string& tag, bool withTargets) {
    Volume brain = read("groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain.nii.gz");
    Volume mask = read("groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_Mask.nii.gz");
    Volume seg = read("groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_seg.nii.gz");
    sameGrid(brain, seg, "MNI152_T1_2mm_Brain_FAST_seg.nii.gz");
    auto t0 = std::chrono::steady_clock::now();
    auto r = segmentOn(brain, toMask(mask, 0.5), bias);
    const double s = seconds(t0);
    const mri::MaskGrid ref = labelMap(seg);
    const char* names[] = {"", "CSF", "GM", "WM"};
    const double targets[] = {0, 0.80, 0.90, 0.90};
    for (int l = 1; l <= 3; ++l) {
      double d = mri::diceLabel(r.segmentation.labels, ref, std::uint8_t(l));
      std::string m = "MNI152 2 mm FAST input" + tag + ": Dice " + names[l] + " vs FAST seg";
      char t[16];
      std::snprintf(t, sizeof t, ">= %.2f", targets[l]);
      if (withTargets)
        table.add(m, t, d, 4, d >= targets[l]);
      else
        table.report(m, d, 4);
    }
    if (withTargets) {
      // FAST writes two hard label maps: seg (its MRF posterior) and pveseg (the argmax of its
      // partial volumes). Ours are a PVE argmax, so pveseg is the like-for-like comparison;
      // the target is scored against seg. FAST's own seg vs pveseg is the agreement ceiling.
      Volume pveseg = read("groundtruth/tissue/mni152_2mm_fast/MNI152_T1_2mm_Brain_FAST_pveseg.nii.gz");
      sameGrid(brain, pveseg, "MNI152_T1_2mm_Brain_FAST_pveseg.nii.gz");
      const mri::MaskGrid pref = labelMap(pveseg);
      for (int l = 1; l <= 3; ++l)
        table.report(std::string("MNI152 2 mm FAST input: Dice ") + names[l] + " vs FAST pveseg",
                     mri::diceLabel(r.segmentation.labels, pref, std::uint8_t(l)), 4);
      for (int l = 1; l <= 3; ++l)
        table.report(std::string("FAST's own seg vs its pveseg: Dice ") + names[l], mri::diceLabel(ref, pref, std::uint8_t(l)), 4);
      const double vox = r.mask.voxelVolumeMm3() / 1000.0;
      char b[96];
      double v[3]{};
      for (int k = 0; k < 3; ++k)
        for (float x : r.segmentation.pve[std::size_t(k)].v) v[k] += x * vox;
      std::snprintf(b, sizeof b, "%.0f / %.0f / %.0f (FAST: 435 / 841 / 822)", v[0], v[1], v[2]);
      table.info("MNI152 2 mm: PVE volumes CSF / GM / WM (mL)", b);
      table.report("MNI152 2 mm: segmentation time (s)", s, 2);
      qc(r.biasCorrected, r.mask, r.segmentation.labels, brain, "qc_mni152_2mm_fast_seg.png");
    }
  }

  void tissueIcbm(mri::BiasMethod bias) {
    Volume t1 = read("groundtruth/tissue/icbm2009a_sym_priors/mni_icbm152_t1_tal_nlin_sym_09a_converted.nii.gz");
    Volume gm = read("groundtruth/tissue/icbm2009a_sym_priors/mni_icbm152_gm_tal_nlin_sym_09a_converted.nii.gz");
    Volume wm = read("groundtruth/tissue/icbm2009a_sym_priors/mni_icbm152_wm_tal_nlin_sym_09a_converted.nii.gz");
    sameGrid(t1, gm, "mni_icbm152_gm_tal_nlin_sym_09a_converted.nii.gz");
    auto r = segmentOn(t1, mri::fillHoles(toMask(t1, 0.0)), bias);
    // Priors are stored as probability * 255 (uint8): threshold 0.5 is 127.5.
    mri::MaskGrid g = toMask(gm, 127.5), w = toMask(wm, 127.5);
    mri::MaskGrid lg = mri::MaskGrid::like(g), lw = mri::MaskGrid::like(g);
    for (std::int64_t n = 0; n < g.size(); ++n) {
      lg[n] = r.segmentation.labels[n] == 2;
      lw[n] = r.segmentation.labels[n] == 3;
    }
    table.report("ICBM 2009a: Dice GM vs prior > 0.5", mri::dice(lg, g), 4);
    table.report("ICBM 2009a: Dice WM vs prior > 0.5", mri::dice(lw, w), 4);
    qc(r.biasCorrected, r.mask, r.segmentation.labels, t1, "qc_icbm2009a_seg.png");
  }

  void speed() {
    Volume head = read("mri/colin27_ch2_t1_1mm_head_with_skull.nii.gz");
    mri::PipelineOptions o = base;
    o.threads = threads;
    const std::string load0 = loadAverage();
    const double cpu0 = processCpuSeconds();
    auto t0 = std::chrono::steady_clock::now();
    auto r = mri::runPipeline(mri::toFloatGrid(head), head.worldFromVoxel(), o, sinks);
    const double total = seconds(t0), cpu = processCpuSeconds() - cpu0;
    for (const auto& s : r.times) table.report("Colin27 pipeline: " + s.stage + " (s)", s.seconds, 2);
    table.add("Colin27 pipeline: total wall (s), threads=" + std::to_string(threads), "<= 60", total, 2, total <= 60.0);
    table.report("Colin27 pipeline: process CPU (s)", cpu, 2);
    table.info("load average (1/5/15 min) before / after", load0 + " / " + loadAverage());
    qc(r.biasCorrected, r.mask, r.segmentation.labels, head, "qc_colin27_pipeline.png");
  }
};

int runEval(const EvalArgs& a, const Context& ctx) {
  Evaluator e;
  e.data = a.data;
  e.out = a.out;
  e.threads = a.threads >= 0 ? a.threads : ctx.threads;
  e.sinks = ctx.sinks();
  if (!a.bias.empty()) {
    auto b = mri::parseBiasMethod(a.bias);
    if (!b) throw InputError("", "--bias", "expected inloop, n4, both or none");
    e.base.bias = *b;
  }
  const bool all = a.what == "all";
  if (all || a.what == "skullstrip") e.skullstrip();
  if (all || a.what == "tissue") {
    std::fprintf(stderr, "tissue: MNI152 2 mm FAST input, ICBM 2009a\n");
    e.tissueFast(e.base.bias, "", true);
    e.tissueIcbm(e.base.bias);
  }
  if (a.what == "bias") {
    std::fprintf(stderr, "bias field methods on the MNI152 2 mm FAST input and ICBM 2009a\n");
    for (auto m : {mri::BiasMethod::None, mri::BiasMethod::InLoop, mri::BiasMethod::N4, mri::BiasMethod::Both}) {
      e.tissueFast(m, std::string(" [") + mri::biasMethodName(m) + "]", false);
      auto before = e.table.rows.size();
      e.tissueIcbm(m);
      for (auto i = before; i < e.table.rows.size(); ++i) e.table.rows[i].metric += std::string(" [") + mri::biasMethodName(m) + "]";
    }
  }
  if (all || a.what == "speed") {
    std::fprintf(stderr, "speed: whole pipeline on Colin27\n");
    e.speed();
  }
  e.table.print();
  return e.table.allPass() ? 0 : 1;
}

}  // namespace

void addEvalCommand(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<EvalArgs>();
  auto* sub = app.add_subcommand("eval", "Score the MRI pipeline on the shared reference scans (metric / target / measured)");
  sub->add_option("what", a->what, "skullstrip, tissue, bias (compare bias-field methods), speed or all")
      ->check(CLI::IsMember({"skullstrip", "tissue", "bias", "speed", "all"}))
      ->capture_default_str();
  sub->add_option("--data", a->data, "The shared data folder (holds groundtruth/ and mri/)")->required();
  sub->add_option("-o,--out", a->out, "Folder for the QC pictures")->capture_default_str();
  sub->add_option("--bias", a->bias, "Bias method for skullstrip/tissue/speed (default: the pipeline's)");
  sub->add_option("--threads", a->threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  sub->callback([a, &ctx] { ctx.run = [a, &ctx] { return runEval(*a, ctx); }; });
}

}  // namespace ll::cli
