#pragma once
// The read options of every command that reads a volume (`info`, `convert`, `render`, `bench`,
// `tf show --volume`, the viewer; `figures`, `mri` and `eval` may adopt them), declared once:
//   --raw-dims/--raw-type/--raw-spacing/--big-endian/--header-bytes   headerless RAW geometry
//   --dicom-series UID|INDEX, --dicom-no-resample                     DICOM series choice, tilt
//   --mem-cap-gib G                                                   refuse larger volumes
//   --frame N                                                         the 3-D frame of a 4-D file
// A CLI11 helper, kept here (not in the apps) so `layerlens` and `layerlens-viewer` share it.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

#include "io/volume_io.hpp"

namespace ll::scene {

struct ReadCliOptions {
  std::string rawDims, rawType = "int16", rawSpacing = "1,1,1";
  bool bigEndian = false;
  std::uint64_t headerBytes = 0;
  std::string dicomSeries;
  bool dicomNoResample = false;
  double memCapGiB = 0;  // 0: the default cap
  int frame = 0;
};

// Adds the options to `sub` in the group "Reading".
void addReadOptions(CLI::App& sub, ReadCliOptions& o);
// Throws ll::InputError for malformed RAW geometry or a bad memory cap.
io::ReadOptions toReadOptions(const ReadCliOptions& o);

}  // namespace ll::scene
