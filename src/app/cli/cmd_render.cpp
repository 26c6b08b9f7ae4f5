// `layerlens render INPUT [options] -o out.png`: one image; or a turntable of N frames into a
// folder (-o DIR: DIR/frame_0000.png, ...: the camera turns 360/N degrees about the view-up
// axis); or with --replay REC the movie of a recorded hand session: N frames of the view state
// the session drives (left hand turns/moves the head, right index steers the lens and the layer);
// or with --session FILE the 3D view of a saved viewer session, as the viewer shows it.
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/cli/cli_render_options.hpp"
#include "app/cli/commands.hpp"
#include "app/controller/replay_session.hpp"
#include "app/controller/view_mapping.hpp"
#include "app/viewer/core/cpu_frame_renderer.hpp"
#include "app/viewer/core/render_worker.hpp"
#include "app/viewer/core/scene.hpp"
#include "app/viewer/core/session.hpp"
#include "gesture/recording.hpp"
#include "core/error.hpp"
#include "io/png.hpp"
#include "video/movie.hpp"

namespace ll::cli {

namespace {

struct RenderArgs {
  RenderCliOptions r;  // input, reading, TF, view, quality, lenses (issue 5), backend
  std::string output;
  int frames = 1;
  bool stats = false;
  std::string replay;       // a hand recording: render what it does to the view
  bool leftHanded = false;  // with --replay: swap the hands
  std::string session;      // a viewer session: its input and 3D view (replaces INPUT)
  std::string movie;        // the turntable or replay as one MP4 instead of PNG frames
  int movieFps = 30;
  bool framesGiven = false;  // --frames on the command line (a movie defaults to kMovieFrames)
};

// Frame i of a turntable or replay: DIR/frame_0000.png, ...
std::filesystem::path framePath(const std::filesystem::path& dir, int i) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.png", i);
  return dir / name;
}

// A movie without --frames: 4 s at 30 fps.
constexpr int kMovieFrames = 120;

// Where the frames of a turntable or replay go: DIR/frame_0000.png, ... or one MP4 (--movie),
// which is started at the first frame (its size) and appears only when finish() succeeds.
class FrameSink {
 public:
  FrameSink(std::filesystem::path dir, std::filesystem::path movie, int fps)
      : dir_(std::move(dir)), movie_(std::move(movie)), fps_(fps) {}
  std::filesystem::path put(int i, const Image& img) {
    if (movie_.empty()) {
      std::filesystem::path p = framePath(dir_, i);
      io::writePng(img, p);
      return p;
    }
    if (!writer_) writer_ = std::make_unique<video::MovieWriter>(movie_, img.width(), img.height(), video::MovieOptions{fps_});
    writer_->add(img);
    return movie_;
  }
  void finish() {
    if (writer_) writer_->finish();
  }

