#include "report/mri_eval.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/memory_budget.hpp"
#include "io/png.hpp"
#include "io/volume_io.hpp"
#include "mri/brain_extraction.hpp"
#include "mri/footprint.hpp"
#include "mri/metrics.hpp"
#include "mri/morphology.hpp"
#include "mri/qc_image.hpp"

namespace ll::report {

namespace fs = std::filesystem;

namespace {

// User + system CPU time of this process (all threads): wall time alone is meaningless on a
// shared machine.
double processCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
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

std::string replaced(std::string s, const std::string& key, const std::string& value) {
  for (std::size_t p = s.find(key); p != std::string::npos; p = s.find(key, p + value.size()))
    s.replace(p, key.size(), value);
  return s;
}

void sameGrid(const Volume& a, const Volume& b, const std::string& what) {
  if (!(a.dims() == b.dims())) throw InputError(what, "dims", "reference is not on the input's grid");
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      if (std::fabs(a.worldFromVoxel().m[r][c] - b.worldFromVoxel().m[r][c]) > 1e-2)
        throw InputError(what, "worldFromVoxel", "reference geometry differs from the input's");
}

// The measured values of one case, by metric name; rows are emitted in the spec's order.
struct Measured {
  std::map<std::string, double> number;
  std::map<std::string, std::string> text;
  std::vector<mri::StageTime> stages;  // stage_seconds
};

class Runner {
 public:
  Runner(const EvalOptions& o, EvalTable& t, const Sinks& s) : o_(o), table_(t), sinks_(s) {}

  void run(const EvalCase& c, mri::BiasMethod bias, const std::string& tag) {
    if (!c.title.empty()) sinks_.info(c.title + tag);
    held_ = 0;
    Measured m;
    if (c.kind == "skullstrip")
      skullstrip(c, m);
    else if (c.kind == "segmentation")
      segmentation(c, bias, m);
    else if (c.kind == "priors")
      priors(c, bias, m);
    else if (c.kind == "pipeline")
      pipeline(c, bias, m);
    else
      LL_CHECK(!"unknown case kind");
    for (const EvalRowSpec& r : c.rows) {
      const std::string label = replaced(r.label, "{threads}", std::to_string(o_.threads)) + tag;
      if (r.metric == "stage_seconds") {
        for (const auto& s : m.stages)
          emit(table_.add(replaced(label, "{stage}", s.stage), r.target, s.seconds, r.digits));
      } else if (auto t = m.text.find(r.metric); t != m.text.end()) {
        table_.info(label, t->second);
      } else {
        emit(table_.add(label, r.target, m.number.at(r.metric), r.digits));
      }
    }
  }

 private:
  void emit(const EvalRow& r) const { sinks_.info("  " + r.metric + " = " + r.measured); }

  // The cap less what the case holds already, less `besides` (at least 1: a cap of 0 is none).
  std::uint64_t capLeft(std::uint64_t besides = 0) const {
    const std::uint64_t used = held_ + besides;
    return o_.memoryCap > used ? o_.memoryCap - used : 1;
  }

  // Each volume of a case is read within what the ones before it left of the cap.
  Volume read(const EvalCase& c, const std::string& role) const {
    const fs::path p = o_.data / c.files.at(role);
    if (!fs::exists(p))
      throw InputError(p.string(), "", "missing evaluation file (is --data the shared data folder?)");
    io::ReadOptions ro;
    ro.memoryCap = capLeft();
    Volume v = io::readVolume(p, ro);
    held_ += v.byteSize();
    return v;
  }
  std::string fileName(const EvalCase& c, const std::string& role) const {
    return fs::path(c.files.at(role)).filename().string();
  }

  fs::path qc(const EvalCase& c, const mri::FloatGrid& img, const mri::MaskGrid& mask,
              const mri::MaskGrid& labels, const Volume& like) const {
    if (c.qc.empty()) return {};
    fs::create_directories(o_.out);
    const fs::path p = o_.out / c.qc;
    io::writePng(mri::makeQcImage(img, mask, labels, like.worldFromVoxel()), p);
    sinks_.info("  wrote " + p.string());
    return p;
  }

