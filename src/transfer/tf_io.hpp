#pragma once
// Reading and writing transfer functions: the LayerLens JSON format (docs/transfer.md), the VTK
// baseline harness's files (shared/baselines/vtk: 8 numbers a line, or {"ramp","combine",
// "trapezoids"}), and named presets.
#include <filesystem>
#include <string>
#include <vector>

#include "core/names.hpp"
#include "transfer/transfer_function.hpp"

namespace ll {

// The names of the JSON format's "mode", "units" and "ramp" (docs/transfer.md); the Python
// bindings parse with the same tables. "sum" is the VTK harness's word for overlapping.
inline constexpr NameEntry<TfMode> kTfModeNames[] = {{"overlapping", TfMode::Overlapping},
                                                     {"disjoint", TfMode::Disjoint},
                                                     {"max", TfMode::Max},
                                                     {"sum", TfMode::Overlapping}};
inline constexpr NameEntry<TfUnits> kTfUnitsNames[] = {
    {"data", TfUnits::Data}, {"fraction", TfUnits::Fraction}, {"percentile", TfUnits::Percentile}};
inline constexpr NameEntry<RampShape> kRampShapeNames[] = {{"smooth", RampShape::Smooth},
                                                           {"linear", RampShape::Linear}};

// A preset name ("ct-head") or a file path. Names are looked up, in order, in $LAYERLENS_PRESETS
// (a ':'-separated list of folders), <exe dir>/../share/layerlens/presets, the install prefix's
// share/layerlens/presets and the source tree's presets/. Anything with a '/' or a '.' in it,
// or an existing file, is a path. Throws ll::InputError naming the file, the field and the rule.
TransferFunction loadTransferFunction(const std::string& presetNameOrPath);

// Parses a file's text; `file` names it in errors. Detects the format from the content.
TransferFunction parseTransferFunction(const std::string& text, const std::string& file);

// Writes the LayerLens JSON format atomically (temporary file, then rename).
void saveTransferFunction(const TransferFunction& tf, const std::filesystem::path& path);
std::string transferFunctionToJson(const TransferFunction& tf);

struct PresetInfo {
  std::string name;
  std::string description;
  std::filesystem::path path;
};
// Presets found in the search folders (first folder wins for a repeated name), sorted by name.
std::vector<PresetInfo> listPresets();
// The folders searched for presets, in order (existing ones only).
std::vector<std::filesystem::path> presetSearchPath();

}  // namespace ll
