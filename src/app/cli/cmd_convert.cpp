// `layerlens convert IN OUT`: any readable volume to NIfTI (.nii.gz/.nii), RAW + sidecar (.raw),
// NRRD or MetaImage, keeping geometry and values. The output is written atomically.
#include <cstdio>
#include <memory>
#include <string>

#include "app/cli/cli_read_options.hpp"
#include "app/cli/commands.hpp"
#include "core/error.hpp"
#include "io/volume_io.hpp"

namespace ll::cli {

namespace {
struct ConvertArgs {
  std::string in, out;
  ReadCliOptions read;
};
}  // namespace

void addConvertCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<ConvertArgs>();
  auto* sub = app.add_subcommand("convert", "Convert a volume to .nii.gz/.nii, .raw (+ .raw.json), .nrrd or .mha");
  sub->add_option("input", args->in, "Volume file or DICOM folder")->required();
  sub->add_option("output", args->out, "Output file; the format follows the extension")->required();
  addReadOptions(*sub, args->read);
  sub->callback([&ctx, args] {
    ctx.run = [&ctx, args]() -> int {
      io::ReadOptions opt = toReadOptions(args->read);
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
