// layerlens.mri: the `layerlens mri` chain (brain extraction, bias field, tissues, bands) on a
// Volume, with the GIL released and progress reported to a Python callable; evaluate() scores a
// mask against a reference (Dice, surface distances).
#include <mutex>
#include <optional>

#include "bindings.hpp"
#include "core/error.hpp"
#include "mri/input_check.hpp"
#include "mri/metrics.hpp"
#include "mri/outputs.hpp"
#include "mri/pipeline.hpp"

namespace ll::py_bind {

namespace {

// Thrown through the pipeline when the Python callback raised (or Ctrl-C arrived): the pipeline
// unwinds, then the Python exception is raised in the caller.
struct CallbackAborted {};

struct CallbackState {
  py::object progress, log;
  std::optional<py::error_already_set> error;
};

mri::MaskGrid maskOf(const Volume& v, double threshold) {
  mri::FloatGrid g = mri::toFloatGrid(v);
  mri::MaskGrid m = mri::MaskGrid::like(g);
  for (std::int64_t n = 0; n < g.size(); ++n) m[n] = g[n] > threshold ? 1 : 0;
  return m;
}

py::dict runMri(const Volume& t1, double frac, double g, std::optional<std::array<double, 3>> centre,
                bool skipExtraction, const Volume* mask, const std::string& bias, int classes, double beta,
                int iterations, int threads, py::object progress, py::object log, const std::string& name) {
  // The pipeline works in voxels (the centre is given in voxels, the outputs are grids): it runs
  // in the user's axis order, so a C-ordered input gives what the same array in F order gives.
  std::optional<Volume> t1Copy, maskCopy;
  const Volume& input = inUserOrder(t1, t1Copy);
  mri::PipelineOptions o;
  if (!(frac > 0 && frac < 1)) throw InputError("", "frac", "expected a fractional threshold in (0, 1)");
  if (!(g >= -1 && g <= 1)) throw InputError("", "g", "expected a vertical gradient in [-1, 1]");
  if (threads < 0) throw InputError("", "threads", "expected >= 0 (0: all cores)");
  o.extraction.fractionalThreshold = frac;
  o.extraction.verticalGradient = g;
  if (centre) o.extraction.centreVoxel = Vec3{(*centre)[0], (*centre)[1], (*centre)[2]};
  o.skipExtraction = skipExtraction;
  auto b = mri::parseBiasMethod(bias);
  if (!b) throw InputError("", "bias", "expected one of inloop, n4, both, none; got '" + bias + "'");
  o.bias = *b;
  o.segmentation.classes = classes;
  o.segmentation.beta = beta;
  o.segmentation.iterations = iterations;
  o.threads = threads;
  o.bands.validate();
  if (mask) {
    const Volume& m = inUserOrder(*mask, maskCopy);
    if (!(m.dims() == input.dims())) throw InputError(name, "mask", "expected the mask on the input's grid");
    o.mask = maskOf(m, 0.5);
  }

  auto st = std::make_shared<CallbackState>();
  st->progress = progress;
  st->log = log;
  Sinks sinks;
  auto call = [st](const py::object& fn, auto&&... args) {
    py::gil_scoped_acquire gil;
    if (st->error) throw CallbackAborted{};
    try {
      if (!fn.is_none()) fn(args...);
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    } catch (py::error_already_set& e) {
      st->error.emplace(std::move(e));
      throw CallbackAborted{};
    }
  };
  sinks.progress = [st, call](std::string_view stage, double f) {
    call(st->progress, std::string(stage), f);
  };
  sinks.log = [st, call](LogLevel l, std::string_view msg) {
    const char* level = l == LogLevel::Debug  ? "debug"
                        : l == LogLevel::Info ? "info"
                        : l == LogLevel::Warn ? "warning"
                                              : "error";
    call(st->log, std::string(level), std::string(msg));
  };

  py::dict out;
  try {
    std::vector<mri::NamedVolume> vols;
    std::string json;
    std::vector<mri::StageTime> times;
    {
      py::gil_scoped_release nogil;
      mri::checkMriInput(input, name, sinks);
      mri::FloatGrid image = mri::toFloatGrid(input);
      mri::PipelineResult r = mri::runPipeline(image, input.worldFromVoxel(), o, sinks);
      vols = mri::pipelineVolumes(r, input, o.segmentation.classes);
      json = mri::layersJson(r, o, name);
      times = r.times;
    }
    py::list files;
    for (auto& nv : vols)
      files.append(py::make_tuple(nv.file, std::make_shared<Volume>(std::move(nv.volume))));
    py::list t;
    for (const auto& s : times) t.append(py::make_tuple(s.stage, s.seconds));
    out["volumes"] = files;
    out["layers_json"] = json;
    out["times"] = t;
  } catch (const CallbackAborted&) {
    py::error_already_set e = std::move(*st->error);
    st->error.reset();
    throw e;
  }
  return out;
}

}  // namespace

void registerMri(py::module_& m) {
  m.def("mri_run", &runMri, py::arg("t1"), py::arg("frac"), py::arg("g"), py::arg("centre"),
        py::arg("skip_extraction"), py::arg("mask"), py::arg("bias"), py::arg("classes"), py::arg("beta"),
        py::arg("iterations"), py::arg("threads"), py::arg("progress"), py::arg("log"), py::arg("name"));
  m.def(
      "mri_evaluate",
      [](const Volume& mask, const Volume& truth, double threshold) {
        std::optional<Volume> maskCopy, truthCopy;
        const Volume& a = inUserOrder(mask, maskCopy);
        const Volume& b = inUserOrder(truth, truthCopy);
        if (!(a.dims() == b.dims()))
          throw InputError("", "truth", "expected the reference on the mask's grid");
        py::dict d;
        mri::SurfaceDistance sd;
        double dice;
        {
          py::gil_scoped_release nogil;
          mri::MaskGrid ma = maskOf(a, threshold), mb = maskOf(b, threshold);
          dice = mri::dice(ma, mb);
          sd = mri::surfaceDistance(ma, mb);
        }
        d["dice"] = dice;
        d["p95_mm"] = sd.p95Mm;
        d["mean_mm"] = sd.meanMm;
        d["max_mm"] = sd.maxMm;
        return d;
      },
      py::arg("mask"), py::arg("truth"), py::arg("threshold"));
}

}  // namespace ll::py_bind
