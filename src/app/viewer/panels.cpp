// Layers, lenses, rendering, statistics and hand-tracking panels, and the view overlay.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/viewer/panels.hpp"

#include <filesystem>

#include "app/viewer/core/recent_files.hpp"
#include "video/movie.hpp"

namespace ll::app {

void drawLayersPanel(GuiState& s) {
  auto& bands = s.edit.tf.bands;
  if (bands.empty()) {
    ImGui::TextDisabled("no bands");
    return;
  }
  ViewState& v = s.controller.state();
  s.bandVisible.resize(bands.size(), 1);
  ImGui::TextDisabled("the active lens shows the selected layer; [ and ] step");
  for (int j = 0; j < int(bands.size()); ++j) {
    ImGui::PushID(j);
    bool vis = s.bandVisible[j] != 0;
    if (ImGui::Checkbox("##vis", &vis)) {
      s.bandVisible[j] = vis ? 1 : 0;
      s.touch();
    }
    ImGui::SameLine();
    const Trapezoid& t = bands[j].shape;
    ImGui::ColorButton("##c", ImVec4(t.r, t.g, t.b, 1.f), ImGuiColorEditFlags_NoTooltip, ImVec2(14, 14));
    ImGui::SameLine();
    if (ImGui::Selectable(bands[j].name.c_str(), v.layer == j)) {
      s.controller.stepLayer(j - v.layer);
      s.editBand = j;
      s.touch();
    }
    ImGui::PopID();
  }
}

void drawLensesPanel(GuiState& s) {
  ViewState& v = s.controller.state();
  auto& lenses = v.lenses;
  if (ImGui::Button("add lens (n)") && int(lenses.size()) < kMaxLenses) {
    s.controller.keyDown('n');
    s.touch();
  }
  ImGui::SameLine();
  if (ImGui::Button("remove lens (x)") && !lenses.empty()) {
    s.controller.keyDown('x');
    s.touch();
  }
  ImGui::Checkbox("follow cursor (L; or hold l)", &v.lensFollowsCursor);
  for (int i = 0; i < int(lenses.size()); ++i) {
    LensState& l = lenses[i];
    ImGui::PushID(i);
    char title[32];
    std::snprintf(title, sizeof title, "lens %d%s", i + 1, i == v.activeLens ? " (active)" : "");
    if (ImGui::RadioButton(title, v.activeLens == i)) {
      v.activeLens = i;
      v.layer = l.layer;
    }
    ImGui::SameLine();
    if (ImGui::Checkbox("on", &l.enabled)) s.touch();
    int mode = int(l.mode);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(100);
    if (ImGui::Combo("mode", &mode, "select\0cutaway\0xray\0")) {
      l.mode = LensMode(mode);
      s.touch();
    }
    const auto& bands = s.edit.tf.bands;
    ImGui::SetNextItemWidth(140);
    if (!bands.empty() && ImGui::BeginCombo("layer", bands[std::clamp(l.layer, 0, int(bands.size()) - 1)].name.c_str())) {
      for (int j = 0; j < int(bands.size()); ++j)
        if (ImGui::Selectable(bands[j].name.c_str(), l.layer == j)) {
          l.layer = j;
          if (i == v.activeLens) v.layer = j;
          s.touch();
        }
      ImGui::EndCombo();
    }
    float r = float(l.radius), soft = float(l.softBorder);
    if (ImGui::SliderFloat("radius", &r, 0.02f, 0.5f)) {
      l.radius = r;
      s.touch();
    }
    if (ImGui::SliderFloat("soft border", &soft, 0.f, 0.5f)) {
      l.softBorder = soft;
      s.touch();
    }
    float c[2] = {float(l.x), float(l.y)};
    if (ImGui::SliderFloat2("centre", c, 0.f, 1.f)) {
      l.x = c[0];
      l.y = c[1];
      s.touch();
    }
    ImGui::PopID();
  }
}

void drawRenderingPanel(GuiState& s) {
  auto& r = s.edit.settings;
  if (ImGui::SliderFloat("step (voxels)", &r.stepVoxels, 0.1f, 2.f, "%.2f")) s.touch();
  if (ImGui::Checkbox("shading", &r.shading)) s.touch();
  ImGui::SameLine();
  if (ImGui::Checkbox("skipping", &r.emptySpaceSkipping)) s.touch();
  ImGui::SameLine();
  if (ImGui::Checkbox("jitter", &r.jitter)) s.touch();
  auto& p = s.edit.progressive;
  int q = p.quality >= 1.f ? 0 : (p.quality >= 0.5f ? 1 : 2);
  if (ImGui::Combo("quality", &q, "full\0half\0quarter\0")) {
    p.quality = q == 0 ? 1.f : (q == 1 ? 0.5f : 0.25f);
    s.touch();
  }
  if (ImGui::Checkbox("progressive", &p.enabled)) s.touch();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80);
  if (ImGui::SliderInt("coarse 1/n", &p.coarseFactor, 1, 8)) s.touch();
  int proj = int(s.projection);
  if (ImGui::Combo("projection", &proj, "perspective\0orthographic\0")) {
    s.projection = render::Projection(proj);
    s.touch();
  }
  // Clip planes (the volume's world frame, so they turn with the head): an axis-aligned plane at
  // a position, or a free plane (set facing the view, turned by a shift-drag with the clip tool)
  // through the volume's centre shifted by the position; flip keeps the other side.
  if (ImGui::TreeNode("clip planes")) {
    const Box b = s.scene->volume->worldBounds();
    bool changed = ImGui::Checkbox("drag in the 3D view (k)", &s.clipTool);
    if (changed && s.clipTool)
      startClipPlane(s.clipUi[std::size_t(std::clamp(s.activeClip, 0, render::kMaxClipPlanes - 1))],
                     s.viewDirectionModel);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("left drag moves the active plane along its normal, shift + left drag turns it");
    for (int i = 0; i < render::kMaxClipPlanes; ++i) {
      ImGui::PushID(i);
      ClipUi& u = s.clipUi[std::size_t(i)];
      changed |= ImGui::RadioButton("##active", &s.activeClip, i);
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("the plane the clip tool drags");
      ImGui::SameLine();
      changed |= ImGui::Checkbox("##on", &u.on);
      ImGui::SameLine();
      ImGui::SetNextItemWidth(90);
      const int axisBefore = u.axis;
      changed |= ImGui::Combo("##axis", &u.axis, "R-L (x)\0A-P (y)\0S-I (z)\0free\0");
      ImGui::SameLine();
      // "view" (or choosing free): a free plane facing the viewer as the view is now.
      const bool face = ImGui::SmallButton("view");
      if (face || (u.axis == 3 && axisBefore != 3)) {
        u.axis = 3;
        u.freeNormal = s.viewDirectionModel;
        changed = true;
      }
      ImGui::SameLine();
      changed |= ImGui::Checkbox("flip", &u.flip);
      ImGui::SameLine();
      float lo, hi;
      clipPositionRange(u, b, lo, hi);
      ImGui::SetNextItemWidth(-1);
      changed |= ImGui::SliderFloat("##pos", &u.position, lo, hi, "%.1f mm");
      ImGui::PopID();
    }
    if (changed) s.touch();
    ImGui::TreePop();
  }
  float bg[3] = {r.background.r, r.background.g, r.background.b};
  if (ImGui::ColorEdit3("background", bg)) {
    r.background = Rgbaf{bg[0], bg[1], bg[2], 1.f};
    s.touch();
  }
}

