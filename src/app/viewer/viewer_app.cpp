#include "app/viewer/viewer_app.hpp"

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
#include <mutex>
#include <optional>
#include <thread>

#include "app/viewer/core/hand_source.hpp"
#include "gesture/leap_client.hpp"
#include "gesture/recognizer.hpp"
#include "app/viewer/core/cpu_frame_renderer.hpp"
#include "app/viewer/core/render_worker.hpp"
#include "app/viewer/core/view_pose.hpp"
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
    const Box b = scene_.volume->worldBounds();
    centre_ = b.center();
    radius_ = 0.5 * length(b.size());
    gui_.scene = &scene_;
    gui_.edit.tf = scene_.tf;
    gui_.bandVisible.assign(scene_.tf.bands.size(), 1);
    gui_.edit.lenses.push_back(LensSpec{});
    if (o.lens.size() == 3) {
      gui_.edit.lenses[0].cx = float(o.lens[0]);
      gui_.edit.lenses[0].cy = float(o.lens[1]);
      gui_.edit.lenses[0].radius = float(o.lens[2]);
    }
    gui_.edit.selectedBand = initialLayer(o.layer);
    gui_.showUi = !o.hideUi;
    worker_ = std::make_unique<RenderWorker>(
        std::make_unique<CpuFrameRenderer>(scene_.volume, o.threads, scene_.labelSampling));
    gui_.stats.renderer = worker_->rendererName();
    if (!o.replay.empty()) {
      replay_.emplace(o.replay, o.replaySpeed, o.replayLoop);
      gui_.hands.source = "replay " + o.replay.filename().string();
      gui_.hands.connected = true;
    } else if (o.leapUrl != "off" && !o.leapUrl.empty()) {
      gesture::LeapClientOptions lo;
      lo.url = o.leapUrl;
      live_ = std::make_unique<gesture::LeapClient>(lo, [this](const gesture::HandFrame& f) {
        std::lock_guard lk(liveMu_);
        if (liveFrames_.size() < 1000) liveFrames_.push_back(f);  // the GUI drains it every frame
      });
      live_->start();
      gui_.hands.source = "live " + o.leapUrl;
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
      if (gui_.dirty) submit();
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
    snap.camera = anteriorCamera(centre_, radius_, renderW_, renderH_, pose_.zoom, gui_.edit.camera.projection);
    snap.worldFromModel = worldFromModel(pose_, centre_);
    snap.bandVisible = gui_.bandVisible;
    snap.selectedBand = std::clamp(gui_.edit.selectedBand, 0, std::max(0, int(snap.tf.bands.size()) - 1));
    gui_.edit.camera = snap.camera;
    worker_->submit(std::move(snap));
    gui_.dirty = false;
  }

  bool inView(ImVec2 p) const {
    return p.x >= view_.x && p.y >= view_.y && p.x < view_.x + view_.w && p.y < view_.y + view_.h;
  }

  void moveLensTo(ImVec2 p) {
    if (gui_.edit.lenses.empty()) return;
    LensSpec& l = gui_.edit.lenses[std::clamp(gui_.activeLens, 0, int(gui_.edit.lenses.size()) - 1)];
    float cx = std::clamp((p.x - view_.x) / view_.w, 0.f, 1.f), cy = std::clamp((p.y - view_.y) / view_.h, 0.f, 1.f);
    if (cx != l.cx || cy != l.cy) {
      l.cx = cx;
      l.cy = cy;
      gui_.touch();
    }
  }

  void handleMouse() {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureMouse) return;
    const ImVec2 m = io.MousePos;
    if (!inView(m)) return;
    const render::Camera& cam = gui_.edit.camera;
    const bool shift = io.KeyShift, ctrl = io.KeyCtrl || io.KeySuper, alt = io.KeyAlt;
    if (ImGui::IsMouseDragging(0) && !shift) {
      // Trackball: rotate the model about its centre in the camera frame.
      pose_.rotation = trackballRotation(cam, io.MouseDelta.x, io.MouseDelta.y, view_.h) * pose_.rotation;
      gui_.touch();
    } else if (ImGui::IsMouseDragging(1) || ImGui::IsMouseDragging(2) || (ImGui::IsMouseDragging(0) && shift)) {
      // Pan: the model follows the cursor in the plane through its centre.
      double mmPerPoint = 2.0 * radius_ / std::max(1e-3, pose_.zoom) / view_.h;
      pose_.shift = pose_.shift + Vec3(cam.right) * (io.MouseDelta.x * mmPerPoint) -
                    Vec3(cam.up) * (io.MouseDelta.y * mmPerPoint);
      gui_.touch();
    }
    if (io.MouseWheel != 0) {
      if ((ctrl || alt) && !gui_.edit.lenses.empty()) {
        LensSpec& l = gui_.edit.lenses[std::clamp(gui_.activeLens, 0, int(gui_.edit.lenses.size()) - 1)];
        l.radius = std::clamp(l.radius * std::pow(1.1f, io.MouseWheel), 0.02f, 0.8f);
      } else {
        pose_.zoom = std::clamp(pose_.zoom * std::pow(1.1, double(io.MouseWheel)), 0.1, 20.0);
      }
      gui_.touch();
    }
    if (gui_.lensFollow || ImGui::IsKeyDown(GLFW_KEY_L)) moveLensTo(m);
  }

  void stepLayer(int d) {
    int n = int(gui_.edit.tf.bands.size());
    if (n == 0) return;
    gui_.edit.selectedBand = ((gui_.edit.selectedBand + d) % n + n) % n;
    gui_.touch();
  }

  void handleKeys() {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureKeyboard) return;
    if (ImGui::IsKeyPressed(GLFW_KEY_LEFT_BRACKET)) stepLayer(-1);
    if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT_BRACKET)) stepLayer(+1);
    if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) gui_.lensFollow = !gui_.lensFollow;
    if (ImGui::IsKeyPressed(GLFW_KEY_R, false) || gui_.resetViewRequested) {
      pose_ = ViewPose{};
      gui_.resetViewRequested = false;
      gui_.touch();
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_TAB, false)) gui_.showUi = !gui_.showUi;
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
      std::lock_guard lk(liveMu_);
      frames.swap(liveFrames_);
      gui_.hands.connected = live_->connected();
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

  // Gesture events -> view state. The leap frame's axes are the view frame's (x right, y up,
  // z towards the viewer); the model pose lives in world, so rotations are conjugated by the
  // camera basis C = [right, up, -forward].
  void applyGesture(const gesture::GestureEvent& e) {
    using gesture::EventType;
    const render::Camera& cam = gui_.edit.camera;
    switch (e.type) {
      case EventType::Pose:
        (e.side == gesture::Side::Left ? gui_.hands.leftPose : gui_.hands.rightPose) = gesture::poseName(e.pose);
        break;
      case EventType::Clutch:
        break;
      case EventType::Model: {
        Mat4 C = Mat4::identity(), Ct = Mat4::identity();
        const Vec3 ax[3] = {Vec3(cam.right), Vec3(cam.up), -Vec3(cam.forward)};
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) {
            C.m[r][c] = ax[c][r];
            Ct.m[c][r] = ax[c][r];
          }
        pose_.rotation = C * e.rotation.toMat4() * Ct * pose_.rotation;
        pose_.shift = pose_.shift + C.transformVector(e.translation);
        gui_.touch();
        break;
      }
      case EventType::Lens:
        if (!gui_.edit.lenses.empty()) {
          LensSpec& l = gui_.edit.lenses[0];
          l.cx = float(e.lensX);
          l.cy = float(e.lensY);
          // The recognizer's radius is a fraction of the shorter side; ours of the height.
          l.radius = float(e.lensRadius * std::min(view_.w, view_.h) / view_.h);
          gui_.touch();
        }
        break;
      case EventType::Layer:
        stepLayer(e.layerStep);
        break;
    }
  }

  void drawPanels(float width, float height) {
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(width, height));
    ImGui::Begin("LayerLens", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoTitleBar);
    ImGui::Text("%s", scene_.source.filename().string().c_str());
    ImGui::TextDisabled("TF: %s", scene_.tfOrigin.c_str());
    if (ImGui::CollapsingHeader("Transfer function", ImGuiTreeNodeFlags_DefaultOpen)) drawTransferFunctionPanel(gui_);
    if (ImGui::CollapsingHeader("Layers", ImGuiTreeNodeFlags_DefaultOpen)) drawLayersPanel(gui_);
    if (ImGui::CollapsingHeader("Lenses", ImGuiTreeNodeFlags_DefaultOpen)) drawLensesPanel(gui_);
    if (ImGui::CollapsingHeader("Rendering")) {
      drawRenderingPanel(gui_);
      if (ImGui::Button("reset view (R)")) gui_.resetViewRequested = true;
      ImGui::SameLine();
      if (ImGui::Button("screenshot (P)")) gui_.screenshotRequested = true;
    }
    if (ImGui::CollapsingHeader("Statistics", ImGuiTreeNodeFlags_DefaultOpen)) drawStatisticsPanel(gui_);
    if (ImGui::CollapsingHeader("Hand tracking", ImGuiTreeNodeFlags_DefaultOpen)) drawHandsPanel(gui_);
    if (!gui_.message.empty()) ImGui::TextWrapped("%s", gui_.message.c_str());
    ImGui::End();
  }

  ViewerOptions opt_;
  Scene scene_;
  GLFWwindow* win_;
  GlImageQuad quad_;
  GuiState gui_;
  ViewPose pose_;
  Vec3 centre_;
  double radius_ = 1;
  Rect view_;
  int renderW_ = 0, renderH_ = 0;
  std::uint64_t generation_ = 0;
  std::optional<ReplaySource> replay_;
  gesture::Recognizer recognizer_;
  std::mutex liveMu_;
  std::vector<gesture::HandFrame> liveFrames_;
  std::unique_ptr<gesture::LeapClient> live_;  // after its queue: stops (joins) before it goes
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
