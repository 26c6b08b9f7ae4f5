#include "mri/pipeline.hpp"

#include <chrono>

#include "core/error.hpp"
#include "mri/footprint.hpp"
#include "mri/morphology.hpp"

namespace ll::mri {

const char* biasMethodName(BiasMethod m) {
  switch (m) {
    case BiasMethod::None: return "none";
    case BiasMethod::N4: return "n4";
    case BiasMethod::InLoop: return "inloop";
    case BiasMethod::Both: return "both";
  }
  return "?";
}

std::optional<BiasMethod> parseBiasMethod(const std::string& s) {
  if (s == "none") return BiasMethod::None;
  if (s == "n4") return BiasMethod::N4;
  if (s == "inloop" || s == "fast") return BiasMethod::InLoop;
  if (s == "both") return BiasMethod::Both;
  return std::nullopt;
}

MaskGrid tissueLabels(const MaskGrid& labels, int classes) {
  if (classes == 3) return labels;
  MaskGrid t = MaskGrid::like(labels);
  for (std::int64_t n = 0; n < labels.size(); ++n) {
    const int l = labels[n];
    t[n] = l == 0 ? 0 : (l == 1 ? 1 : (l == classes ? 3 : 2));
  }
  return t;
}

std::vector<ProgressStage> pipelineStages(const PipelineOptions& o, bool withFiles) {
  std::vector<ProgressStage> s;
  if (withFiles) s.push_back({"read", 0.5});
  s.push_back({"brain extraction", o.mask || o.skipExtraction ? 0.1 : 5.5});
  if (o.bias == BiasMethod::N4 || o.bias == BiasMethod::Both) s.push_back({"bias field (N4)", 11.7});
  // The in-loop field adds about 40 % to the segmentation (eval: 8.1 s vs 5.7 s).
  const bool inLoop = o.bias == BiasMethod::InLoop || o.bias == BiasMethod::Both;
  s.push_back({"segmentation", inLoop ? 8.1 : 5.7});
  s.push_back({"band remap", 0.1});
  if (withFiles) s.push_back({"write", 2.0});
  return s;
}

PipelineResult runPipeline(const FloatGrid& input, const Mat4& worldFromVoxel, const PipelineOptions& o,
                           const Sinks& sinks) {
  checkMemoryCap(pipelineFootprint(input.dims, o), o.memoryCap, "the MRI pipeline");
  using Clock = std::chrono::steady_clock;
  PipelineResult r;
  auto timed = [&](const char* stage, auto&& f) {
    auto t0 = Clock::now();
    sinks.report(stage, 0.0);
    f();
    sinks.report(stage, 1.0);
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    r.times.push_back({stage, s});
    sinks.info(std::string(stage) + ": " + std::to_string(s).substr(0, 5) + " s");
  };
  FloatGrid image = input;
  for (auto& x : image.v)
    if (!(x > 0)) x = 0.f;  // negative / NaN -> background

  timed("brain extraction", [&] {
    if (o.mask) {
      if (!(o.mask->dims == image.dims)) throw InputError("", "mask", "the mask's grid differs from the image's");
      r.mask = *o.mask;
      for (auto& m : r.mask.v) m = m ? 1 : 0;
    } else if (o.skipExtraction) {
      r.mask = MaskGrid::like(image);
      for (std::int64_t n = 0; n < image.size(); ++n) r.mask[n] = image[n] > 0 ? 1 : 0;
    } else {
      BrainExtractionOptions eo = o.extraction;
      eo.threads = o.threads;
      r.extraction = extractBrain(image, superiorInGridMm(worldFromVoxel), eo, sinks);
      r.mask = r.extraction->mask;
    }
    std::int64_t n = 0;
    for (auto m : r.mask.v) n += m;
    if (n == 0) throw InputError("", "mask", "the brain mask is empty");
    r.brain = FloatGrid::like(image);
    for (std::int64_t v = 0; v < image.size(); ++v) r.brain[v] = r.mask[v] ? image[v] : 0.f;
  });

  FloatGrid toSegment = r.brain;
  r.biasCorrected = image;
  if (o.bias == BiasMethod::N4 || o.bias == BiasMethod::Both) {
    timed("bias field (N4)", [&] {
      N4Options no = o.n4;
      no.threads = o.threads;
      N4Result n4 = n4BiasCorrection(image, r.mask, no, sinks);
      r.biasCorrected = std::move(n4.corrected);
      for (std::int64_t v = 0; v < image.size(); ++v) toSegment[v] = r.mask[v] ? r.biasCorrected[v] : 0.f;
    });
  }
  timed("segmentation", [&] {
    SegmentationOptions so = o.segmentation;
    so.threads = o.threads;
    so.biasCorrection = o.bias == BiasMethod::InLoop || o.bias == BiasMethod::Both;
    r.segmentation = segmentTissues(toSegment, r.mask, so, sinks);
    if (so.biasCorrection)
      for (std::int64_t v = 0; v < image.size(); ++v) r.biasCorrected[v] /= r.segmentation.bias[v];
  });
  timed("band remap", [&] {
    r.layered = remapBands(r.segmentation.corrected, tissueLabels(r.segmentation.labels, o.segmentation.classes), o.bands);
  });
  return r;
}

Volume layerT1(const Volume& t1, const PipelineOptions& options, const Sinks& sinks) {
  const PipelineResult r = runPipeline(toFloatGrid(t1), t1.worldFromVoxel(), options, sinks);
  return toVolume(r.layered.layers, t1, VoxelType::UInt16);
}

}  // namespace ll::mri
