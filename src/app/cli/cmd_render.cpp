// `layerlens render VOLUME [options] -o out.png`: one image, or a turntable of N frames
// (out_0000.png, out_0001.png, ...: the camera turns 360/N degrees about the view-up axis).
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/cli/cli_lens_options.hpp"
#include "app/cli/cli_render_options.hpp"
#include "app/cli/commands.hpp"
#include "core/error.hpp"
#include "io/png.hpp"

namespace ll::cli {

namespace {

struct RenderArgs {
  RenderCliOptions r;
  LensCliOptions lens;  // issue 5
  std::string output;
  int frames = 1;
  bool stats = false;
};

std::filesystem::path framePath(const std::filesystem::path& out, int i) {
  char num[16];
  std::snprintf(num, sizeof num, "_%04d", i);
  std::filesystem::path p = out;
  std::string ext = p.extension().string();
  if (ext.empty()) ext = ".png";
  return p.parent_path() / (p.stem().string() + num + ext);
}

int runRender(const RenderArgs& a, const Context& ctx) {
  if (a.frames < 1 || a.frames > 100000) throw InputError("", "--frames", "expected 1..100000 frames");
  std::filesystem::path out(a.output);
  if (out.extension() != ".png" && out.extension() != ".PNG")
    throw InputError(a.output, "-o", "expected a .png output file");
  RenderSetup s = makeRenderSetup(a.r, ctx.threads);
  applyLensOptions(a.lens, s);
  Image img;
  for (int i = 0; i < a.frames; ++i) {
    render::ViewSpec v = s.view;
    v.azimuthDeg += 360.0 * double(i) / double(a.frames);
    render::Camera cam = render::makeViewCamera(v, s.renderer->geometry());
    render::FrameStats st = renderFrame(s, cam, img);
    std::filesystem::path p = a.frames == 1 ? out : framePath(out, i);
    io::writePng(img, p);
    if (!ctx.quiet || a.stats)
      std::fprintf(stderr, "%s: %dx%d %.1f ms, %.2f M samples, %.1f%% skipped (%s)\n", p.string().c_str(),
                   img.width(), img.height(), st.ms, double(st.samples) * 1e-6, 100.0 * st.skippedShare(),
                   backendLabel(s).c_str());
  }
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<RenderArgs>();
  auto* sub = app.add_subcommand("render", "Direct volume rendering of a CT or MRI volume to PNG");
  addRenderOptions(*sub, args->r);
  addLensOptions(*sub, args->lens);
  sub->add_option("-o,--output", args->output, "Output PNG (a turntable writes OUT_0000.png, ...)")->required();
  sub->add_option("--frames", args->frames, "Turntable frames (360/N degrees apart)")->capture_default_str();
  sub->add_flag("--stats", args->stats, "Print frame statistics even with --quiet");
  sub->callback([args, &ctx] { ctx.run = [args, &ctx] { return runRender(*args, ctx); }; });
}

}  // namespace ll::cli