  // input: the volume the pipeline runs on, which its footprint counts (the case's other volumes
  // take their share of the cap).
  mri::PipelineOptions pipelineOptions(mri::BiasMethod bias, const Volume& input) const {
    mri::PipelineOptions po;
    po.threads = o_.threads;
    po.bias = bias;
    po.memoryCap = held_ > input.byteSize() ? capLeft() + input.byteSize() : o_.memoryCap;
    return po;
  }

  void skullstrip(const EvalCase& c, Measured& m) const {
    const Volume head = read(c, "head");
    // Extraction is the pipeline's first stage: its footprint (without a bias stage) bounds it.
    mri::PipelineOptions bound = pipelineOptions(mri::BiasMethod::None, head);
    checkMemoryCap(mri::pipelineFootprint(head.dims(), bound), bound.memoryCap,
                   "brain extraction (bounded by the MRI pipeline's footprint)",
                   fileName(c, "head"));
    mri::BrainExtractionOptions eo = bound.extraction;
    eo.threads = o_.threads;
    mri::FloatGrid g = mri::toFloatGrid(head);
    for (auto& x : g.v)
      if (!(x > 0)) x = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = mri::extractBrain(g, mri::superiorInGridMm(head.worldFromVoxel()), eo, sinks_);
    m.number["seconds"] = seconds(t0);
    if (c.files.count("reference")) {
      const Volume ref = read(c, "reference");
      sameGrid(head, ref, fileName(c, "reference"));
      const mri::MaskGrid raw = mri::maskAbove(ref, c.params.at("reference_threshold"));
      const mri::MaskGrid cmp = c.params.at("fill_holes") != 0 ? mri::fillHoles(raw) : raw;
      m.number["dice"] = mri::dice(r.mask, cmp);
      m.number["dice_raw"] = mri::dice(r.mask, raw);
      const auto sd = mri::surfaceDistance(r.mask, cmp);
      const double vs = (head.spacing().x + head.spacing().y + head.spacing().z) / 3.0;
      m.number["p95_surface_mm"] = sd.p95Mm;
      m.number["mean_surface_mm"] = sd.meanMm;
      m.number["p95_surface_voxels"] = sd.p95Mm / vs;
      m.number["mean_surface_voxels"] = sd.meanMm / vs;
    }
    std::int64_t n = 0;
    for (auto x : r.mask.v) n += x;
    char b[64];
    std::snprintf(b, sizeof b, "%.0f mL", double(n) * r.mask.voxelVolumeMm3() / 1000.0);
    const fs::path q = c.qc.empty() ? fs::path() : o_.out / c.qc;
    m.text["brain_volume_ml"] =
        b + (q.empty() ? std::string() : ", QC: " + q.string()) + (c.note.empty() ? "" : " " + c.note);
    qc(c, mri::toFloatGrid(head), r.mask, {}, head);
  }

  mri::PipelineResult segmentOn(const Volume& brain, const mri::MaskGrid& mask, mri::BiasMethod bias) const {
    mri::PipelineOptions po = pipelineOptions(bias, brain);
    po.mask = mask;
    return mri::runPipeline(mri::toFloatGrid(brain), brain.worldFromVoxel(), po, sinks_);
  }

  void segmentation(const EvalCase& c, mri::BiasMethod bias, Measured& m) const {
    const Volume brain = read(c, "brain");
    const Volume mask = read(c, "mask");
    const Volume seg = read(c, "seg");
    sameGrid(brain, mask, fileName(c, "mask"));
    sameGrid(brain, seg, fileName(c, "seg"));
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = segmentOn(brain, mri::maskAbove(mask, c.params.at("mask_threshold")), bias);
    m.number["seconds"] = seconds(t0);
    const mri::MaskGrid ref = mri::labelMapOf(seg);
    const char* names[] = {"", "csf", "gm", "wm"};
    for (int l = 1; l <= 3; ++l)
      m.number[std::string("dice_seg_") + names[l]] =
          mri::diceLabel(r.segmentation.labels, ref, std::uint8_t(l));
    // FAST writes two hard label maps: seg (its MRF posterior) and pveseg (the argmax of its
    // partial volumes). Ours are a PVE argmax, so pveseg is the like-for-like comparison; FAST's
    // own seg vs pveseg is the agreement ceiling.
    if (c.files.count("pveseg")) {
      const Volume pveseg = read(c, "pveseg");
      sameGrid(brain, pveseg, fileName(c, "pveseg"));
      const mri::MaskGrid pref = mri::labelMapOf(pveseg);
      for (int l = 1; l <= 3; ++l) {
        m.number[std::string("dice_pveseg_") + names[l]] =
            mri::diceLabel(r.segmentation.labels, pref, std::uint8_t(l));
        m.number[std::string("seg_vs_pveseg_") + names[l]] = mri::diceLabel(ref, pref, std::uint8_t(l));
      }
    }
    const double vox = r.mask.voxelVolumeMm3() / 1000.0;
    double v[3]{};
    for (int k = 0; k < 3 && k < int(r.segmentation.pve.size()); ++k)
      for (float x : r.segmentation.pve[std::size_t(k)].v) v[k] += x * vox;
    char b[96];
    std::snprintf(b, sizeof b, "%.0f / %.0f / %.0f", v[0], v[1], v[2]);
    m.text["pve_volumes_ml"] = b + (c.note.empty() ? std::string() : " " + c.note);
    qc(c, r.biasCorrected, r.mask, r.segmentation.labels, brain);
  }

