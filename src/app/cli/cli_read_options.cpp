#include "app/cli/cli_read_options.hpp"

namespace ll::cli {

void addReadOptions(CLI::App& sub, ReadCliOptions& o) {
  sub.add_option("--raw-dims", o.rawDims, "Headerless RAW: dimensions, e.g. 64,64,93");
  sub.add_option("--raw-type", o.rawType,
                 "Headerless RAW: voxel type (uint8, int16, uint16, int32, float32, int8, uint32, float64)");
  sub.add_option("--raw-spacing", o.rawSpacing, "Headerless RAW: spacing in mm, e.g. 3.2,3.2,1.5");
  sub.add_flag("--big-endian", o.bigEndian, "Headerless RAW: big-endian voxels");
  sub.add_option("--header-bytes", o.headerBytes, "Headerless RAW: bytes to skip before the voxels");
  sub.add_option("--dicom-series", o.dicomSeries, "DICOM folder with several series: SeriesInstanceUID or index");
  sub.add_flag("--dicom-no-resample", o.dicomNoResample,
               "Refuse gantry-tilted/unevenly spaced series instead of resampling");
  sub.add_option("--mem-cap-gib", o.memCapGiB, "Refuse volumes larger than this (GiB; default 8)");
}

io::ReadOptions toReadOptions(const ReadCliOptions& o) {
  io::ReadOptions opt;
  if (!o.rawDims.empty())
    opt.raw = io::parseRawGeometry(o.rawDims, o.rawType, o.rawSpacing, o.bigEndian, o.headerBytes);
  opt.dicomSeries = o.dicomSeries;
  opt.dicomRefuseResample = o.dicomNoResample;
  if (o.memCapGiB > 0) opt.memoryCap = std::uint64_t(o.memCapGiB * double(1ull << 30));
  return opt;
}

}  // namespace ll::cli
