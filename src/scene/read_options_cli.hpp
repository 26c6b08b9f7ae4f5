#pragma once
// The read options of every command that reads a volume (`info`, `convert`, `render`, `bench`,
// `tf show --volume`, `mri`, the viewer), declared once:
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
// --mem-cap-gib alone, for the commands whose inputs are files of known formats read without the
// other options (`figures`, `eval`, `bids`): the same option, help and check as addReadOptions'.
void addMemoryCapOption(CLI::App& sub, double& memCapGiB);
// The cap in bytes (0 GiB: the default, kDefaultMemoryCap). Throws ll::InputError for a negative
// or non-finite size.
std::uint64_t memoryCapBytes(double memCapGiB);
// The cap for a renderer's own memory (CpuRendererOptions::memoryCap, CudaRendererOptions::memoryCap):
// --mem-cap-gib in bytes when given, else 0 (the renderer's default budget: the default cap of
// the reads is for volumes, not a reason to starve the gradient grid). `render`, `bench` and the
// viewer take it from here.
std::uint64_t rendererMemoryCap(const ReadCliOptions& o);
// Throws ll::InputError for malformed RAW geometry or a bad memory cap.
io::ReadOptions toReadOptions(const ReadCliOptions& o);

}  // namespace ll::scene
