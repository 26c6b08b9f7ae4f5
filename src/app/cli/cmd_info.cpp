// `layerlens info INPUT ... [--json]`: what a volume is, where it lies, and the transfer function
// every other command would show it with (and why: scene::resolveInput).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/cli/cli_read_options.hpp"
#include "app/cli/commands.hpp"
#include "core/error.hpp"
#include "core/names.hpp"
#include "io/volume_io.hpp"
#include "scene/input.hpp"

namespace ll::cli {

namespace {

struct InfoArgs {
  std::vector<std::string> inputs;
  bool json = false;
  std::string tf;
  ReadCliOptions read;
};


// Round to 6 significant decimals in JSON so float32 header noise does not show as 0.95703119999.
double tidy(double v) {
  if (!std::isfinite(v) || v == 0) return v;
  const double s = std::pow(10.0, 6 - std::ceil(std::log10(std::fabs(v))));
  return std::round(v * s) / s;
}

nlohmann::json describe(const scene::ResolvedInput& in) {
  const Volume& v = *in.volume;
  nlohmann::json j;
  auto meta = [&](const char* k) -> std::string {
    auto it = v.meta().find(k);
    return it == v.meta().end() ? std::string() : it->second;
  };
  j["path"] = meta("path");
  j["format"] = meta("format");
  j["dims"] = {v.dims().x, v.dims().y, v.dims().z};
  j["type"] = std::string(voxelTypeName(v.type()));
  j["stored_as"] = meta("stored_as").empty() ? std::string(voxelTypeName(v.type())) : meta("stored_as");
  const Vec3 sp = v.spacing();
  j["spacing"] = {tidy(sp.x), tidy(sp.y), tidy(sp.z)};
  j["orientation"] = v.orientationCode();
  nlohmann::json m = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(tidy(v.worldFromVoxel().m[r][c]));
    m.push_back(row);
  }
  j["world_from_voxel"] = m;
  const Box b = v.worldBounds();
  j["world_bounds"] = {{"min", {tidy(b.lo.x), tidy(b.lo.y), tidy(b.lo.z)}}, {"max", {tidy(b.hi.x), tidy(b.hi.y), tidy(b.hi.z)}}};
  const ValueRange r = v.valueRange();
  j["value_range"] = {r.min, r.max};
  j["rescale"] = {{"slope", v.slope()}, {"intercept", v.intercept()}};
  nlohmann::json extra = nlohmann::json::object();
  for (const auto& [k, val] : v.meta())
    if (k != "path" && k != "format" && k != "stored_as") extra[k] = val;
  j["meta"] = extra;
  j["input"] = {{"path", in.source.string()}, {"kind", scene::inputKindName(in.kind)}, {"read", in.volumePath.string()}};
  j["frames"] = in.frames;
  j["frame"] = in.frame;
  j["modality"] = scene::modalityName(in.modality);
  j["tf"] = {{"name", in.tf.name}, {"origin", in.tfOrigin}, {"why", in.why}, {"bands", in.bandNames}};
  j["default_view"] = {{"view", nameOf(render::kNamedViewNames, in.view.view)}, {"zoom", in.view.zoom}};
  return j;
}

void printText(const scene::ResolvedInput& in, const nlohmann::json& j) {
  const Volume& v = *in.volume;
  const Vec3 sp = v.spacing();
  const Box b = v.worldBounds();
  const ValueRange r = v.valueRange();
  std::printf("%s\n", in.source.string().c_str());
  if (in.volumePath != in.source) std::printf("  reads        %s (%s)\n", in.volumePath.string().c_str(), scene::inputKindName(in.kind));
  std::printf("  format       %s\n", j["format"].get<std::string>().c_str());
  std::printf("  dims         %lld x %lld x %lld\n", (long long)v.dims().x, (long long)v.dims().y, (long long)v.dims().z);
  std::printf("  voxel type   %s (stored as %s)\n", std::string(voxelTypeName(v.type())).c_str(),
              j["stored_as"].get<std::string>().c_str());
  std::printf("  spacing      %.6g x %.6g x %.6g mm\n", sp.x, sp.y, sp.z);
  std::printf("  orientation  %s\n", v.orientationCode().c_str());
  std::printf("  world box    [%.2f, %.2f] x [%.2f, %.2f] x [%.2f, %.2f] mm (RAS)\n", b.lo.x, b.hi.x, b.lo.y, b.hi.y,
              b.lo.z, b.hi.z);
  std::printf("  value range  %.6g .. %.6g", r.min, r.max);
  if (v.slope() != 1.0 || v.intercept() != 0.0) std::printf(" (stored * %.6g + %.6g)", v.slope(), v.intercept());
  std::printf("\n");
  if (in.frames > 1) std::printf("  frames       %d (showing %d; --frame N)\n", in.frames, in.frame);
  std::printf("  tf           %s: %s\n", in.tfOrigin.c_str(), in.why.c_str());
  std::string bands;
  for (const auto& b : in.bandNames) bands += (bands.empty() ? "" : ", ") + b;
  if (!bands.empty()) std::printf("  bands        %s\n", bands.c_str());
  for (const char* k : {"geometry_source", "geometry_note", "dicom_tilt", "dicom_series", "rescale_baked", "modality"}) {
    auto it = v.meta().find(k);
    if (it != v.meta().end()) std::printf("  %-12s %s\n", k, it->second.c_str());
  }
}

}  // namespace

void addInfoCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<InfoArgs>();
  auto* sub = app.add_subcommand("info", "Print format, dims, voxel type, spacing, orientation, world box, value range and the default TF (and why)");
  sub->add_option("INPUT", args->inputs, "Volume files, DICOM folders, `layerlens mri` folders")->required();
  sub->add_flag("--json", args->json, "One JSON object per input, one per line");
  sub->add_option("--tf", args->tf, "Describe this transfer function instead of the input's default");
  addReadOptions(*sub, args->read);
  sub->callback([&ctx, args] {
    ctx.run = [args]() -> int {
      io::ReadOptions opt = toReadOptions(args->read);
      for (const auto& path : args->inputs) {
        scene::ResolvedInput in = scene::resolveInput(path, opt, args->tf);
        nlohmann::json j = describe(in);
        if (args->json) std::printf("%s\n", j.dump().c_str());
        else printText(in, j);
        std::fflush(stdout);
      }
      return 0;
    };
  });
}

}  // namespace ll::cli
