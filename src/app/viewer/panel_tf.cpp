// Transfer-function editor: the bands' trapezoids drawn over the volume's histogram (log counts);
// drag a corner to move it (the plateau corners also set the peak opacity); colour, opacity and
// exact corner values of the selected band below; presets; save and load JSON.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/viewer/panels.hpp"
#include "app/viewer/core/tf_io.hpp"

namespace ll::app {
namespace {

ImU32 bandColor(const Trapezoid& t, float alpha) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(t.r, t.g, t.b, alpha));
}

// Keeps b0 <= b1 <= b2 <= b3 after corner `moved` was set.
void keepOrder(Trapezoid& t, int moved) {
  float* b[4] = {&t.b0, &t.b1, &t.b2, &t.b3};
  for (int i = moved + 1; i < 4; ++i) *b[i] = std::max(*b[i], *b[i - 1]);
  for (int i = moved - 1; i >= 0; --i) *b[i] = std::min(*b[i], *b[i + 1]);
}

}  // namespace

void drawTransferFunctionPanel(GuiState& s) {
  TransferFunction& tf = s.edit.tf;
  const Histogram& hist = s.scene->histogram;
  const float lo = float(hist.lo), hi = float(hist.hi > hist.lo ? hist.hi : hist.lo + 1);

  // --- canvas: histogram + trapezoids
  const float cw = std::max(120.f, ImGui::GetContentRegionAvail().x), ch = 150.f;
  ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("tf_canvas", ImVec2(cw, ch));
  const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + cw, p0.y + ch), IM_COL32(25, 25, 30, 255));
  auto xOf = [&](float v) { return p0.x + (v - lo) / (hi - lo) * cw; };
  auto vOf = [&](float x) { return lo + (x - p0.x) / cw * (hi - lo); };
  auto yOf = [&](float a) { return p0.y + ch - 4.f - a * (ch - 8.f); };
  auto aOf = [&](float y) { return std::clamp((p0.y + ch - 4.f - y) / (ch - 8.f), 0.f, 1.f); };
  double maxLog = 0;
  for (auto c : hist.counts) maxLog = std::max(maxLog, std::log1p(double(c)));
  if (maxLog > 0) {
    const float bw = cw / float(hist.counts.size());
    for (std::size_t i = 0; i < hist.counts.size(); ++i) {
      float hgt = float(std::log1p(double(hist.counts[i])) / maxLog) * (ch - 8.f);
      dl->AddRectFilled(ImVec2(p0.x + i * bw, p0.y + ch - 4.f - hgt), ImVec2(p0.x + (i + 1) * bw, p0.y + ch - 4.f),
                        IM_COL32(90, 90, 100, 255));
    }
  }
  // Dragging state survives frames: which band and corner the mouse holds.
  ImGuiStorage* st = ImGui::GetStateStorage();
  const ImGuiID dragBandId = ImGui::GetID("drag_band"), dragCornerId = ImGui::GetID("drag_corner");
  int dragBand = st->GetInt(dragBandId, -1), dragCorner = st->GetInt(dragCornerId, -1);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  int hoverBand = -1, hoverCorner = -1;
  float best = 8.f * 8.f;
  for (int j = 0; j < int(tf.bands.size()); ++j) {
    Trapezoid& t = tf.bands[j].shape;
    const bool visible = j < int(s.bandVisible.size()) ? s.bandVisible[j] != 0 : true;
    ImVec2 c[4] = {{xOf(t.b0), yOf(0)}, {xOf(t.b1), yOf(t.opacity)}, {xOf(t.b2), yOf(t.opacity)}, {xOf(t.b3), yOf(0)}};
    ImVec2 poly[4] = {c[0], c[1], c[2], c[3]};
    dl->AddConvexPolyFilled(poly, 4, bandColor(t, visible ? 0.25f : 0.08f));
    dl->AddPolyline(poly, 4, bandColor(t, visible ? 1.f : 0.4f), 0, j == s.editBand ? 2.5f : 1.2f);
    for (int k = 0; k < 4; ++k) {
      float dx = mouse.x - c[k].x, dy = mouse.y - c[k].y;
      if (hovered && dx * dx + dy * dy < best) {
        best = dx * dx + dy * dy;
        hoverBand = j;
        hoverCorner = k;
      }
      dl->AddCircleFilled(c[k], j == s.editBand ? 4.f : 3.f, bandColor(t, 1.f));
    }
  }
  if (hovered && ImGui::IsMouseClicked(0) && hoverBand >= 0) {
    dragBand = hoverBand;
    dragCorner = hoverCorner;
    s.editBand = hoverBand;
  }
  if (!active || !ImGui::IsMouseDown(0)) dragBand = dragCorner = -1;
  if (dragBand >= 0 && dragBand < int(tf.bands.size())) {
    Trapezoid& t = tf.bands[dragBand].shape;
    float v = std::clamp(vOf(mouse.x), lo, hi);
    float* b[4] = {&t.b0, &t.b1, &t.b2, &t.b3};
    if (*b[dragCorner] != v) {
      *b[dragCorner] = v;
      keepOrder(t, dragCorner);
      s.touchTf();
    }
    if (dragCorner == 1 || dragCorner == 2) {
      float a = aOf(mouse.y);
      if (a != t.opacity) {
        t.opacity = a;
        s.touchTf();
      }
    }
  }
  st->SetInt(dragBandId, dragBand);
  st->SetInt(dragCornerId, dragCorner);
  if (hoverBand >= 0) {
    const Trapezoid& t = tf.bands[hoverBand].shape;
    const float* b[4] = {&t.b0, &t.b1, &t.b2, &t.b3};
    ImGui::SetTooltip("%s: b%d = %.1f, opacity %.2f", tf.bands[hoverBand].name.c_str(), hoverCorner, *b[hoverCorner],
                      t.opacity);
  }
  ImGui::Text("%.0f", lo);
  ImGui::SameLine(std::max(60.f, cw - 50.f));
  ImGui::Text("%.0f", hi);

  // --- selected band
  if (!tf.bands.empty()) {
    s.editBand = std::clamp(s.editBand, 0, int(tf.bands.size()) - 1);
    Band& band = tf.bands[s.editBand];
    ImGui::SetNextItemWidth(160);
    if (ImGui::BeginCombo("band", band.name.c_str())) {
      for (int j = 0; j < int(tf.bands.size()); ++j)
        if (ImGui::Selectable(tf.bands[j].name.c_str(), j == s.editBand)) s.editBand = j;
      ImGui::EndCombo();
    }
    Trapezoid& t = band.shape;
    float col[3] = {t.r, t.g, t.b};
    if (ImGui::ColorEdit3("colour", col)) {
      t.r = col[0];
      t.g = col[1];
      t.b = col[2];
      s.touchTf();
    }
    if (ImGui::SliderFloat("opacity", &t.opacity, 0.f, 1.f)) s.touchTf();
    float corners[4] = {t.b0, t.b1, t.b2, t.b3};
    if (ImGui::DragFloat4("b0..b3", corners, std::max(0.1f, (hi - lo) / 1000.f), lo, hi, "%.0f")) {
      for (int k = 0; k < 4; ++k) {
        float* b[4] = {&t.b0, &t.b1, &t.b2, &t.b3};
        if (*b[k] != corners[k]) {
          *b[k] = corners[k];
          keepOrder(t, k);
        }
      }
      s.touchTf();
    }
  }
  if (ImGui::Button("add band")) {
    float w = (hi - lo) * 0.1f, c = (lo + hi) * 0.5f;
    tf.bands.push_back({"band " + std::to_string(tf.bands.size() + 1),
                        Trapezoid{c - w, c - w / 2, c + w / 2, c + w, 1.f, 0.8f, 0.3f, 0.5f}});
    s.bandVisible.push_back(1);
    s.editBand = int(tf.bands.size()) - 1;
    s.touchTf();
  }
  ImGui::SameLine();
  if (ImGui::Button("remove band") && !tf.bands.empty()) {
    tf.bands.erase(tf.bands.begin() + s.editBand);
    if (s.editBand < int(s.bandVisible.size())) s.bandVisible.erase(s.bandVisible.begin() + s.editBand);
    s.editBand = std::max(0, s.editBand - 1);
    s.touchTf();
  }
  int mode = int(tf.mode);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(120);
  if (ImGui::Combo("mode", &mode, "overlapping\0disjoint\0")) {
    tf.mode = TfMode(mode);
    s.touchTf();
  }

  // --- presets, save, load
  ImGui::SetNextItemWidth(160);
  if (ImGui::BeginCombo("preset", s.presetName.empty() ? "(choose)" : s.presetName.c_str())) {
    const auto presets = listTfPresets();  // only while the list is open: it reads folders
    for (const auto& p : presets) {
      if (ImGui::Selectable(p.c_str(), p == s.presetName)) {
        std::string err;
        if (loadTfInto(p, *s.scene->volume, s.edit.tf, err)) {
          s.presetName = p;
          s.bandVisible.assign(s.edit.tf.bands.size(), 1);
          s.editBand = 0;
          s.touchTf();
          s.message = "preset " + p;
        } else {
          s.message = err;
        }
      }
    }
    ImGui::EndCombo();
  }
  char path[512];
  std::snprintf(path, sizeof path, "%s", s.tfPath.c_str());
  ImGui::SetNextItemWidth(200);
  if (ImGui::InputText("file", path, sizeof path)) s.tfPath = path;
  if (ImGui::Button("save JSON")) {
    std::string err;
    s.message = saveTf(s.edit.tf, s.tfPath, err) ? "saved " + s.tfPath : err;
  }
  ImGui::SameLine();
  if (ImGui::Button("load JSON")) {
    std::string err;
    if (loadTfInto(s.tfPath, *s.scene->volume, s.edit.tf, err)) {
      s.bandVisible.assign(s.edit.tf.bands.size(), 1);
      s.editBand = 0;
      s.touchTf();
      s.message = "loaded " + s.tfPath;
    } else {
      s.message = err;
    }
  }
}

}  // namespace ll::app
