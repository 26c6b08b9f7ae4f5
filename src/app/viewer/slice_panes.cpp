#include "app/viewer/slice_panes.hpp"

#include <imgui.h>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ll::app {

// CPU time of the calling thread (ms): the slices' cost, independent of what else the machine runs.
double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

SliceFrame SlicePanes::frame(const GuiState& s, const PaneLayout& layout, SliceAxis axis) const {
  return sliceFrame(axis, s.slices.convention, s.scene->volume->worldBounds(), s.slices.cursor,
                    layout.pane[int(axis)]);
}

void SlicePanes::draw(const GuiState& s, const PaneLayout& layout, const LensFootprint& footprint,
                      std::uint64_t footprintGeneration) {
  const Volume& vol = *s.scene->volume;
  const Box bounds = vol.worldBounds();
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  for (int a = 0; a < kSliceAxes; ++a) {
    const PaneRect& pr = layout.pane[a];
    placed_[std::size_t(a)].shown = false;
    if (pr.w <= 0 || pr.h <= 0) continue;
    const SliceAxis axis = SliceAxis(a);
    const SliceFrame f = frame(s, layout, axis);
    Key k;
    k.depth = dot(s.slices.cursor, f.plane.normal);
    k.window = s.slices.wl.window;
    k.level = s.slices.wl.level;
    k.overlay = s.slices.overlayOpacity;
    k.tfGeneration = s.edit.tfGeneration;
    k.visible = s.bandVisible;
    k.convention = int(s.slices.convention);
    k.showFootprint = s.slices.showFootprint && footprint.enabled;
    k.footprint = k.showFootprint ? footprintGeneration : 0;
    k.valid = true;
    if (!(k == key_[std::size_t(a)])) {
      const double cpu0 = threadCpuMs();
      SliceLook look;
      look.wl = s.slices.wl;
      look.tf = &s.edit.tf;
      look.bandVisible = &s.bandVisible;
      look.overlayOpacity = s.slices.overlayOpacity;
      look.valueLo = s.scene->histogram.lo;
      look.valueHi = s.scene->histogram.hi;
      look.footprint = footprint;
      look.footprint.enabled = k.showFootprint;
      img_[std::size_t(a)] = renderSlice(vol, f.plane, bounds, s.slices.cursor, look);
      const Image& im = img_[std::size_t(a)].rgba;
      quad_[std::size_t(a)].upload(im);
      key_[std::size_t(a)] = std::move(k);
      ++remakes_;
      remakeCpuMs_ += threadCpuMs() - cpu0;
    }
    const SliceImage& si = img_[std::size_t(a)];
    const ImVec2 p0(pr.x, pr.y), p1(pr.x + pr.w, pr.y + pr.h);
    dl->PushClipRect(p0, p1, true);
    // The texture's world corners, on the pane (drawImages draws it there).
    double x0, y0, x1, y1;
    f.paneAt(si.originWorld, x0, y0);
    const Vec3 far = si.originWorld + si.plane.right * (si.texelMm * si.rgba.width()) -
                     si.plane.up * (si.texelMm * si.rgba.height());
    f.paneAt(far, x1, y1);
    placed_[std::size_t(a)] = Placed{true, pr, x0, y0, x1, y1};
    // Crosshair through the cursor.
    double cx, cy;
    f.paneAt(s.slices.cursor, cx, cy);
    const ImU32 cross = IM_COL32(60, 255, 120, 200);
    dl->AddLine(ImVec2(p0.x, float(cy)), ImVec2(p1.x, float(cy)), cross, 1.f);
    dl->AddLine(ImVec2(float(cx), p0.y), ImVec2(float(cx), p1.y), cross, 1.f);
    // Orientation letters at the edges' midpoints, the title in the corner.
    const EdgeLetters e = edgeLetters(f.plane);
    const ImU32 letter = IM_COL32(255, 200, 60, 255);
    const float fs = ImGui::GetFontSize();
    const float mx = pr.x + 0.5f * pr.w, my = pr.y + 0.5f * pr.h;
    auto put = [&](char c, float x, float y) {
      const char t[2] = {c, 0};
      dl->AddText(ImVec2(x, y), letter, t);
    };
    put(e.left, pr.x + 4, my - 0.5f * fs);
    put(e.right, pr.x + pr.w - fs * 0.7f - 4, my - 0.5f * fs);
    put(e.top, mx - 0.3f * fs, pr.y + 4);
    put(e.bottom, mx - 0.3f * fs, pr.y + pr.h - fs - 4);
    char title[96];
    const char axisLetter = "xyz"[f.plane.normalAxis];
    std::snprintf(title, sizeof title, "%s  %c = %.1f mm", sliceAxisName(axis), axisLetter,
                  key_[std::size_t(a)].depth);
    dl->AddText(ImVec2(pr.x + 6, pr.y + pr.h - fs - 4), IM_COL32(200, 200, 200, 255), title);
    dl->PopClipRect();
  }
}

void SlicePanes::drawImages(int fbh, float sx, float sy) const {
  glEnable(GL_SCISSOR_TEST);
  glClearColor(0.f, 0.f, 0.f, 1.f);  // outside the volume: black
  for (int a = 0; a < kSliceAxes; ++a) {
    const Placed& p = placed_[std::size_t(a)];
    if (!p.shown) continue;
    const int px = int(std::lround(p.pane.x * sx)), pw = int(std::lround((p.pane.x + p.pane.w) * sx)) - px;
    const int py = int(std::lround(fbh - (p.pane.y + p.pane.h) * sy)),
              ph = int(std::lround(fbh - p.pane.y * sy)) - py;
    glScissor(px, py, std::max(0, pw), std::max(0, ph));
    glClear(GL_COLOR_BUFFER_BIT);
    const int ix = int(std::lround(p.x0 * sx)), iw = int(std::lround(p.x1 * sx)) - ix;
    const int iy = int(std::lround(fbh - p.y1 * sy)), ih = int(std::lround(fbh - p.y0 * sy)) - iy;
    quad_[std::size_t(a)].draw(ix, iy, iw, ih);
  }
  glDisable(GL_SCISSOR_TEST);
}

}  // namespace ll::app
