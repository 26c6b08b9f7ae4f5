// layerlens.TransferFunction and layerlens.Band: trapezoid bands you can edit in place
// (tf.bands[0].opacity = 0.3), presets, JSON files, the automatic TF and the default for a volume.
#include <pybind11/stl_bind.h>

#include <sstream>

#include "bindings.hpp"
#include "core/error.hpp"
#include "core/names.hpp"
#include "scene/input.hpp"
#include "transfer/auto_tf.hpp"
#include "transfer/tf_io.hpp"

PYBIND11_MAKE_OPAQUE(std::vector<ll::Band>)

namespace ll::py_bind {

namespace {

// The TF file format's name tables (transfer/tf_io.hpp): the same names and aliases as the JSON
// reader; a wrong name is an InputError (a ValueError) listing the choices.
const char* modeName(TfMode m) { return nameOf(kTfModeNames, m); }
TfMode parseMode(const std::string& s) { return parseName(kTfModeNames, s, "mode"); }
const char* unitsName(TfUnits u) { return nameOf(kTfUnitsNames, u); }
TfUnits parseUnits(const std::string& s) { return parseName(kTfUnitsNames, s, "units"); }
const char* rampName(RampShape r) { return nameOf(kRampShapeNames, r); }
RampShape parseRamp(const std::string& s) { return parseName(kRampShapeNames, s, "ramp"); }

// What the input resolver (src/scene) takes the volume for: the CLI's and the viewer's rule.
bool looksLikeCt(const Volume& v) { return scene::detectModality(v, nullptr, {}) == scene::Modality::Ct; }

std::string bandRepr(const Band& b) {
  std::ostringstream s;
  s << "<layerlens.Band '" << b.name << "' [" << b.shape.b0 << ", " << b.shape.b1 << ", " << b.shape.b2
    << ", " << b.shape.b3 << "] colour (" << b.shape.r << ", " << b.shape.g << ", " << b.shape.b
    << ") opacity " << b.shape.opacity << (b.shape.ramp == RampShape::Linear ? " linear" : "") << ">";
  return s.str();
}

}  // namespace

TransferFunction preparedTransferFunction(const TransferFunction& tf, const Volume& volume) {
  TransferFunction out = resolveUnits(tf, volume);
  validateTransferFunction(out, out.name.empty() ? "transfer function" : out.name);
  return out;
}

void registerTransfer(py::module_& m) {
  py::class_<Band>(m, "Band",
                   R"doc(One trapezoid band: points (b0, b1, b2, b3) in the TF's units, colour, peak opacity.

The weight ramps up on [b0, b1] (smoothstep, or linear), is 1 on [b1, b2], ramps down on [b2, b3].)doc")
      .def(py::init([](std::string name, std::array<float, 4> p, std::array<float, 3> c, float opacity,
                       std::string ramp) {
             Band b;
             b.name = std::move(name);
             b.shape = Trapezoid{p[0], p[1], p[2], p[3], c[0], c[1], c[2], opacity, parseRamp(ramp)};
             return b;
           }),
           py::arg("name"), py::arg("points"), py::arg("color") = std::array<float, 3>{1.f, 1.f, 1.f},
           py::arg("opacity") = 1.f, py::arg("ramp") = "smooth")
      .def_readwrite("name", &Band::name)
      .def_property(
          "points",
          [](const Band& b) { return py::make_tuple(b.shape.b0, b.shape.b1, b.shape.b2, b.shape.b3); },
          [](Band& b, std::array<float, 4> p) {
            b.shape.b0 = p[0];
            b.shape.b1 = p[1];
            b.shape.b2 = p[2];
            b.shape.b3 = p[3];
          },
          "(b0, b1, b2, b3), b0 <= b1 <= b2 <= b3.")
      .def_property(
          "color", [](const Band& b) { return py::make_tuple(b.shape.r, b.shape.g, b.shape.b); },
          [](Band& b, std::array<float, 3> c) {
            b.shape.r = c[0];
            b.shape.g = c[1];
            b.shape.b = c[2];
          },
          "(r, g, b), linear RGB in [0, 1].")
      .def_property(
          "opacity", [](const Band& b) { return b.shape.opacity; },
          [](Band& b, float a) { b.shape.opacity = a; }, "Peak opacity in [0, 1].")
      .def_property(
          "ramp", [](const Band& b) { return rampName(b.shape.ramp); },
          [](Band& b, const std::string& s) { b.shape.ramp = parseRamp(s); },
          "'smooth' (smoothstep) or 'linear'.")
      .def(
          "weight", [](const Band& b, float v) { return trapezoidWeight(b.shape, v); }, py::arg("value"),
          "The trapezoid's weight in [0, 1] at a value.")
      .def("__repr__", &bandRepr);

  py::bind_vector<std::vector<Band>>(m, "BandList", "The bands of a TransferFunction (edits change the TF).");
  py::implicitly_convertible<py::list, std::vector<Band>>();  // tf.bands = [Band(...), ...]

  py::class_<TransferFunction>(m, "TransferFunction", R"doc(Named trapezoid bands plus how they combine.

mode: 'overlapping' (CT: opacities add), 'disjoint' (layered MRI: one band per value) or 'max'.
units: 'data' (e.g. HU), 'fraction' (of the value range) or 'percentile'; resolve(vol) turns
them into data units. Bands are objects you edit in place: tf.bands[0].opacity = 0.3.)doc")
      .def(py::init([](std::string name, py::iterable bands, std::string mode, std::string units,
                       float opacityUnit, std::string description) {
             TransferFunction tf;
             tf.name = std::move(name);
             for (py::handle b : bands) tf.bands.push_back(b.cast<Band>());
             tf.mode = parseMode(mode);
             tf.units = parseUnits(units);
             tf.opacityUnitVoxels = opacityUnit;
             tf.description = std::move(description);
             return tf;
           }),
           py::arg("name") = "", py::arg("bands") = py::tuple(), py::arg("mode") = "overlapping",
           py::arg("units") = "data", py::arg("opacity_unit") = 1.f, py::arg("description") = "")
      .def_readwrite("name", &TransferFunction::name)
      .def_readwrite("description", &TransferFunction::description)
      .def_readwrite("bands", &TransferFunction::bands)
      .def_property(
          "mode", [](const TransferFunction& t) { return modeName(t.mode); },
          [](TransferFunction& t, const std::string& s) { t.mode = parseMode(s); })
      .def_property(
          "units", [](const TransferFunction& t) { return unitsName(t.units); },
          [](TransferFunction& t, const std::string& s) { t.units = parseUnits(s); })
      .def_readwrite("opacity_unit", &TransferFunction::opacityUnitVoxels,
                     "Distance (voxels of the smallest spacing) over which a band's opacity applies.")
      .def_static(
          "load", [](const std::filesystem::path& p) { return loadTransferFunction(p.string()); },
          py::arg("path"), "Reads a LayerLens TF JSON file (or the VTK harness's .txt / .json).")
      .def_static(
          "from_json", [](const std::string& text) { return parseTransferFunction(text, "<string>"); },
          py::arg("text"), "Parses the LayerLens TF JSON format.")
      .def_static(
          "auto", [](const Volume& v) { return autoTransferFunction(v); }, py::arg("volume"),
          "The automatic TF from the volume's histogram (what `layerlens render` uses without --tf).")
      .def("to_json", &transferFunctionToJson)
      .def(
          "save",
          [](const TransferFunction& t, const std::filesystem::path& p) { saveTransferFunction(t, p); },
          py::arg("path"), "Writes the LayerLens JSON format, atomically.")
      .def("resolve", &preparedTransferFunction, py::arg("volume"),
           "A copy in data units for this volume, validated (raises InputError naming the broken rule).")
      .def(
          "validate", [](const TransferFunction& t) { validateTransferFunction(t, t.name); },
          "Raises InputError (field e.g. 'bands[2].b1') on the first rule broken.")
      .def(
          "evaluate",
          [](const TransferFunction& t, float v) {
            Rgbaf c = t.evaluate(v);
            return py::make_tuple(c.r, c.g, c.b, c.a);
          },
          py::arg("value"), "(r, g, b, alpha) at a value (data units).")
      .def("band_index", &TransferFunction::bandIndex, py::arg("name"), "Index of the named band, or -1.")
      .def("copy", [](const TransferFunction& t) { return t; })
      .def("__copy__", [](const TransferFunction& t) { return t; })
      .def(
          "__deepcopy__", [](const TransferFunction& t, py::dict) { return t; }, py::arg("memo"))
      .def("__repr__", [](const TransferFunction& t) {
        std::string names;
        for (const auto& b : t.bands) names += (names.empty() ? "" : ", ") + b.name;
        return "<layerlens.TransferFunction '" + t.name + "' " + modeName(t.mode) + ", " +
               unitsName(t.units) + " units, bands [" + names + "]>";
      });

  m.def("looks_like_ct", &looksLikeCt, py::arg("volume"),
        "True for a CT (modality CT, or a Hounsfield value range), as the input resolver decides.");
  m.def(
      "default_tf",
      [](const Volume& v, const std::string& nameHint) {
        return scene::chooseTransferFunction(v, "", nullptr, nameHint).tf;
      },
      py::arg("volume"), py::arg("name_hint") = "",
      "The TF `layerlens render` picks for this volume without --tf (ct-head for a CT, mri-t1 for a "
      "T1 named so by name_hint, else the automatic TF), in data units.");
  m.attr("DEFAULT_ZOOM") = scene::kDefaultZoom;
  m.def(
      "preset_search_path",
      [] {
        std::vector<std::string> out;
        for (const auto& p : presetSearchPath()) out.push_back(p.string());
        return out;
      },
      "Preset folders of the C++ library ($LAYERLENS_PRESETS, then <exe>/../share/layerlens/presets).");
}

}  // namespace ll::py_bind
