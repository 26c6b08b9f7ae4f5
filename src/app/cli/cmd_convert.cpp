// `layerlens convert INPUT -o OUT`: any readable input (scene::readInput: a file, a DICOM folder,
// a `layerlens mri` folder's layered volume, frame --frame of a 4-D file) to NIfTI
// (.nii.gz/.nii), RAW + sidecar (.raw), NRRD or MetaImage, keeping geometry and values. The
// output is written atomically.
#include <cstdio>
#include <memory>
#include <string>

#include "app/cli/cli_read_options.hpp"
#include "app/cli/commands.hpp"
#include "core/error.hpp"
#include "io/volume_io.hpp"
#include "scene/input.hpp"

namespace ll::cli {

namespace {
struct ConvertArgs {
  std::string in, out, outPositional;
  ReadCliOptions read;
};
}  // namespace

void addConvertCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<ConvertArgs>();
  auto* sub = app.add_subcommand("convert", "Convert a volume to .nii.gz/.nii, .raw (+ .raw.json), .nrrd or .mha");
  sub->add_option("INPUT", args->in, "Volume file, DICOM folder or `layerlens mri` folder")->required();
  sub->add_option("-o,--output", args->out, "Output file; the format follows the extension");
  sub->add_option("OUTPUT", args->outPositional, "The output file, as a second argument (same as -o)");
  addReadOptions(*sub, args->read);
  sub->callback([&ctx, args] {
    ctx.run = [&ctx, args]() -> int {
      if (args->out.empty() == args->outPositional.empty())
        throw InputError("", "--output", "expected one output file (-o OUT or a second argument)");
      const std::string out = args->out.empty() ? args->outPositional : args->out;
      io::ReadOptions opt = toReadOptions(args->read);
      scene::InputVolume in = scene::readInput(args->in, opt);
      const Volume& v = *in.volume;
      io::writeVolume(v, out);
      if (!ctx.quiet) {
        if (std::string note = in.frameNote(); !note.empty()) std::fprintf(stderr, "layerlens: note: %s\n", note.c_str());
        auto it = v.meta().find("dicom_tilt");
        if (it != v.meta().end()) std::fprintf(stderr, "layerlens: note: %s\n", it->second.c_str());
        std::fprintf(stderr, "layerlens: wrote %s (%lld x %lld x %lld %s, %s)\n", out.c_str(), (long long)v.dims().x,
                     (long long)v.dims().y, (long long)v.dims().z, std::string(voxelTypeName(v.type())).c_str(),
                     v.orientationCode().c_str());
      }
      return 0;
    };
  });
}

}  // namespace ll::cli