  void priors(const EvalCase& c, mri::BiasMethod bias, Measured& m) const {
    const Volume t1 = read(c, "t1");
    const Volume gm = read(c, "gm");
    const Volume wm = read(c, "wm");
    sameGrid(t1, gm, fileName(c, "gm"));
    sameGrid(t1, wm, fileName(c, "wm"));
    const auto r = segmentOn(t1, mri::fillHoles(mri::maskAbove(t1, 0.0)), bias);
    // Priors are stored as probability * 255 (uint8): threshold 0.5 is 127.5.
    const double thr = c.params.at("prior_threshold");
    const mri::MaskGrid g = mri::maskAbove(gm, thr), w = mri::maskAbove(wm, thr);
    mri::MaskGrid lg = mri::MaskGrid::like(g), lw = mri::MaskGrid::like(g);
    for (std::int64_t n = 0; n < g.size(); ++n) {
      lg[n] = r.segmentation.labels[n] == 2;
      lw[n] = r.segmentation.labels[n] == 3;
    }
    m.number["dice_gm"] = mri::dice(lg, g);
    m.number["dice_wm"] = mri::dice(lw, w);
    qc(c, r.biasCorrected, r.mask, r.segmentation.labels, t1);
  }

  void pipeline(const EvalCase& c, mri::BiasMethod bias, Measured& m) const {
    const Volume head = read(c, "head");
    const std::string load0 = loadAverage();
    const double cpu0 = processCpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = mri::runPipeline(mri::toFloatGrid(head), head.worldFromVoxel(), pipelineOptions(bias, head), sinks_);
    m.number["wall_seconds"] = seconds(t0);
    m.number["cpu_seconds"] = processCpuSeconds() - cpu0;
    m.stages = r.times;
    m.text["load_average"] = load0 + " / " + loadAverage();
    qc(c, r.biasCorrected, r.mask, r.segmentation.labels, head);
  }

  const EvalOptions& o_;
  EvalTable& table_;
  const Sinks& sinks_;
  mutable std::uint64_t held_ = 0;  // bytes of the volumes the current case has read
};

}  // namespace

void runEval(const EvalSpec& spec, const std::string& suite, const EvalOptions& o, EvalTable& table,
             const Sinks& sinks) {
  std::vector<const EvalSuite*> run;
  if (suite == "all") {
    for (const auto& n : spec.all) run.push_back(spec.find(n));
  } else if (const EvalSuite* s = spec.find(suite)) {
    run.push_back(s);
  } else {
    std::string names;
    for (const auto& n : spec.names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError("", "suite",
                     "expected one of " + names + " (from " + spec.file.string() + "), got '" + suite + "'");
  }
  const mri::BiasMethod base = o.bias.value_or(mri::PipelineOptions{}.bias);
  Runner runner(o, table, sinks);
  for (const EvalSuite* s : run) {
    if (!s->description.empty()) sinks.info(s->description);
    if (s->biasMethods.empty()) {
      for (const auto& c : s->cases) runner.run(c, base, "");
      continue;
    }
    for (const auto& name : s->biasMethods) {
      const mri::BiasMethod b = *mri::parseBiasMethod(name);
      for (const auto& c : s->cases) runner.run(c, b, std::string(" [") + mri::biasMethodName(b) + "]");
    }
  }
}

}  // namespace ll::report
