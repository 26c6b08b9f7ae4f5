// `layerlens bench INPUT [render options] [--frames N] [--warmup K] [--json]`: renders a
// turntable after K warm-up frames and reports median / min / max ms per frame, fps, samples per
// second and the share of samples skipped. It takes the whole render option set (lenses,
// sampling, --preintegrated, --coarse, ...): what `render` can draw, `bench` can time.
#include <nlohmann/json.hpp>

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "app/cli/cli_render_options.hpp"
#include "app/cli/commands.hpp"
#include "core/error.hpp"
#include "render/cpu/cpu_renderer.hpp"
#include "render/cuda/cuda_renderer.hpp"

namespace ll::cli {

namespace {

// Process CPU time (all threads), ms: on a shared machine the CPU time a frame takes is steadier
// than its wall time (other jobs' time slices are not in it).
double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

struct BenchArgs {
  RenderCliOptions r;
  int frames = 24, warmup = 1;
  bool json = false, perFrame = false;
};

int runBench(const BenchArgs& a, const Context& ctx) {
  if (a.frames < 1 || a.frames > 100000) throw InputError("", "--frames", "expected 1..100000 frames");
  if (a.warmup < 0) throw InputError("", "--warmup", "expected 0 or more frames");
  RenderSetup s = makeRenderSetup(a.r, ctx.threads, ctx.quiet || a.json);
  // The backend's own figures (null when the other backend renders).
  const auto* cuda = dynamic_cast<const render::CudaRenderer*>(s.renderer.get());
  const auto* cpu = dynamic_cast<const render::CpuRenderer*>(s.renderer.get());
  Image img;
  auto cameraFor = [&](int i) {
    render::ViewSpec v = s.view;
    v.azimuthDeg += 360.0 * double(i) / double(a.frames);
    return render::makeViewCamera(v, s.renderer->geometry());
  };
  double warmMs = 0;
  for (int i = 0; i < a.warmup; ++i) warmMs += renderFrame(s, cameraFor(0), img).ms;
  s.renderer->waitForGradients();  // big volumes build it after the first frame: time the frames that use it
  std::vector<double> ms, frameTotalMs;
  std::uint64_t samples = 0, skipped = 0, rays = 0, shaded = 0, packetRays = 0;
  double totalMs = 0;
  const double cpu0 = processCpuMs();
  for (int i = 0; i < a.frames; ++i) {
    render::FrameStats st = renderFrame(s, cameraFor(i), img);
    ms.push_back(st.ms);
    if (cuda) frameTotalMs.push_back(cuda->lastTiming().totalMs);  // kernel + tables + download
    totalMs += st.ms;
    samples += st.samples;
    skipped += st.skipped;
    rays += st.rays;
    shaded += st.shaded;
    packetRays += st.packetRays;
    if (a.perFrame && !a.json) std::printf("frame %d azimuth=%.1f ms=%.2f samples=%llu\n", i, 360.0 * i / a.frames, st.ms, (unsigned long long)st.samples);
  }
  const double cpuPerFrame = (processCpuMs() - cpu0) / double(a.frames);
  std::vector<double> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  const double fps = median > 0 ? 1000.0 / median : 0.0;
  const double samplesPerS = totalMs > 0 ? double(samples) / (totalMs * 1e-3) : 0.0;
  const double skipShare = (samples + skipped) ? double(skipped) / double(samples + skipped) : 0.0;
  const auto& st = s.settings;
  const int rw = (s.view.width + st.downsample - 1) / st.downsample, rh = (s.view.height + st.downsample - 1) / st.downsample;
  if (a.json) {
    nlohmann::json j;
    j["volume"] = a.r.volume;
    j["tf"] = a.r.tf.empty() ? s.input.tfOrigin : a.r.tf;
    j["lenses"] = s.renderer->lenses().count;
    j["size"] = {s.view.width, s.view.height};
    j["render_size"] = {rw, rh};
    j["frames"] = a.frames;
    j["warmup"] = a.warmup;
    j["median_ms"] = median;
    j["min_ms"] = sorted.front();
    j["max_ms"] = sorted.back();
    j["mean_ms"] = totalMs / double(n);
    j["cpu_ms_per_frame"] = cpuPerFrame;
    j["fps"] = fps;
    j["samples_per_s"] = samplesPerS;
    j["samples_per_frame"] = double(samples) / double(n);
    j["shaded_per_frame"] = double(shaded) / double(n);
    j["skipped_share"] = skipShare;
    j["warmup_ms"] = warmMs;
    j["load_ms"] = s.loadMs;
    j["setup_ms"] = s.setupMs;
    j["gradient_build_ms"] = s.renderer->gradientBuildMs();
    if (cpu) j["gradient_storage"] = render::gradientStorageName(cpu->gradientStorage());
    j["threads"] = s.renderer->threads();
    // The instruction set the tiles ran (after --isa / LAYERLENS_ISA) and where: ratios between
    // machines or ISAs are only meaningful with both named.
    j["isa"] = s.renderer->isaName();
    j["simd"] = j["isa"];  // the older key, kept for scripts that read it
    j["cpu"] = render::cpuModelName();
    j["renderer_bytes"] = s.renderer->memoryBytes();
    // What the timed frames ran, not what the options allow: on-the-fly gradients and int32
    // volumes take the scalar march even with packets on (packetsApply).
    j["packets"] = rays > 0 && packetRays == rays;
    j["packet_ray_share"] = rays > 0 ? double(packetRays) / double(rays) : 0.0;
    j["shading"] = st.shading;
    j["step_vox"] = st.stepVoxels * st.stepScale;
    j["skipping"] = st.emptySpaceSkipping;
    j["gradients"] = a.r.gradients;
    j["visible_brick_share"] = s.renderer->visibleBrickShare();
    j["backend"] = s.renderer->backendName();
    if (cuda) {  // ms above: CUDA events around the kernel; upload and download excluded
      std::sort(frameTotalMs.begin(), frameTotalMs.end());
      j["device"] = cuda->deviceInfo().name;
      j["cuda_volume"] = a.r.cudaVolume;
      j["upload_ms"] = cuda->uploadMs();
      j["frame_total_median_ms"] = frameTotalMs[frameTotalMs.size() / 2];
    }
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("size=%dx%d render=%dx%d frames=%d median_ms=%.2f min_ms=%.2f max_ms=%.2f fps=%.2f "
                "samples_per_s=%.3g skipped=%.1f%% threads=%d isa=%s shading=%s step=%.2g warmup_ms=%.1f "
                "gradient_build_ms=%.1f backend=%s cpu_ms_per_frame=%.1f renderer_mb=%.1f cpu='%s'\n",
                s.view.width, s.view.height, rw, rh, a.frames, median, sorted.front(), sorted.back(), fps, samplesPerS,
                100.0 * skipShare, s.renderer->threads(), s.renderer->isaName().c_str(),
                st.shading ? "on" : "off", double(st.stepVoxels * st.stepScale), warmMs,
                s.renderer->gradientBuildMs(), backendLabel(s).c_str(), cpuPerFrame,
                double(s.renderer->memoryBytes()) / 1048576.0, render::cpuModelName().c_str());
  }
  return 0;
}

}  // namespace

void addBenchCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<BenchArgs>();
  auto* sub = app.add_subcommand("bench", "Time the renderer on a turntable (median/min/max ms, fps, samples/s)");
  addRenderOptions(*sub, args->r);
  sub->add_option("--frames", args->frames, "Timed frames (a full turn, 360/N degrees apart)")->capture_default_str();
  sub->add_option("--warmup", args->warmup, "Untimed frames before timing")->capture_default_str();
  sub->add_flag("--json", args->json, "Print one JSON object");
  sub->add_flag("--per-frame", args->perFrame, "Print every frame's time");
  sub->callback([args, &ctx] { ctx.run = [args, &ctx] { return runBench(*args, ctx); }; });
}

}  // namespace ll::cli