void drawStatisticsPanel(GuiState& s) {
  const auto& w = s.stats.worker;
  ImGui::Text("renderer: %s", s.stats.renderer.c_str());
  ImGui::Text("window: %.0f fps (%.1f ms)", s.stats.guiFps, s.stats.guiFrameMs);
  ImGui::Text("last pass: %.1f ms at 1/%d", w.lastMs, w.lastDivisor);
  ImGui::Text("sharp frame: %.1f ms (%.1f fps)", w.lastSharpMs, w.lastSharpMs > 0 ? 1000.0 / w.lastSharpMs : 0.0);
  ImGui::Text("samples/s: %.3g", w.samplesPerSecond);
  ImGui::Text("passes: %llu done, %llu cancelled", (unsigned long long)w.framesDone,
              (unsigned long long)w.passesCancelled);
  if (s.scene && s.scene->volume) {
    const auto& d = s.scene->volume->dims();
    Vec3 sp = s.scene->volume->spacing();
    ImGui::Text("volume: %lld x %lld x %lld, %.2f x %.2f x %.2f mm", (long long)d.x, (long long)d.y, (long long)d.z,
                sp.x, sp.y, sp.z);
  }
}

void drawHandsPanel(GuiState& s) {
  const auto& h = s.hands;
  ImGui::Text("source: %s", h.source.c_str());
  if (h.live) {
    const auto& st = h.stream;
    ImGui::Text("stream: %s   reconnects: %d", gesture::streamStateName(h.streamState), st.reconnects);
    ImGui::Text("dropped: %ld   rejected: %ld", st.dropped, st.rejected);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("malformed %ld, binary %ld, oversized %ld, out of order %ld, implausible %ld\n%s", st.malformed,
                        st.binary, st.oversized, st.outOfOrder, st.implausible, st.lastError.c_str());
  } else {
    ImGui::Text("connected: %s", h.connected ? "yes" : "no");
  }
  ImGui::Text("hands seen: %d   frames: %llu", h.handsSeen, (unsigned long long)h.framesIn);
  ImGui::Text("left: %s   right: %s", h.leftPose.c_str(), h.rightPose.c_str());
  if (h.replayProgress > 0) ImGui::ProgressBar(float(h.replayProgress), ImVec2(-1, 0), "replay");
  ImGui::Checkbox("skeleton overlay", &s.showSkeleton);
}

