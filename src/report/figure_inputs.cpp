#include "report/figure_inputs.hpp"

#include <chrono>
#include <cstdio>
#include <optional>

#include "core/error.hpp"
#include "io/volume_io.hpp"
#include "mri/bands.hpp"
#include "mri/outputs.hpp"
#include "mri/pipeline.hpp"
#include "scene/input.hpp"
#include "scene/sampling.hpp"
#include "transfer/tf_io.hpp"

namespace ll::report {

namespace fs = std::filesystem;

namespace {

io::ReadOptions readOptions(std::uint64_t memoryCap) {
  io::ReadOptions ro;
  if (memoryCap > 0) ro.memoryCap = memoryCap;
  return ro;
}

}  // namespace

FigureScan readFigureCt(const fs::path& path, std::uint64_t memoryCap, const Sinks& sinks) {
  FigureScan ct;
  sinks.info("reading " + path.string());
  ct.source = path.string();
  // Fig. 6 needs the ct-head bands (bone, muscle, skin) whatever the default would be.
  const scene::ResolvedInput in = scene::resolveInput(path, readOptions(memoryCap), "ct-head");
  if (in.modality != scene::Modality::Ct)
    sinks.warn(path.string() + " does not look like a CT in Hounsfield units; Fig. 6 uses ct-head anyway");
  ct.volume = in.volume;
  ct.tf = in.tf;
  return ct;
}

LayeredScan readFigureMri(const fs::path& path, const fs::path& labels, int threads, std::uint64_t memoryCap,
                          const Sinks& sinks) {
  LayeredScan m;
  sinks.info("reading " + path.string());
  m.source = path.string();
  const io::ReadOptions ro = readOptions(memoryCap);
  const scene::InputVolume in = scene::readInput(path, ro);
  const fs::path p = in.volumePath;
  const std::optional<mri::LayersInfo> layers = labels.empty() ? in.layers : std::nullopt;
  const Volume& v = *in.volume;
  const mri::BandSet bands;
  m.tf = loadTransferFunction("mri-layers");
  m.layered = true;
  if (!labels.empty()) {
    m.volume = std::make_shared<const Volume>(mri::layerByLabels(v, io::readVolume(labels, ro), bands));
    m.how = "layered volume: the intensities of " + p.filename().string() + " band-remapped by the labels of " +
            labels.filename().string() + " (no segmentation run)";
  } else if (layers) {
    m.tf = scene::fitTransferFunctionToBands(loadTransferFunction(layers->tfPreset), layers->bands);
    m.volume = in.volume;
    m.how = "layered volume " + p.filename().string() + " (bands from " + layers->json.filename().string() + ")";
  } else if (mri::looksLayered(v, bands)) {
    m.volume = in.volume;
    m.how = "layered volume " + p.filename().string();
  } else {
    sinks.info("the MRI is not layered: running the MRI pipeline (brain extraction, bias, segmentation, bands)");
    try {
      const auto t0 = std::chrono::steady_clock::now();
      mri::PipelineOptions po;
      po.threads = threads;
      po.memoryCap = ro.memoryCap;
      m.volume = std::make_shared<const Volume>(mri::layerT1(v, po, sinks));
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.1f s",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      m.how = "T1 " + p.filename().string() + " layered by the MRI pipeline (" + buf + ")";
    } catch (const std::exception& e) {
      // Over the memory cap: refused like every other read, not hidden behind the fallback.
      if (const auto* ie = dynamic_cast<const InputError*>(&e); ie && ie->field() == "memory") throw;
      sinks.warn(std::string("the MRI pipeline failed (") + e.what() + "); showing the T1 with mri-t1 instead");
      m.volume = in.volume;
      m.tf = resolveUnits(loadTransferFunction("mri-t1"), *m.volume);
      m.layered = false;
      m.how = std::string("WARNING: the MRI pipeline failed (") + e.what() +
              "); the raw T1 is shown with mri-t1, so Fig. 7 shows its bands, not CSF/GM/WM";
    }
  }
  if (m.layered) m.labelBands = scene::labelBandsFor("labels", m.tf);
  return m;
}

}  // namespace ll::report
