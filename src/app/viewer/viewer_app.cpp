#include "app/viewer/viewer_app.hpp"

// GCC 12 reports a false -Wmaybe-uninitialized inside std::vector's copy of the initializer list
// of ViewState::lenses (a default member initializer) when it inlines ViewState's constructor.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <epoxy/gl.h>
// GLFW after epoxy: epoxy provides the GL declarations.
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <utility>
#include <optional>
#include <thread>

#include "app/viewer/core/hand_source.hpp"
#include "gesture/leap_client.hpp"
#include "gesture/recognizer.hpp"
#include "app/viewer/core/cpu_frame_renderer.hpp"
#include "app/viewer/core/render_worker.hpp"
#include "app/viewer/core/viewer_renderers.hpp"
#include "app/controller/view_mapping.hpp"
#include "app/viewer/gl_image_quad.hpp"
#include "app/viewer/gui_state.hpp"
#include "app/viewer/panels.hpp"
#include "app/viewer/screenshot.hpp"
#include "app/viewer/slice_panes.hpp"
#include "app/viewer/thread_cpu.hpp"
#include "app/viewer/core/movie_recorder.hpp"
#include "app/viewer/core/recent_files.hpp"
#include "app/controller/replay_session.hpp"
#include "app/viewer/core/session.hpp"
#include "app/viewer/core/slice_view.hpp"
#include "render/kernel/lens_classifier.hpp"
#include "core/error.hpp"
#include "lens/lens_tf.hpp"

namespace ll::app {
namespace {

constexpr float kPanelWidth = 380.f;

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string timestampedName() {
  std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "layerlens-%Y%m%d-%H%M%S.png", std::localtime(&t));
  return buf;
}

// GLFW, the window, the GL context and ImGui, torn down in reverse order.
class Window {
 public:
  Window(int w, int h, bool vsync) {
    glfwSetErrorCallback([](int code, const char* msg) { std::fprintf(stderr, "glfw error %d: %s\n", code, msg); });
    if (!glfwInit()) return;
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(w, h, "LayerLens", nullptr, nullptr);
    if (!window_) return;
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(vsync ? 1 : 0);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the user's files
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    ok_ = true;
  }
  ~Window() {
    if (ok_) {
      ImGui_ImplOpenGL3_Shutdown();
      ImGui_ImplGlfw_Shutdown();
      ImGui::DestroyContext();
    }
    if (window_) glfwDestroyWindow(window_);
    glfwTerminate();
  }
  bool ok() const { return ok_; }
  GLFWwindow* get() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
  bool ok_ = false;
};

class Viewer {
 public:
  Viewer(const ViewerOptions& o, Scene scene, ViewerRenderers renderers, GLFWwindow* win,
         const std::optional<Session>& session)
      : opt_(o), scene_(std::move(scene)), win_(win), quad_() {
    bounds_ = scene_.volume->worldBounds();
    frameSlider_ = scene_.frame;
    gui_.scene = &scene_;
    gui_.edit.tf = scene_.tf;
    gui_.bandVisible.assign(scene_.tf.bands.size(), 1);
    ViewState initial;
    initial.layerCount = std::max(1, int(scene_.tf.bands.size()));
    initial.layer = initialLayer(o.layer);
    initial.camera = cameraFor(scene_.view);  // the default view every command starts from
    for (auto& l : initial.lenses) l.layer = initial.layer;
    gui_.controller = Controller(ControllerParams{}, initial);
    gui_.showUi = !o.hideUi;
    // While the cursor, the lens or the head keeps moving, the 3D view stays coarse: a refinement
    // pass would be cancelled by the next frame's snapshot and only take the GUI thread's cores.
    gui_.edit.progressive.settleMs = 100.f;
    worker_ = std::make_unique<RenderWorker>(std::move(renderers.frames));
    gui_.stats.renderer = worker_->rendererName();
    picker_ = std::move(renderers.picker);
    renderersOwnBytes_ = renderers.ownBytes;
    gui_.slices.layout = o.layout;
    gui_.slices.convention = o.convention;
    gui_.slices.wl = autoWindowLevel(scene_.histogram);
    gui_.moveCursor(bounds_.center());
    if (session) applySession(*session);
    if (o.lookHere) gui_.slices.lookHere = true;
    gui_.haveReplay = !o.replay.empty();
    gui_.recent = addRecentFile(readRecentFiles(recentFilesPath()), o.session.empty() ? scene_.source : o.session);
    writeRecentFiles(gui_.recent, recentFilesPath());
    std::error_code ec;
    gui_.dialogFolder = std::filesystem::absolute(scene_.source, ec).parent_path().string();
    // Files dropped on the window are opened by the GUI loop (the callback only queues the path).
    glfwSetWindowUserPointer(win_, this);
    glfwSetDropCallback(win_, [](GLFWwindow* w, int n, const char** paths) {
      if (n > 0 && paths[0]) static_cast<Viewer*>(glfwGetWindowUserPointer(w))->gui_.openRequested = paths[0];
    });
    if (!o.replay.empty()) {
      replay_.emplace(o.replay, o.replaySpeed, o.replayLoop);
      gui_.hands.source = "replay " + o.replay.filename().string();
      gui_.hands.connected = true;
    } else if (o.leapUrl != "off" && !o.leapUrl.empty()) {
      gesture::LeapClientOptions lo;
      lo.url = o.leapUrl;
      // No callback: the client queues frames (bounded, drops counted) and the GUI drains the
      // queue every frame without waiting on the network.
      live_ = std::make_unique<gesture::LeapClient>(lo);
      live_->start();
      gui_.hands.source = "live " + o.leapUrl;
      gui_.hands.live = true;
    }
  }