void drawSlicesPanel(GuiState& s) {
  SliceState& sl = s.slices;
  int layout = int(sl.layout);
  ImGui::Combo("layout (1 2 3)", &layout, "3d\0slices\0quad\0");
  sl.layout = Layout(layout);
  int conv = int(sl.convention);
  ImGui::Combo("convention", &conv, "radiological (R on the left)\0neurological (R on the right)\0");
  sl.convention = Convention(conv);
  float window = float(sl.wl.window), level = float(sl.wl.level);
  const Histogram& h = s.scene->histogram;
  const float range = float(std::max(1e-6, h.hi - h.lo));
  if (ImGui::DragFloat("window", &window, range / 500.f, range * 1e-4f, 4.f * range, "%.1f")) sl.wl.window = window;
  if (ImGui::DragFloat("level", &level, range / 500.f, float(h.lo) - range, float(h.hi) + range, "%.1f")) sl.wl.level = level;
  if (ImGui::Button("auto")) sl.wl = autoWindowLevel(h);
  // The CT windows in HU (a CT is what holds Hounsfield values).
  if (s.scene->modality == scene::Modality::Ct)
    for (const WindowPreset& p : kCtWindowPresets) {
      ImGui::SameLine();
      if (ImGui::Button(p.name)) sl.wl = p.wl;
    }
  ImGui::SliderFloat("overlay opacity", &sl.overlayOpacity, 0.f, 1.f, "%.2f");
  ImGui::Checkbox("lens footprint", &sl.showFootprint);
  ImGui::SameLine();
  bool look = sl.lookHere;
  if (ImGui::Checkbox("look here (o)", &look)) {
    sl.lookHere = look;
    ViewState& v = s.controller.state();
    if (!look && !v.lenses.empty()) {
      LensState& l = v.lenses[std::size_t(std::clamp(v.activeLens, 0, int(v.lenses.size()) - 1))];
      l.depthNear = l.depthFar = 0;  // the whole cone again
    }
  }
  float depth = float(sl.lookHereDepthMm);
  if (ImGui::SliderFloat("behind the cursor (mm)", &depth, 0.f, 100.f, "%.0f")) sl.lookHereDepthMm = depth;
  // The cursor: world mm, voxel index and the value there.
  const Volume& vol = *s.scene->volume;
  const Vec3 c = sl.cursor;
  const Vec3 ijk = vol.voxelFromWorld().transformPoint(c);
  const long long i = std::llround(ijk.x), j = std::llround(ijk.y), k = std::llround(ijk.z);
  ImGui::Text("cursor %.1f, %.1f, %.1f mm (RAS)", c.x, c.y, c.z);
  if (i >= 0 && j >= 0 && k >= 0 && i < vol.dims().x && j < vol.dims().y && k < vol.dims().z) {
    const double v = vol.valueAt(i, j, k);
    const int band = overlayBand(s.edit.tf, float(v));
    ImGui::Text("voxel %lld, %lld, %lld: %.6g %s", i, j, k, v,
                band >= 0 ? s.edit.tf.bands[std::size_t(band)].name.c_str() : "");
  }
  ImGui::TextDisabled("slices: click/drag cursor, right drag window/level, wheel pages;\n3D: click puts the cursor on "
                      "what it shows (c under the mouse)");
}

