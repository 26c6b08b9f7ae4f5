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
#include <optional>
#include <thread>

#include "app/viewer/core/hand_source.hpp"
#include "gesture/leap_client.hpp"
#include "gesture/recognizer.hpp"
#include "app/viewer/core/cpu_frame_renderer.hpp"
#include "app/viewer/core/render_worker.hpp"
#include "app/controller/view_mapping.hpp"
#include "app/viewer/gl_image_quad.hpp"
#include "app/viewer/gui_state.hpp"
#include "app/viewer/panels.hpp"
#include "app/viewer/screenshot.hpp"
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
  Viewer(const ViewerOptions& o, Scene scene, GLFWwindow* win)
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
    if (o.lens.size() == 3) {
      // --lens is in pixels of the view (right of the panels), as `layerlens render --lens`.
      const double vw = std::max(1.0, double(o.width) - (o.hideUi ? 0.0 : std::min(double(kPanelWidth), 0.5 * o.width)));
      const double vh = std::max(1, o.height);
      initial.lenses[0].x = o.lens[0] / vw;
      initial.lenses[0].y = o.lens[1] / vh;
      initial.lenses[0].radius = o.lens[2] / std::min(vw, vh);
    }
    gui_.controller = Controller(ControllerParams{}, initial);
    gui_.showUi = !o.hideUi;
    worker_ = std::make_unique<RenderWorker>(
        std::make_unique<CpuFrameRenderer>(scene_.volume, o.threads, o.isa, scene_.labelSampling));
    gui_.stats.renderer = worker_->rendererName();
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
      view_ = {vx, 0.f, std::max(1.f, disp.x - vx), std::max(1.f, disp.y)};

      if (!finishing) {
        handleMouse();
        handleKeys();
        handleHands(seconds(t0));
      }
      if (gui_.showUi) drawPanels(vx, disp.y);
      drawOverlay(gui_, view_.x, view_.y, view_.w, view_.h);

      // Full-quality render size in framebuffer pixels.
      const int rw = std::max(1, int(std::lround(view_.w * sx))), rh = std::max(1, int(std::lround(view_.h * sy)));
      if (rw != renderW_ || rh != renderH_) {
        renderW_ = rw;
        renderH_ = rh;
        gui_.touch();
      }
      if (gui_.dirty || viewChanged()) submit();
      if (finishing) worker_->waitIdle(300.0);  // the screenshot shows the sharp frame
      if (auto f = worker_->takeFrame()) quad_.upload(f->image);

      ImGui::Render();
      glViewport(0, 0, fbw, fbh);
      glClearColor(0.05f, 0.05f, 0.06f, 1.f);
      glClear(GL_COLOR_BUFFER_BIT);
      quad_.draw(int(std::lround(view_.x * sx)), 0, rw, rh);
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
      if (finishing) break;
    }
    return 0;
  }

 private:
  struct Rect {
    float x = 0, y = 0, w = 1, h = 1;
  };

  int initialLayer(const std::string& spec) const {
    if (spec.empty()) return scene_.initialLayer;
    int j = findBand(scene_.tf, spec);
    if (j >= 0) return j;
    throw InputError("command line", "--layer", "expected a band name or index of the transfer function, got '" +
                                                    spec + "'");
  }

  void submit() {
    RenderSnapshot snap = gui_.edit;
    snap.generation = ++generation_;
    RenderView rv = renderViewFor(gui_.controller.state(), bounds_, renderW_, renderH_, gui_.projection,
                                  int(snap.tf.bands.size()));
    snap.camera = rv.camera;
    snap.worldFromModel = rv.worldFromModel;
    snap.lenses = rv.lenses;
    snap.bandVisible = gui_.bandVisible;
    gui_.edit.camera = snap.camera;
    lastView_ = gui_.controller.state();
    worker_->submit(std::move(snap));
    gui_.dirty = false;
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
          l.softBorder != m.softBorder || l.layer != m.layer || l.enabled != m.enabled)
        return true;
    }
    return false;
  }

  bool inView(ImVec2 p) const {
    return p.x >= view_.x && p.y >= view_.y && p.x < view_.x + view_.w && p.y < view_.y + view_.h;
  }

  // Mouse in the render view -> controller (normalized view coordinates, y down).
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
    if (io.WantCaptureMouse || !inView(m)) return;
    for (int b = 0; b < 3; ++b)
      if (ImGui::IsMouseClicked(b)) c.mouseDown(buttons[b], x, y, mods);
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
    for (const auto& e : events) applyGesture(e);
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
      worker_.reset();  // stops the render thread before the old volume goes
      scene_ = std::move(next);
      worker_ = std::make_unique<RenderWorker>(
          std::make_unique<CpuFrameRenderer>(scene_.volume, opt_.threads, opt_.isa, scene_.labelSampling));
      bounds_ = scene_.volume->worldBounds();
      gui_.touchTf();
      gui_.message = "frame " + std::to_string(scene_.frame) + " of " + std::to_string(scene_.frames);
    } catch (const std::exception& e) {
      gui_.message = e.what();
    }
    frameSlider_ = scene_.frame;
  }

  ViewerOptions opt_;
  Scene scene_;
  int frameSlider_ = 0;
  GLFWwindow* win_;
  GlImageQuad quad_;
  GuiState gui_;
  Box bounds_;
  ViewState lastView_;
  Rect view_;
  int renderW_ = 0, renderH_ = 0;
  std::uint64_t generation_ = 0;
  std::optional<ReplaySource> replay_;
  gesture::Recognizer recognizer_;
  std::unique_ptr<gesture::LeapClient> live_;
  std::unique_ptr<RenderWorker> worker_;  // last: stops before the rest goes away
};

}  // namespace

int runViewer(const ViewerOptions& options, Scene scene) {
  Window window(options.width, options.height, options.vsync && options.exitAfterFrames == 0);
  if (!window.ok()) {
    std::fprintf(stderr,
                 "layerlens view: cannot open a window with OpenGL 3.3 (no display? set DISPLAY or run under "
                 "xvfb-run)\n");
    return kExitNoDisplay;
  }
  Viewer viewer(options, std::move(scene), window.get());
  return viewer.run();
}

}  // namespace ll::app
