#pragma once
// Input options shared by every command that reads one volume by path (info, convert): headerless
// RAW geometry, the DICOM series choice, tilt handling and the memory cap.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

#include "io/volume_io.hpp"

namespace ll::cli {

struct ReadCliOptions {
  std::string rawDims, rawType = "int16", rawSpacing = "1,1,1";
  bool bigEndian = false;
  std::uint64_t headerBytes = 0;
  std::string dicomSeries;
  bool dicomNoResample = false;
  double memCapGiB = 0;  // 0: the default cap
};

void addReadOptions(CLI::App& sub, ReadCliOptions& o);
// Throws ll::InputError for malformed RAW geometry.
io::ReadOptions toReadOptions(const ReadCliOptions& o);

}  // namespace ll::cli