void drawSessionPanel(GuiState& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%s", s.sessionPath.c_str());
  if (ImGui::InputText("file", buf, sizeof buf)) s.sessionPath = buf;
  if (ImGui::Button("save session")) s.sessionSaveRequested = true;
  ImGui::SameLine();
  if (ImGui::Button("load session")) s.sessionLoadRequested = true;
  ImGui::TextDisabled("layerlens render --session FILE -o out.png renders this 3D view");
  ImGui::Separator();
  std::snprintf(buf, sizeof buf, "%s", s.moviePath.c_str());
  if (ImGui::InputText("movie", buf, sizeof buf)) s.moviePath = buf;
  ImGui::SliderInt("frames", &s.movieFrames, 2, 720);
  ImGui::SliderInt("fps", &s.movieFps, 1, 60);
  if (ImGui::Button("record turntable")) s.movieRequested = GuiState::MovieRequest::Turntable;
  if (s.haveReplay) {
    ImGui::SameLine();
    if (ImGui::Button("record the hand replay")) s.movieRequested = GuiState::MovieRequest::Replay;
  }
  ImGui::TextDisabled("%s", video::movieEncoderDescription().c_str());
}

void drawFilePanel(GuiState& s) {
  if (ImGui::Button("open... (drop a file on the window too)")) {
    s.fileDialogOpen = true;
    s.dialogPath = s.dialogFolder;
  }
  if (s.recent.empty()) return;
  ImGui::TextDisabled("recent");
  for (std::size_t i = 0; i < s.recent.size(); ++i) {
    ImGui::PushID(int(i));
    const std::string name = std::filesystem::path(s.recent[i]).filename().string();
    if (ImGui::Selectable(name.c_str())) s.openRequested = s.recent[i];
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", s.recent[i].c_str());
    ImGui::PopID();
  }
}

