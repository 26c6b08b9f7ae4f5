// `layerlens convert IN OUT`: any readable volume to NIfTI (.nii.gz/.nii), RAW + sidecar (.raw),
// NRRD or MetaImage, keeping geometry and values. The output is written atomically.
#include <cstdio>
#include <memory>
#include <string>

#include "app/cli/commands.hpp"
#include "core/error.hpp"
#include "io/volume_io.hpp"

namespace ll::cli {

namespace {
struct ConvertArgs {
  std::string in, out;
  std::string rawDims, rawType = "int16", rawSpacing = "1,1,1";
  bool bigEndian = false;
  std::uint64_t headerBytes = 0;
  std::string dicomSeries;
  bool dicomNoResample = false;
};
}  // namespace

void addConvertCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<ConvertArgs>();
  auto* sub = app.add_subcommand("convert", "Convert a volume to .nii.gz/.nii, .raw (+ .raw.json), .nrrd or .mha");
  sub->add_option("input", args->in, "Volume file or DICOM folder")->required();
  sub->add_option("output", args->out, "Output file; the format follows the extension")->required();
  sub->add_option("--raw-dims", args->rawDims, "Headerless RAW input: dimensions, e.g. 64,64,93");
  sub->add_option("--raw-type", args->rawType, "Headerless RAW input: voxel type");
  sub->add_option("--raw-spacing", args->rawSpacing, "Headerless RAW input: spacing in mm");
  sub->add_flag("--big-endian", args->bigEndian, "Headerless RAW input: big-endian voxels");
  sub->add_option("--header-bytes", args->headerBytes, "Headerless RAW input: bytes to skip");
  sub->add_option("--dicom-series", args->dicomSeries, "DICOM folder with several series: UID or index");
  sub->add_flag("--dicom-no-resample", args->dicomNoResample, "Refuse gantry-tilted/unevenly spaced series instead of resampling");
  sub->callback([&ctx, args] {
    ctx.run = [&ctx, args]() -> int {
      io::ReadOptions opt;
      if (!args->rawDims.empty())
        opt.raw = io::parseRawGeometry(args->rawDims, args->rawType, args->rawSpacing, args->bigEndian, args->headerBytes);
      opt.dicomSeries = args->dicomSeries;
      opt.dicomRefuseResample = args->dicomNoResample;
      Volume v = io::readVolume(args->in, opt);
      io::writeVolume(v, args->out);
      if (!ctx.quiet) {
        auto it = v.meta().find("dicom_tilt");
        if (it != v.meta().end()) std::fprintf(stderr, "layerlens: note: %s\n", it->second.c_str());
        std::fprintf(stderr, "layerlens: wrote %s (%lld x %lld x %lld %s, %s)\n", args->out.c_str(),
                     (long long)v.dims().x, (long long)v.dims().y, (long long)v.dims().z,
                     std::string(voxelTypeName(v.type())).c_str(), v.orientationCode().c_str());
      }
      return 0;
    };
  });
}

}  // namespace ll::cli