  int run() {
    auto t0 = Clock::now();
    auto lastFrame = Clock::now();
    std::int64_t frames = 0;
    for (;;) {
      glfwPollEvents();
      const bool finishing = opt_.exitAfterFrames > 0 && frames + 1 >= opt_.exitAfterFrames;
      if (glfwWindowShouldClose(win_) && !finishing) break;
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();

      int fbw = 0, fbh = 0;
      glfwGetFramebufferSize(win_, &fbw, &fbh);
      const ImVec2 disp = ImGui::GetIO().DisplaySize;
      const float sx = disp.x > 0 ? float(fbw) / disp.x : 1.f, sy = disp.y > 0 ? float(fbh) / disp.y : 1.f;
      // The render view: right of the panel column (whole window when the panels are hidden).
      const float vx = gui_.showUi ? std::min(kPanelWidth, disp.x * 0.5f) : 0.f;
      panes_ = layoutPanes(gui_.slices.layout, PaneRect{vx, 0.f, std::max(1.f, disp.x - vx), std::max(1.f, disp.y)});
      // The 3D view's pane (the slices layout has none: nothing is rendered then).
      const PaneRect& p3 = panes_.pane[kPane3d];
      has3d_ = p3.w > 0 && p3.h > 0;
      view_ = has3d_ ? Rect{p3.x, p3.y, p3.w, p3.h} : Rect{vx, 0.f, 1.f, 1.f};

      if (!finishing) {
        handleMouse();
        handleKeys();
        handleHands(seconds(t0));
        handleSessionRequests();
        if (frames == 1 && !opt_.drop.empty()) gui_.openRequested = opt_.drop.string();
        if (frames == 1 && opt_.clipDrag.size() == 2 && has3d_) {
          setClipTool(true);
          dragClipPlane(opt_.clipDrag[0], opt_.clipDrag[1], false);
        }
        if (!gui_.openRequested.empty()) openFile(std::exchange(gui_.openRequested, std::string()));
        if (gui_.movieRequested != GuiState::MovieRequest::None) recordMovieNow();
        if (opt_.sweepCursor) sweepCursor(frames);
      }
      drawFileDialog(gui_);
      drawAlert(gui_, view_.x, view_.y, view_.w);
      if (gui_.showUi) drawPanels(vx, disp.y);
      if (has3d_) {
        drawOverlay(gui_, view_.x, view_.y, view_.w, view_.h);
        drawCursorMarker();
        drawClipOutline();
      }
      slices_->draw(gui_, panes_, footprint(), generation_);

      // Full-quality render size in framebuffer pixels.
      const int rw = std::max(1, int(std::lround(view_.w * sx))), rh = std::max(1, int(std::lround(view_.h * sy)));
      if (rw != renderW_ || rh != renderH_) {
        renderW_ = rw;
        renderH_ = rh;
        gui_.touch();
      }
      if (!lensPlaced_ && has3d_) placeInitialLens();
      gui_.edit.settings.clip = clipPlanesOf(gui_.clipUi, bounds_);
      if (gui_.slices.lookHere && has3d_)
        lookHere(gui_.controller.state(), bounds_, renderW_, renderH_, gui_.projection, gui_.slices.cursor,
                 gui_.slices.lookHereDepthMm);
      if (has3d_ && (gui_.dirty || viewChanged())) submit();
      if (finishing) worker_->waitIdle(300.0);  // the screenshot shows the sharp frame
      if (auto f = worker_->takeFrame()) quad_.upload(f->image);

      ImGui::Render();
      glViewport(0, 0, fbw, fbh);
      glClearColor(0.05f, 0.05f, 0.06f, 1.f);
      glClear(GL_COLOR_BUFFER_BIT);
      if (has3d_)
        quad_.draw(int(std::lround(view_.x * sx)), int(std::lround(fbh - (view_.y + view_.h) * sy)), rw, rh);
      slices_->drawImages(fbh, sx, sy);
      glViewport(0, 0, fbw, fbh);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

      if (gui_.screenshotRequested || (finishing && !opt_.screenshot.empty())) {
        std::filesystem::path p = finishing && !opt_.screenshot.empty() ? opt_.screenshot
                                                                         : std::filesystem::path(timestampedName());
        try {
          writeScreenshot(p, fbw, fbh);
          gui_.message = "screenshot " + p.string();
        } catch (const std::exception& e) {
          gui_.message = e.what();
          if (finishing) throw;
        }
        gui_.screenshotRequested = false;
      }
      glfwSwapBuffers(win_);
      ++frames;

      // Statistics and a 60 fps cap: the render thread needs the cores more than the GUI.
      double dt = std::chrono::duration<double>(Clock::now() - lastFrame).count();
      if (dt < 1.0 / 60) std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / 60 - dt));
      auto now = Clock::now();
      double frameS = std::chrono::duration<double>(now - lastFrame).count();
      lastFrame = now;
      gui_.stats.guiFrameMs = gui_.stats.guiFrameMs * 0.9 + frameS * 1e3 * 0.1;
      gui_.stats.guiFps = gui_.stats.guiFrameMs > 0 ? 1000.0 / gui_.stats.guiFrameMs : 0;
      gui_.stats.worker = worker_->stats();
      if (opt_.printStats) {
        frameMs_.push_back(frameS * 1e3);
        const double cpu = threadCpuMs();
        frameCpuMs_.push_back(cpu - lastCpuMs_);
        lastCpuMs_ = cpu;
        if (frameMs_.size() == statsSkip()) {
          cpuAtSkip_ = threadCpuByRole();
          busyMsAtSkip_ = worker_->stats().busyMs;
        }
      }
      if (finishing) break;
    }
    if (opt_.printStats) printStats();
    return 0;
  }

 private:
  // Frames left out of the statistics (start-up): the first fifth of --exit-after-frames, at most 30.
  std::size_t statsSkip() const {
    return opt_.exitAfterFrames > 0 ? std::min<std::size_t>(std::size_t(opt_.exitAfterFrames) / 5, 30) : 30;
  }

  // Frame statistics of the window (--print-stats), leaving out the first statsSkip() frames.
  void printStats() const {
    const std::size_t skip = std::min(statsSkip(), frameMs_.size());
    std::vector<double> ms(frameMs_.begin() + std::ptrdiff_t(skip), frameMs_.end());
    if (ms.empty()) return;
    double sum = 0;
    for (double m : ms) sum += m;
    std::sort(ms.begin(), ms.end());
    const double p95 = ms[std::min(ms.size() - 1, std::size_t(0.95 * double(ms.size())))];
    const WorkerStats w = worker_->stats();
    double cpu = 0;
    for (std::size_t i = skip; i < frameCpuMs_.size(); ++i) cpu += frameCpuMs_[i];
    std::printf("gui thread: %.2f CPU ms per frame; slices: %.2f CPU ms per texture remade\n",
                cpu / double(std::max<std::size_t>(1, frameCpuMs_.size() - skip)),
                slices_->remakes() ? slices_->remakeCpuMs() / double(slices_->remakes()) : 0.0);
    std::printf("window: %zu frames, mean %.1f ms (%.1f fps), 95th percentile %.1f ms (%.1f fps), worst %.1f ms; "
                "slice textures remade %llu; 3D passes %llu done, %llu cancelled\n",
                ms.size(), sum / double(ms.size()), 1000.0 * double(ms.size()) / sum, p95, 1000.0 / p95, ms.back(),
                (unsigned long long)slices_->remakes(), (unsigned long long)w.framesDone,
                (unsigned long long)w.passesCancelled);
    // CPU per frame by thread role (from /proc: 10 ms ticks, so over many frames), and the render
    // thread's pass time per window frame.
    const ThreadCpuMs now = threadCpuByRole();
    const double frames = double(ms.size());
    std::printf("cpu ms per frame: gui thread %.1f, render threads %.1f, llvmpipe %.1f; render passes %.1f wall ms per "
                "frame\n",
                (now.gui - cpuAtSkip_.gui) / frames, (now.render - cpuAtSkip_.render) / frames,
                (now.gl - cpuAtSkip_.gl) / frames, (w.busyMs - busyMsAtSkip_) / frames);
    std::fflush(stdout);
  }

  // --sweep-cursor: a Lissajous path through the middle 80 % of the volume's box, one step a
  // frame, through the same call a slice drag makes.
  void sweepCursor(std::int64_t frame) {
    const double t = double(frame) * 0.05;
    const Vec3 c = bounds_.center(), h = bounds_.size() * 0.4;
    gui_.moveCursor(Vec3{c.x + h.x * std::sin(t), c.y + h.y * std::sin(1.3 * t + 0.5), c.z + h.z * std::sin(0.7 * t + 1.0)});
  }

  // The Movie panel's request, recorded now (the window waits: frames render at the view's size).
  void recordMovieNow() {
    const GuiState::MovieRequest what = std::exchange(gui_.movieRequested, GuiState::MovieRequest::None);
    try {
      std::vector<ViewState> states;
      if (what == GuiState::MovieRequest::Replay && !opt_.replay.empty()) {
        ReplayOptions ro;
        ro.initial = gui_.controller.state();
        states = replaySession(gesture::readRecording(opt_.replay), gui_.movieFrames, ro);
      } else {
        states = turntableStates(gui_.controller.state(), gui_.movieFrames);
      }
      recordMovie(gui_.moviePath, states, currentSnapshot(), gui_.projection, scene_.volume, scene_.labelSampling,
                  std::max(2, renderW_), std::max(2, renderH_), gui_.movieFps, opt_.threads, {},
                  capLeft(opt_.renderMemoryCap, renderersOwnBytes_));
      gui_.message = "movie " + gui_.moviePath + " (" + std::to_string(states.size()) + " frames)";
    } catch (const std::exception& e) {
      gui_.alert = e.what();
    }
  }

  struct Rect {
    float x = 0, y = 0, w = 1, h = 1;
  };

  // --lens X,Y,R is in pixels of the 3D view's render image (the pane's own pixels, whatever the
  // layout), as `layerlens render --lens` is in pixels of its image; the lens state keeps
  // fractions of that image, so it is placed once the pane's size is known.
  void placeInitialLens() {
    lensPlaced_ = true;
    ViewState& v = gui_.controller.state();
    if (opt_.lens.size() != 3 || v.lenses.empty() || renderW_ <= 0 || renderH_ <= 0) return;
    LensState& l = v.lenses[0];
    l.x = opt_.lens[0] / double(renderW_);
    l.y = opt_.lens[1] / double(renderH_);
    l.radius = opt_.lens[2] / double(std::min(renderW_, renderH_));
  }

  int initialLayer(const std::string& spec) const {
    if (spec.empty()) return scene_.initialLayer;
    int j = findBand(scene_.tf, spec);
    if (j >= 0) return j;
    throw InputError("command line", "--layer", "expected a band name or index of the transfer function, got '" +
                                                    spec + "'");
  }

  // The snapshot of the GUI's current view (what submit() sends, what a click picks in).
  RenderSnapshot currentSnapshot() const {
    RenderSnapshot snap = snapshotFor(gui_.controller.state(), gui_.edit.tf, gui_.bandVisible, gui_.edit.settings,
                                      gui_.edit.progressive, gui_.projection, bounds_, std::max(1, renderW_),
                                      std::max(1, renderH_));
    snap.tfGeneration = gui_.edit.tfGeneration;
    snap.progressive = gui_.edit.progressive;
    return snap;
  }

  void submit() {
    RenderSnapshot snap = currentSnapshot();
    snap.generation = ++generation_;
    gui_.edit.camera = snap.camera;
    lastView_ = gui_.controller.state();
    lastSnap_ = snap;
    {
      // Towards the eye in the volume's frame: what a "view" clip plane faces.
      Mat4 modelFromWorld;
      if (invert(snap.worldFromModel, modelFromWorld))
        gui_.viewDirectionModel = normalize(modelFromWorld.transformVector(-Vec3(snap.camera.forward)));
    }
    worker_->submit(std::move(snap));
    gui_.dirty = false;
  }

  // The lens's region as the slices outline it (the last submitted view).
  LensFootprint footprint() const {
    LensFootprint f;
    f.camera = lastSnap_.camera;
    f.worldFromModel = lastSnap_.worldFromModel;
    f.lenses = lastSnap_.lenses;
    f.enabled = has3d_ && !lastSnap_.lenses.empty() && lastSnap_.camera.width > 0;
    return f;
  }

  // The cursor to the first visible sample under render pixel (px, py) of the 3D view.
  bool pickAt(double px, double py) {
    RenderSnapshot snap = currentSnapshot();
    std::optional<Vec3> hit = picker_->pick(snap, px, py);
    if (!hit) return false;
    gui_.moveCursor(*hit);
    return true;
  }

  // A marker at the cursor in the 3D view (where the displayed head puts it).
  void drawCursorMarker() {
    const Vec3f shown = Vec3f(lastSnap_.worldFromModel.transformPoint(gui_.slices.cursor));
    float px, py, depth;
    if (lastSnap_.camera.width <= 0 || !render::projectToImage(lastSnap_.camera, shown, px, py, depth)) return;
    const float x = view_.x + px * view_.w / float(lastSnap_.camera.width);
    const float y = view_.y + py * view_.h / float(lastSnap_.camera.height);
    if (x < view_.x || y < view_.y || x > view_.x + view_.w || y > view_.y + view_.h) return;
    ImDrawList* dl = ImGui::GetForegroundDrawList();
    const ImU32 col = IM_COL32(60, 255, 120, 230);
    dl->AddCircle(ImVec2(x, y), 6.f, col, 24, 1.5f);
    dl->AddLine(ImVec2(x - 10, y), ImVec2(x - 3, y), col, 1.5f);
    dl->AddLine(ImVec2(x + 3, y), ImVec2(x + 10, y), col, 1.5f);
    dl->AddLine(ImVec2(x, y - 10), ImVec2(x, y - 3), col, 1.5f);
    dl->AddLine(ImVec2(x, y + 3), ImVec2(x, y + 10), col, 1.5f);
  }

  static Vec3 clampToBox(const Vec3& p, const Box& b) {
    return {std::clamp(p.x, b.lo.x, b.hi.x), std::clamp(p.y, b.lo.y, b.hi.y), std::clamp(p.z, b.lo.z, b.hi.z)};
  }

  // Mouse in a slice pane: left click / drag moves the cursor, right drag sets window (x) and
  // level (y), the wheel pages through slices (one voxel a notch).
  void handleSliceMouse(int pane, ImVec2 m) {
    ImGuiIO& io = ImGui::GetIO();
    const SliceFrame f = slices_->frame(gui_, panes_, SliceAxis(pane));
    if (ImGui::IsMouseClicked(0) || ImGui::IsMouseClicked(1)) dragPane_ = pane;
    if (dragPane_ == pane && ImGui::IsMouseDown(0)) {
      // Only the in-plane coordinates move: the pane's own slice stays.
      Vec3 w = clampToBox(f.worldAt(m.x, m.y), bounds_);
      w = w - f.plane.normal * dot(w - gui_.slices.cursor, f.plane.normal);
      gui_.moveCursor(w);
    }
    if (dragPane_ == pane && ImGui::IsMouseDown(1) && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
      const double range = std::max(1e-6, scene_.histogram.hi - scene_.histogram.lo);
      WindowLevel& wl = gui_.slices.wl;
      wl.window = std::max(range * 1e-4, wl.window + double(io.MouseDelta.x) * range / 500.0);
      wl.level -= double(io.MouseDelta.y) * range / 500.0;
    }
    if (io.MouseWheel != 0) {
      const double step = sliceStepMm(*scene_.volume, f.plane);
      gui_.moveCursor(clampToBox(gui_.slices.cursor + f.plane.normal * (step * (io.MouseWheel > 0 ? 1.0 : -1.0)), bounds_));
    }
  }

  // The plane the clip tool drags: the active one, while the tool is on and that plane is.
  ClipUi* activeClipPlane() {
    if (!gui_.clipTool) return nullptr;
    ClipUi& u = gui_.clipUi[std::size_t(std::clamp(gui_.activeClip, 0, render::kMaxClipPlanes - 1))];
    return u.on ? &u : nullptr;
  }

  // `k` / the panel's box: the clip tool on or off (turned on, the active plane comes on).
  void setClipTool(bool on) {
    gui_.clipTool = on;
    if (on && startClipPlane(gui_.clipUi[std::size_t(std::clamp(gui_.activeClip, 0, render::kMaxClipPlanes - 1))],
                             gui_.viewDirectionModel))
      gui_.touch();
  }

  // A clip-tool drag of (dx, dy) render pixels over the view the user sees (the last submitted
  // one): along the plane's normal, or turning it with shift.
  void dragClipPlane(double dx, double dy, bool turn) {
    ClipUi* u = activeClipPlane();
    if (!u || lastSnap_.camera.width <= 0) return;
    const ClipDragView view{lastSnap_.camera, lastSnap_.worldFromModel};
    if (turn) {
      *u = clipUiOf(rotateClipPlane(view, clipPlaneOf(*u, bounds_), bounds_, dx, dy), bounds_);
    } else {
      moveClipUi(*u, clipDragOffsetMm(view, clipPlaneOf(*u, bounds_), bounds_, dx, dy), bounds_);
    }
    gui_.touch();
  }

  // The active plane's cut through the volume box, outlined in the 3D view while the clip tool
  // is on (brighter while it is dragged).
  void drawClipOutline() {
    const ClipUi* u = activeClipPlane();
    if (!u || lastSnap_.camera.width <= 0) return;
    const std::vector<Vec3> poly = clipPlaneOutline(clipPlaneOf(*u, bounds_), bounds_);
    std::vector<ImVec2> pts;
    for (const Vec3& p : poly) {
      float px, py, depth;
      if (!render::projectToImage(lastSnap_.camera, Vec3f(lastSnap_.worldFromModel.transformPoint(p)), px, py, depth))
        return;
      pts.emplace_back(view_.x + px * view_.w / float(lastSnap_.camera.width),
                       view_.y + py * view_.h / float(lastSnap_.camera.height));
    }
    if (pts.size() < 3) return;
    ImDrawList* dl = ImGui::GetForegroundDrawList();
    dl->PushClipRect(ImVec2(view_.x, view_.y), ImVec2(view_.x + view_.w, view_.y + view_.h), true);
    const ImU32 col = gui_.clipDragging ? IM_COL32(90, 220, 255, 255) : IM_COL32(90, 220, 255, 220);
    dl->AddPolyline(pts.data(), int(pts.size()), col, ImDrawFlags_Closed, gui_.clipDragging ? 2.5f : 1.5f);
    dl->PopClipRect();
  }

  // Something in the view state changed since the last submit (the controller has no change
  // flag; comparing the numbers catches every input path at once).
  bool viewChanged() const {
    const ViewState& a = gui_.controller.state();
    const ViewState& b = lastView_;
    auto same3 = [](const Vec3& p, const Vec3& q) { return p.x == q.x && p.y == q.y && p.z == q.z; };
    if (!same3(a.model.translation, b.model.translation) || a.model.rotation.w != b.model.rotation.w ||
        a.model.rotation.x != b.model.rotation.x || a.model.rotation.y != b.model.rotation.y ||
        a.model.rotation.z != b.model.rotation.z)
      return true;
    const CameraState &c = a.camera, &d = b.camera;
    if (c.azimuthDeg != d.azimuthDeg || c.elevationDeg != d.elevationDeg || c.zoom != d.zoom || c.panX != d.panX ||
        c.panY != d.panY || c.fovYDeg != d.fovYDeg)
      return true;
    if (a.lenses.size() != b.lenses.size() || a.layer != b.layer) return true;
    for (std::size_t i = 0; i < a.lenses.size(); ++i) {
      const LensState &l = a.lenses[i], &m = b.lenses[i];
      if (l.x != m.x || l.y != m.y || l.radius != m.radius || l.shape != m.shape || l.mode != m.mode ||
          l.softBorder != m.softBorder || l.layer != m.layer || l.enabled != m.enabled || l.depthNear != m.depthNear ||
          l.depthFar != m.depthFar)
        return true;
    }
    return false;
  }

  // Mouse in the 3D view -> controller (normalized view coordinates, y down); a left click that
  // does not move puts the cursor on the first visible sample under it. In a slice pane: the
  // cursor, window/level and paging. A drag stays with the pane it started in.
  void handleMouse() {
    ImGuiIO& io = ImGui::GetIO();
    const ImVec2 m = io.MousePos;
    const double x = (m.x - view_.x) / view_.w, y = (m.y - view_.y) / view_.h;
    Modifiers mods{io.KeyShift, io.KeyCtrl || io.KeySuper, io.KeyAlt};
    Controller& c = gui_.controller;
    c.setViewport(renderW_, renderH_);
    const MouseButton buttons[3] = {MouseButton::Left, MouseButton::Right, MouseButton::Middle};
    // Releases always reach the controller (a drag may end over a panel).
    for (int b = 0; b < 3; ++b)
      if (ImGui::IsMouseReleased(b)) c.mouseUp(buttons[b]);
    if (ImGui::IsMouseReleased(0)) gui_.clipDragging = false;
    if (ImGui::IsMouseReleased(0) && dragPane_ == kPane3d && has3d_) {
      const double moved = std::hypot(m.x - pressX_, m.y - pressY_);
      if (moved < 3.0) pickAt((pressX_ - view_.x) / view_.w * renderW_, (pressY_ - view_.y) / view_.h * renderH_);
    }
    if (!ImGui::IsMouseDown(0) && !ImGui::IsMouseDown(1) && !ImGui::IsMouseDown(2)) dragPane_ = -1;
    if (io.WantCaptureMouse) return;
    const int pane = dragPane_ >= 0 ? dragPane_ : paneAt(panes_, m.x, m.y);
    if (pane < 0) return;
    if (pane != kPane3d) {
      handleSliceMouse(pane, m);
      return;
    }
    for (int b = 0; b < 3; ++b)
      if (ImGui::IsMouseClicked(b)) {
        dragPane_ = kPane3d;
        pressX_ = m.x;
        pressY_ = m.y;
        // With the clip tool on, the left button drags the active plane instead of the head.
        if (b == 0 && activeClipPlane()) {
          gui_.clipDragging = true;
          continue;
        }
        c.mouseDown(buttons[b], x, y, mods);
      }
    if (gui_.clipDragging && ImGui::IsMouseDown(0) && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0))
      dragClipPlane(double(io.MouseDelta.x) * renderW_ / view_.w, double(io.MouseDelta.y) * renderH_ / view_.h,
                    io.KeyShift);
    if (io.MouseDelta.x != 0 || io.MouseDelta.y != 0) c.mouseMove(x, y, mods);
    // Ctrl (or Alt) + wheel resizes the active lens.
    if (io.MouseWheel != 0) c.wheel(io.MouseWheel, Modifiers{mods.shift, mods.ctrl || mods.alt, mods.alt});
  }

  // Keys -> controller ([ ] layer, r reset, l held / L toggle: lens follows the cursor, m lens
  // mode, s shape, n add lens, x remove, Tab next lens, + - radius); the viewer's own: h hides
  // the panels, p or F12 screenshot, Esc or q quits.
  void handleKeys() {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureKeyboard) return;
    Controller& c = gui_.controller;
    struct Map {
      int glfw;
      char key;
    };
    const Map keys[] = {{GLFW_KEY_LEFT_BRACKET, '['}, {GLFW_KEY_RIGHT_BRACKET, ']'}, {GLFW_KEY_R, 'r'},
                        {GLFW_KEY_M, 'm'},           {GLFW_KEY_S, 's'},             {GLFW_KEY_N, 'n'},
                        {GLFW_KEY_X, 'x'},           {GLFW_KEY_TAB, '\t'},          {GLFW_KEY_EQUAL, '+'},
                        {GLFW_KEY_KP_ADD, '+'},      {GLFW_KEY_MINUS, '-'},         {GLFW_KEY_KP_SUBTRACT, '-'}};
    for (const Map& k : keys)
      if (ImGui::IsKeyPressed(k.glfw, k.key == '[' || k.key == ']' || k.key == '+' || k.key == '-')) {
        if (k.key == 'n' && int(c.state().lenses.size()) >= kMaxLenses) continue;
        c.keyDown(k.key);
      }
    if (ImGui::IsKeyPressed(GLFW_KEY_L, false)) c.keyDown(io.KeyShift ? 'L' : 'l');
    if (ImGui::IsKeyReleased(GLFW_KEY_L)) c.keyUp('l');
    if (ImGui::IsKeyPressed(GLFW_KEY_H, false)) gui_.showUi = !gui_.showUi;
    // Layouts: 1 3d, 2 slices, 3 quad; c: the cursor to what the mouse shows in the 3D view;
    // o: the lens looks at the cursor (on / off).
    if (ImGui::IsKeyPressed(GLFW_KEY_1, false)) gui_.slices.layout = Layout::ThreeD;
    if (ImGui::IsKeyPressed(GLFW_KEY_2, false)) gui_.slices.layout = Layout::Slices;
    if (ImGui::IsKeyPressed(GLFW_KEY_3, false)) gui_.slices.layout = Layout::Quad;
    if (ImGui::IsKeyPressed(GLFW_KEY_C, false) && has3d_) {
      const ImVec2 m = io.MousePos;
      if (m.x >= view_.x && m.y >= view_.y && m.x < view_.x + view_.w && m.y < view_.y + view_.h)
        pickAt((m.x - view_.x) / view_.w * renderW_, (m.y - view_.y) / view_.h * renderH_);
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_O, false)) setLookHere(!gui_.slices.lookHere);
    if (ImGui::IsKeyPressed(GLFW_KEY_K, false)) setClipTool(!gui_.clipTool);
    if (gui_.resetViewRequested) {
      c.keyDown('r');
      gui_.resetViewRequested = false;
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_P, false) || ImGui::IsKeyPressed(GLFW_KEY_F12, false))
      gui_.screenshotRequested = true;
    if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false) || ImGui::IsKeyPressed(GLFW_KEY_Q, false))
      glfwSetWindowShouldClose(win_, GLFW_TRUE);
  }

  // Frames from the replay (its own clock) or the live client (its thread queues them).
  std::vector<gesture::HandFrame> pendingHandFrames(double now) {
    std::vector<gesture::HandFrame> frames;
    if (replay_) {
      frames = replay_->poll(now);
      gui_.hands.replayProgress = replay_->progress();
      gui_.hands.connected = !replay_->finished();
    } else if (live_) {
      frames = live_->takeFrames();
      gui_.hands.connected = live_->connected();
      gui_.hands.streamState = live_->state();
      gui_.hands.stream = live_->stats();
    }
    return frames;
  }

  void handleHands(double now) {
    std::vector<gesture::GestureEvent> events;
    for (auto& f : pendingHandFrames(now)) {
      ++gui_.hands.framesIn;
      gui_.hands.handsSeen = int(f.hands.size());
      recognizer_.update(f, events);
      gui_.hands.last = std::move(f);
      gui_.hands.haveFrame = true;
    }
    bool lensMoved = false;
    for (const auto& e : events) {
      applyGesture(e);
      lensMoved = lensMoved || e.type == gesture::EventType::Lens;
    }
    // The pointing finger drives the cursor too: the first visible sample under the lens centre
    // (seen through the lens without its depth limit, which "look here" then sets again).
    if (lensMoved && has3d_) {
      ViewState& v = gui_.controller.state();
      if (!v.lenses.empty()) {
        LensState& l = v.lenses[std::size_t(std::clamp(v.activeLens, 0, int(v.lenses.size()) - 1))];
        l.depthNear = l.depthFar = 0;
        pickAt(l.x * renderW_, l.y * renderH_);
      }
    }
  }

  // "Look here" on or off; off gives the active lens its whole cone back.
  void setLookHere(bool on) {
    gui_.slices.lookHere = on;
    ViewState& v = gui_.controller.state();
    if (!on && !v.lenses.empty()) {
      LensState& l = v.lenses[std::size_t(std::clamp(v.activeLens, 0, int(v.lenses.size()) - 1))];
      l.depthNear = l.depthFar = 0;
    }
  }

  // A file from the dialog, a drop or the recent list: a session (JSON with the session format)
  // or any input the resolver reads. A file that cannot be read leaves the view as it was and
  // says why in the window (and on stderr); the viewer never exits on bad input.
  void openFile(const std::string& path) {
    try {
      const std::filesystem::path p(path);
      if (p.extension() == ".json" && isSessionFile(p)) {
        gui_.sessionPath = path;
        openSession(p);
      } else {
        replaceScene(loadScene(p, "", openReadOptions()));
        gui_.message = "opened " + path;
      }
      gui_.alert.clear();
      gui_.recent = addRecentFile(gui_.recent, p);
      writeRecentFiles(gui_.recent, recentFilesPath());
    } catch (const std::exception& e) {
      gui_.alert = e.what();
      std::fprintf(stderr, "layerlens view: cannot open %s: %s\n", path.c_str(), e.what());
    }
  }

  // A file opened in the window is read with the command line's --mem-cap-gib (its RAW, DICOM
  // and frame options were for the command line's input).
  io::ReadOptions openReadOptions() const {
    io::ReadOptions r;
    r.memoryCap = opt_.read.memoryCap;
    return r;
  }

  static bool isSessionFile(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::string head(4096, '\0');
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));
    return head.find("\"layerlens-session\"") != std::string::npos;
  }

  // Restores a saved view (its input is the scene already loaded).
  void applySession(const Session& s) {
    gui_.edit.tf = s.tf;
    gui_.bandVisible = s.bandVisible;
    gui_.touchTf();
    ViewState v = s.view;
    v.layerCount = std::max(1, int(s.tf.bands.size()));
    gui_.controller = Controller(ControllerParams{}, v);
    gui_.projection = s.projection;
    gui_.edit.settings = s.settings;
    gui_.clipUi = {};
    for (int i = 0; i < s.settings.clip.count && i < render::kMaxClipPlanes; ++i)
      gui_.clipUi[std::size_t(i)] = clipUiOf(s.settings.clip.planes[i], bounds_);
    gui_.edit.progressive.quality = s.progressive.quality;
    gui_.slices = s.slices;
    ++gui_.cursorGeneration;
  }

  // The current view as a session (the render size is the 3D view's).
  Session captureSession() const {
    Session s;
    std::error_code ec;
    s.input = std::filesystem::absolute(scene_.source, ec);
    if (ec) s.input = scene_.source;
    s.frame = scene_.frame;
    s.tf = gui_.edit.tf;
    s.bandVisible = gui_.bandVisible;
    s.bandVisible.resize(s.tf.bands.size(), 1);
    s.view = gui_.controller.state();
    s.projection = gui_.projection;
    s.settings = gui_.edit.settings;
    s.progressive = gui_.edit.progressive;
    s.width = std::max(1, renderW_);
    s.height = std::max(1, renderH_);
    s.slices = gui_.slices;
    return s;
  }

  void handleSessionRequests() {
    if (gui_.sessionSaveRequested) {
      gui_.sessionSaveRequested = false;
      try {
        saveSession(captureSession(), gui_.sessionPath);
        gui_.message = "session saved to " + gui_.sessionPath;
      } catch (const std::exception& e) {
        gui_.message = e.what();
      }
    }
    if (gui_.sessionLoadRequested) {
      gui_.sessionLoadRequested = false;
      try {
        openSession(gui_.sessionPath);
      } catch (const std::exception& e) {
        gui_.alert = e.what();  // a bad session file must not close the viewer
      }
    }
  }

  // A session: its input (when another than the one shown), then its view. Throws on bad input.
  void openSession(const std::filesystem::path& file) {
    Session s = loadSession(file);
    std::error_code ec;
    if (!std::filesystem::equivalent(s.input, scene_.source, ec) || s.frame != scene_.frame) {
      io::ReadOptions read = scene_.read;
      read.frame = s.frame;
      replaceScene(loadScene(s.input, "", read));
    }
    applySession(s);
    gui_.message = "session " + file.string();
  }

  // Gesture events -> the controller (the same mapping `layerlens render --replay` uses); the
  // panel shows the poses.
  void applyGesture(const gesture::GestureEvent& e) {
    if (e.type == gesture::EventType::Pose)
      (e.side == gesture::Side::Left ? gui_.hands.leftPose : gui_.hands.rightPose) = gesture::poseName(e.pose);
    gui_.controller.apply(e);
  }

  void drawPanels(float width, float height) {
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(width, height));
    ImGui::Begin("LayerLens", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoTitleBar);
    ImGui::Text("%s", scene_.source.filename().string().c_str());
    ImGui::TextDisabled("TF: %s", scene_.tfOrigin.c_str());
    if (ImGui::IsItemHovered() && !scene_.why.empty()) ImGui::SetTooltip("%s", scene_.why.c_str());
    if (ImGui::CollapsingHeader("File")) drawFilePanel(gui_);
    if (scene_.frames > 1) {
      // A 4-D input: one 3-D frame at a time; releasing the slider reads the chosen frame.
      ImGui::SliderInt("frame", &frameSlider_, 0, scene_.frames - 1);
      if (ImGui::IsItemDeactivatedAfterEdit() && frameSlider_ != scene_.frame) loadFrame(frameSlider_);
    }
    if (ImGui::CollapsingHeader("Transfer function", ImGuiTreeNodeFlags_DefaultOpen)) drawTransferFunctionPanel(gui_);
    if (ImGui::CollapsingHeader("Layers", ImGuiTreeNodeFlags_DefaultOpen)) drawLayersPanel(gui_);
    if (ImGui::CollapsingHeader("Lenses", ImGuiTreeNodeFlags_DefaultOpen)) drawLensesPanel(gui_);
    if (ImGui::CollapsingHeader("Rendering")) {
      drawRenderingPanel(gui_);
      if (ImGui::Button("reset view (r)")) gui_.resetViewRequested = true;
      ImGui::SameLine();
      if (ImGui::Button("screenshot (P)")) gui_.screenshotRequested = true;
    }
    if (ImGui::CollapsingHeader("Slices and cursor", ImGuiTreeNodeFlags_DefaultOpen)) drawSlicesPanel(gui_);
    if (ImGui::CollapsingHeader("Session")) drawSessionPanel(gui_);
    if (ImGui::CollapsingHeader("Statistics", ImGuiTreeNodeFlags_DefaultOpen)) drawStatisticsPanel(gui_);
    if (ImGui::CollapsingHeader("Hand tracking", ImGuiTreeNodeFlags_DefaultOpen)) drawHandsPanel(gui_);
    if (!gui_.message.empty()) ImGui::TextWrapped("%s", gui_.message.c_str());
    ImGui::End();
  }

  // Re-reads the input at another frame and restarts the render thread on it; the TF being
  // edited, the view and the lenses stay.
  void loadFrame(int frame) {
    try {
      Scene next = reloadFrame(scene_, frame);
      replaceScene(std::move(next), false);
      gui_.message = "frame " + std::to_string(scene_.frame) + " of " + std::to_string(scene_.frames);
    } catch (const std::exception& e) {
      gui_.message = e.what();
    }
    frameSlider_ = scene_.frame;
  }

  // Shows another volume: restarts the render thread and the picker on it. resetLook: a new
  // input also gets its own TF, window/level and cursor (a frame change keeps them). The new
  // renderers are made first: a volume they refuse (over --mem-cap-gib) throws here with the
  // previous view untouched.
  void replaceScene(Scene next, bool resetLook = true) {
    ViewerRenderers renderers = makeViewerRenderers(next, opt_.threads, opt_.isa, opt_.renderMemoryCap);
    worker_.reset();  // stops the render thread before the old volume goes
    scene_ = std::move(next);
    gui_.scene = &scene_;
    worker_ = std::make_unique<RenderWorker>(std::move(renderers.frames));
    picker_ = std::move(renderers.picker);
    renderersOwnBytes_ = renderers.ownBytes;
    gui_.stats.renderer = worker_->rendererName();
    bounds_ = scene_.volume->worldBounds();
    if (resetLook) {
      gui_.edit.tf = scene_.tf;
      gui_.bandVisible.assign(scene_.tf.bands.size(), 1);
      gui_.controller.setLayerCount(std::max(1, int(scene_.tf.bands.size())));
      gui_.slices.wl = autoWindowLevel(scene_.histogram);
      gui_.moveCursor(bounds_.center());
    }
    frameSlider_ = scene_.frame;
    gui_.touchTf();
  }

  ViewerOptions opt_;
  Scene scene_;
  int frameSlider_ = 0;
  GLFWwindow* win_;
  GlImageQuad quad_;
  GuiState gui_;
  Box bounds_;
  ViewState lastView_;
  Rect view_;           // the 3D view's pane
  PaneLayout panes_;
  bool has3d_ = true;
  int dragPane_ = -1;   // the pane a drag started in (-1: none)
  float pressX_ = 0, pressY_ = 0;
  RenderSnapshot lastSnap_;  // the last submitted view (cursor marker, lens footprint)
  std::unique_ptr<SlicePanes> slices_ = std::make_unique<SlicePanes>();
  std::unique_ptr<CpuFrameRenderer> picker_;  // the GUI thread's own renderer for clicks
  std::uint64_t renderersOwnBytes_ = 0;       // the two renderers' planned own data (a movie's cap)
  std::vector<double> frameMs_, frameCpuMs_;  // per window frame (--print-stats): wall, GUI-thread CPU
  double lastCpuMs_ = 0;
  ThreadCpuMs cpuAtSkip_;     // thread CPU and render time when the statistics start
  double busyMsAtSkip_ = 0;
  int renderW_ = 0, renderH_ = 0;
  bool lensPlaced_ = false;  // --lens applied (it needs the 3D pane's size)
  std::uint64_t generation_ = 0;
  std::optional<ReplaySource> replay_;
  gesture::Recognizer recognizer_;
  std::unique_ptr<gesture::LeapClient> live_;
  std::unique_ptr<RenderWorker> worker_;  // last: stops before the rest goes away
};

}  // namespace

int runViewer(const ViewerOptions& options, Scene scene, std::optional<Session> session) {
  // Before the window: a volume over --mem-cap-gib is refused as every command refuses it.
  ViewerRenderers renderers = makeViewerRenderers(scene, options.threads, options.isa, options.renderMemoryCap);
  Window window(options.width, options.height, options.vsync && options.exitAfterFrames == 0);
  if (!window.ok()) {
    std::fprintf(stderr,
                 "layerlens view: cannot open a window with OpenGL 3.3 (no display? set DISPLAY or run under "
                 "xvfb-run)\n");
    return kExitNoDisplay;
  }
  Viewer viewer(options, std::move(scene), std::move(renderers), window.get(), session);
  return viewer.run();
}

}  // namespace ll::app