 private:
  std::filesystem::path dir_, movie_;
  int fps_;
  std::unique_ptr<video::MovieWriter> writer_;
};


bool isPng(const std::filesystem::path& p) { return p.extension() == ".png" || p.extension() == ".PNG"; }

void report(const Context& ctx, const RenderArgs& a, const std::filesystem::path& p, const Image& img,
            const render::FrameStats& st, const RenderSetup& s) {
  char line[1024];
  std::snprintf(line, sizeof line, "%s: %dx%d %.1f ms, %.2f M samples, %.1f%% skipped (%s)", p.string().c_str(), img.width(),
                img.height(), st.ms, double(st.samples) * 1e-6, 100.0 * st.skippedShare(), backendLabel(s).c_str());
  if (ctx.quiet && a.stats)
    std::fprintf(stderr, "%s\n", line);  // --stats: even with --quiet (which drops info lines)
  else
    ctx.sinks().info(line);  // above the progress bar
}

// The view states of the recorded session at N evenly spaced times, mapped to camera, model
// pose and lenses exactly as the viewer maps them (app/viewer/core/view_mapping).
int runReplay(const RenderArgs& a, const Context& ctx, RenderSetup& s, FrameSink& sink) {
  gesture::Recording rec = gesture::readRecording(a.replay);
  app::ReplayOptions opts;
  opts.initial.layerCount = int(s.tf.bands.size());
  opts.initial.camera.azimuthDeg = s.view.azimuthDeg;
  opts.initial.camera.elevationDeg = s.view.elevationDeg;
  opts.initial.camera.zoom = s.view.zoom;
  if (!opts.initial.lenses.empty()) {
    opts.initial.lenses[0].layer = int(s.tf.bands.size()) - 1;
    opts.initial.layer = opts.initial.lenses[0].layer;
  }
  if (a.leftHanded) opts.recognizer.leftHanded = true;
  std::vector<app::ViewState> states = app::replaySession(rec, a.frames, opts);
  const Box bounds = s.volume->worldBounds();
  const int w = s.view.width, h = s.view.height;
  const render::Projection proj = s.view.projection;
  Image img;
  ctx.sinks().report("replay", 0.0);
  for (std::size_t i = 0; i < states.size(); ++i) {
    app::RenderView rv = app::renderViewFor(states[i], bounds, w, h, proj, int(s.tf.bands.size()));
    s.renderer->setLenses(rv.lenses);
    render::FrameStats st = renderFrame(s, rv.camera, rv.worldFromModel, img);
    std::filesystem::path p = sink.put(int(i), img);
    report(ctx, a, p, img, st, s);
    ctx.sinks().report("replay", double(i + 1) / double(states.size()));
  }
  sink.finish();
  return 0;
}

// The 3D view of a viewer session, rendered the way the viewer renders its sharp pass (the same
// snapshot, app::snapshotFor, through the same adapter, app::CpuFrameRenderer), so the image is
// the viewer's pixel for pixel.
int runSession(const RenderArgs& a, const Context& ctx, const std::filesystem::path& out) {
  if (!a.r.volume.empty())
    throw InputError(a.r.volume, "INPUT", "expected no INPUT with --session (the session names its input)");
  if (a.frames != 1 || !a.replay.empty())
    throw InputError(a.session, "--session", "renders one image: expected no --frames or --replay with it");
  if (!a.r.clip.empty())
    throw InputError(a.session, "--clip", "expected no --clip with --session (the session holds its clip planes)");
  app::Session session = app::loadSession(a.session);
  io::ReadOptions read = scene::toReadOptions(a.r.read);
  read.frame = session.frame;
  app::Scene scene = app::loadScene(session.input, "", read);
  app::CpuFrameRenderer renderer(scene.volume, ctx.threads, render::resolveIsa(parseName(render::kSimdLevelNames, a.r.isa, "--isa")),
                                 scene.labelSampling, true, scene::rendererMemoryCap(a.r.read));
  app::RenderSnapshot snap = app::snapshotFor(session, scene.volume->worldBounds());
  snap.tfGeneration = 1;
  std::atomic<bool> cancel{false};
  Image img;
  app::FrameStats st;
  renderer.render(snap, app::RenderWorker::sharpestDivisor(snap.progressive), 1.f, cancel, img, st);
  io::writePng(img, out);
  char line[512];
  std::snprintf(line, sizeof line, "%s: %dx%d %.1f ms (session %s)", out.string().c_str(), img.width(), img.height(), st.ms,
                a.session.c_str());
  if (ctx.quiet && a.stats) std::fprintf(stderr, "%s\n", line);
  else ctx.sinks().info(line);
  return 0;
}

int runRender(RenderArgs a, const Context& ctx) {
  const bool movie = !a.movie.empty();
  if (movie == !a.output.empty())
    throw InputError("command line", "--output", "expected one of -o FILE.png|DIR and --movie FILE.mp4");
  if (movie) {
    if (!a.session.empty()) throw InputError(a.movie, "--movie", "expected no --session (a session is one image)");
    if (!video::moviesAvailable())
      throw InputError(a.movie, "--movie", "movies are " + video::movieEncoderDescription());
    if (!a.framesGiven) a.frames = kMovieFrames;
    if (a.frames < 2 && a.replay.empty()) throw InputError(a.movie, "--frames", "expected at least 2 frames for a movie");
  }
  if (a.frames < 1 || a.frames > 100000) throw InputError("", "--frames", "expected 1..100000 frames");
  // -o is a file where one file is written, a folder where several are.
  const std::filesystem::path out(a.output);
  const bool several = (a.frames > 1 || !a.replay.empty()) && !movie;
  if (!several && !movie && !isPng(out)) throw InputError(a.output, "--output", "expected a .png file for one image");
  if (several && isPng(out))
    throw InputError(a.output, "--output", "expected a folder for several frames (" + std::string(a.replay.empty() ? "--frames" : "--replay") +
                                               " writes DIR/frame_0000.png, ...)");
  if (several && std::filesystem::exists(out) && !std::filesystem::is_directory(out))
    throw InputError(a.output, "--output", "expected a folder, found a file");
  if (!a.session.empty()) return runSession(a, ctx, out);
  if (a.r.volume.empty()) throw InputError("command line", "INPUT", "expected an input volume (or --session FILE)");
  RenderSetup s = makeRenderSetup(a.r, ctx.threads, ctx.quiet);
  s.renderer->setProgress(ctx.sinks().progress);  // the gradient grid of a big volume
  if (several) std::filesystem::create_directories(out);
  Image img;
  FrameSink sink(out, a.movie, a.movieFps);
  if (!a.replay.empty()) return runReplay(a, ctx, s, sink);
  if (a.frames > 1) ctx.sinks().report("turntable", 0.0);
  for (int i = 0; i < a.frames; ++i) {
    render::ViewSpec v = s.view;
    v.azimuthDeg += 360.0 * double(i) / double(a.frames);
    render::Camera cam = render::makeViewCamera(v, s.renderer->geometry());
    render::FrameStats st = renderFrame(s, cam, img);
    std::filesystem::path p;
    if (a.frames == 1 && !movie) io::writePng(img, p = out);
    else p = sink.put(i, img);
    report(ctx, a, p, img, st, s);
    if (a.frames > 1) ctx.sinks().report("turntable", double(i + 1) / double(a.frames));
  }
  sink.finish();
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<RenderArgs>();
  auto* sub = app.add_subcommand("render", "Direct volume rendering of a CT or MRI volume to PNG");
  addRenderOptions(*sub, args->r);
  sub->add_option("-o,--output", args->output,
                  "Output: a .png file for one image; a folder for --frames N > 1 or --replay (frame_0000.png, ...)");
  sub->add_option("--frames", args->frames, "Turntable frames (360/N degrees apart)")->capture_default_str();
  sub->add_flag("--stats", args->stats, "Print frame statistics even with --quiet");
  sub->add_option("--replay", args->replay,
                  "Hand recording (leapjs-playback JSON or LayerLens JSON lines): render --frames N frames of what "
                  "the session does to the view (model pose, lens, layer) into the -o folder");
  sub->add_flag("--left-handed", args->leftHanded, "With --replay: the right hand turns the head, the left steers the lens");
  // INPUT is optional here: a session names its own.
  sub->get_option("INPUT")->required(false);
  sub->add_option("--session", args->session,
                  "A viewer session (JSON, saved by `layerlens view`): render its 3D view (input, TF, lenses, camera, "
                  "size) as the viewer shows it; no INPUT")
      ->check(CLI::ExistingFile);
  sub->add_option("--movie", args->movie,
                  "Write the turntable (--frames, default " + std::to_string(kMovieFrames) +
                      ") or the --replay as one MP4 instead of PNGs (H.264 where FFmpeg has an encoder for it, "
                      "else MPEG-4 part 2; needs LayerLens built with FFmpeg)");
  sub->add_option("--movie-fps", args->movieFps, "Frames per second of --movie")->capture_default_str();
  sub->callback([args, sub, &ctx] {
    args->framesGiven = sub->count("--frames") > 0;
    ctx.run = [args, &ctx] { return runRender(*args, ctx); };
  });
}

}  // namespace ll::cli