void drawFileDialog(GuiState& s) {
  if (!s.fileDialogOpen) return;
  namespace fs = std::filesystem;
  const ImVec2 disp = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowSize(ImVec2(std::min(640.f, disp.x * 0.9f), std::min(480.f, disp.y * 0.8f)), ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImVec2(disp.x * 0.5f, disp.y * 0.5f), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (!ImGui::Begin("Open a volume, a DICOM or `layerlens mri` folder, or a session", &s.fileDialogOpen)) {
    ImGui::End();
    return;
  }
  if (ImGui::Button("up")) {
    s.dialogFolder = fs::path(s.dialogFolder).parent_path().string();
    s.dialogPath = s.dialogFolder;
  }
  ImGui::SameLine();
  ImGui::TextUnformatted(s.dialogFolder.c_str());
  ImGui::BeginChild("entries", ImVec2(0, -2.2f * ImGui::GetFrameHeightWithSpacing()), true);
  for (const FolderEntry& e : listFolder(s.dialogFolder)) {
    const std::string label = e.folder ? e.name + "/" : e.name;
    const std::string full = (fs::path(s.dialogFolder) / e.name).string();
    if (ImGui::Selectable(label.c_str(), s.dialogPath == full, ImGuiSelectableFlags_AllowDoubleClick)) {
      s.dialogPath = full;
      if (ImGui::IsMouseDoubleClicked(0)) {
        if (e.folder) {
          s.dialogFolder = full;  // a DICOM or `layerlens mri` folder: select it and press open
        } else {
          s.openRequested = full;
          s.fileDialogOpen = false;
        }
      }
    }
  }
  ImGui::EndChild();
  char buf[1024];
  std::snprintf(buf, sizeof buf, "%s", s.dialogPath.c_str());
  if (ImGui::InputText("path", buf, sizeof buf)) s.dialogPath = buf;
  if (ImGui::Button("open") && !s.dialogPath.empty()) {
    s.openRequested = s.dialogPath;
    s.fileDialogOpen = false;
  }
  ImGui::SameLine();
  if (ImGui::Button("cancel")) s.fileDialogOpen = false;
  ImGui::End();
}

void drawAlert(GuiState& s, float x0, float y0, float w) {
  if (s.alert.empty()) return;
  ImGui::SetNextWindowPos(ImVec2(x0 + 0.5f * w, y0 + 20.f), ImGuiCond_Always, ImVec2(0.5f, 0.f));
  ImGui::SetNextWindowSize(ImVec2(std::min(560.f, w - 20.f), 0.f));
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0.55f, 0.08f, 0.08f, 0.95f));
  ImGui::Begin("cannot open", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings);
  ImGui::TextWrapped("Cannot open this file:\n%s", s.alert.c_str());
  if (ImGui::Button("OK")) s.alert.clear();
  ImGui::End();
  ImGui::PopStyleColor();
}

namespace {

// Leap frame (mm, +y up) -> a small inset in the bottom-right corner of the view.
void drawSkeleton(const gesture::HandFrame& f, ImDrawList* dl, ImVec2 o, float size) {
  dl->AddRectFilled(o, ImVec2(o.x + size, o.y + size), IM_COL32(0, 0, 0, 120), 4.f);
  auto map = [&](const Vec3& p) {
    float x = float((p.x + 200.0) / 400.0), y = float((p.y - 50.0) / 350.0);
    return ImVec2(o.x + std::clamp(x, 0.f, 1.f) * size, o.y + size - std::clamp(y, 0.f, 1.f) * size);
  };
  for (const auto& hand : f.hands) {
    ImU32 col = hand.side == gesture::Side::Left ? IM_COL32(90, 170, 255, 255) : IM_COL32(255, 170, 60, 255);
    ImVec2 palm = map(hand.palmPosition);
    dl->AddCircleFilled(palm, 5.f, col);
    for (const auto& fi : hand.fingers) {
      ImVec2 tip = map(fi.tipPosition);
      dl->AddLine(palm, tip, col, fi.extended ? 2.f : 1.f);
      dl->AddCircleFilled(tip, fi.type == gesture::FingerType::Index ? 3.5f : 2.5f, col);
    }
  }
}

}  // namespace

void drawOverlay(GuiState& s, float x0, float y0, float w, float h) {
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  const ViewState& v = s.controller.state();
  const float shorter = std::min(w, h);
  for (int i = 0; i < int(v.lenses.size()); ++i) {
    const LensState& l = v.lenses[i];
    if (!l.enabled) continue;
    ImVec2 c(x0 + float(l.x) * w, y0 + float(l.y) * h);
    float r = float(l.radius) * shorter;
    ImU32 col = i == v.activeLens ? IM_COL32(255, 230, 80, 220) : IM_COL32(200, 200, 200, 160);
    if (l.shape == LensShape::Circle)
      dl->AddCircle(c, r, col, 96, 1.5f);
    else
      dl->AddRect(ImVec2(c.x - r, c.y - r), ImVec2(c.x + r, c.y + r), col, 16.f, 0, 1.5f);
  }
  if (s.showSkeleton && s.hands.haveFrame && !s.hands.last.hands.empty()) {
    float size = std::min(180.f, 0.3f * std::min(w, h));
    drawSkeleton(s.hands.last, dl, ImVec2(x0 + w - size - 10, y0 + h - size - 10), size);
  }
}

}  // namespace ll::app
