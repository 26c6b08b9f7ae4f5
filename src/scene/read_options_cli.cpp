#include "scene/read_options_cli.hpp"

#include <cmath>

#include "core/error.hpp"

namespace ll::scene {

void addReadOptions(CLI::App& sub, ReadCliOptions& o) {
  const std::string g = "Reading";
  sub.add_option("--frame", o.frame, "The 3-D frame of a 4-D file (fMRI, multi-echo, DWI), 0-based")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str()
      ->group(g);
  sub.add_option("--raw-dims", o.rawDims, "Headerless RAW: dimensions, e.g. 64,64,93")->group(g);
  sub.add_option("--raw-type", o.rawType,
                 "Headerless RAW: voxel type (uint8, int16, uint16, int32, float32, int8, uint32, float64)")
      ->capture_default_str()
      ->group(g);
  sub.add_option("--raw-spacing", o.rawSpacing, "Headerless RAW: spacing in mm, e.g. 3.2,3.2,1.5")
      ->capture_default_str()
      ->group(g);
  sub.add_flag("--big-endian", o.bigEndian, "Headerless RAW: big-endian voxels")->group(g);
  sub.add_option("--header-bytes", o.headerBytes, "Headerless RAW: bytes to skip before the voxels")->group(g);
  sub.add_option("--dicom-series", o.dicomSeries, "DICOM folder with several series: SeriesInstanceUID or index")
      ->group(g);
  sub.add_flag("--dicom-no-resample", o.dicomNoResample,
               "Refuse gantry-tilted/unevenly spaced series instead of resampling")
      ->group(g);
  addMemoryCapOption(sub, o.memCapGiB);
}

void addMemoryCapOption(CLI::App& sub, double& memCapGiB) {
  sub.add_option("--mem-cap-gib", memCapGiB, "Refuse work whose volumes and buffers need more than this (GiB; default 8)")->group("Reading");
}

std::uint64_t memoryCapBytes(double memCapGiB) {
  if (memCapGiB < 0 || !std::isfinite(memCapGiB)) throw InputError("", "--mem-cap-gib", "expected a size in GiB > 0");
  return memCapGiB > 0 ? std::uint64_t(memCapGiB * double(1ull << 30)) : kDefaultMemoryCap;
}

std::uint64_t rendererMemoryCap(const ReadCliOptions& o) { return o.memCapGiB > 0 ? memoryCapBytes(o.memCapGiB) : 0; }

io::ReadOptions toReadOptions(const ReadCliOptions& o) {
  io::ReadOptions opt;
  if (!o.rawDims.empty())
    opt.raw = io::parseRawGeometry(o.rawDims, o.rawType, o.rawSpacing, o.bigEndian, o.headerBytes);
  opt.dicomSeries = o.dicomSeries;
  opt.dicomRefuseResample = o.dicomNoResample;
  opt.memoryCap = memoryCapBytes(o.memCapGiB);
  if (o.frame < 0) throw InputError("", "--frame", "expected a frame index >= 0");
  opt.frame = o.frame;
  return opt;
}

}  // namespace ll::scene
