#pragma once
// The slice panes on screen: one texture per pane (the CPU-resampled slice of
// app/viewer/core/slice_view.hpp, remade only when its slice or look changes, so panes redraw
// at the display's rate), the crosshair at the cursor, the orientation letters and the pane
// titles. The images are opaque GL quads (drawImages, before ImGui: no blending, which a
// software GL such as llvmpipe pays for per pixel); the marks go on ImGui's background list.
#include <epoxy/gl.h>

#include <array>
#include <cstdint>
#include <vector>

#include "app/viewer/core/slice_view.hpp"
#include "app/viewer/gl_image_quad.hpp"
#include "app/viewer/gui_state.hpp"

namespace ll::app {

double threadCpuMs();  // CPU time of the calling thread, ms

class SlicePanes {
 public:
  SlicePanes() = default;  // needs a current GL context (the quads' textures)
  SlicePanes(const SlicePanes&) = delete;
  SlicePanes& operator=(const SlicePanes&) = delete;

  // footprintGeneration changes whenever the lens footprint (camera, pose, lenses) changes.
  // Remakes what changed and puts the marks on ImGui's background list (during the ImGui frame).
  void draw(const GuiState& s, const PaneLayout& layout, const LensFootprint& footprint,
            std::uint64_t footprintGeneration);
  // The panes' images as draw() placed them, in GL (after the clear, before ImGui's draw data):
  // framebuffer height and the window-to-framebuffer scale.
  void drawImages(int framebufferHeight, float sx, float sy) const;
  // The frame of a pane as drawn (for mouse input): the same fit draw() uses.
  SliceFrame frame(const GuiState& s, const PaneLayout& layout, SliceAxis axis) const;
  // Textures remade since the start (statistics).
  std::uint64_t remakes() const { return remakes_; }
  double remakeCpuMs() const { return remakeCpuMs_; }  // GUI-thread CPU time spent remaking them

 private:
  struct Key {
    double depth = 0, window = 0, level = 0;
    float overlay = 0;
    std::uint64_t tfGeneration = 0, footprint = 0;
    std::vector<std::uint8_t> visible;
    int convention = 0;
    bool showFootprint = false;
    bool valid = false;
    bool operator==(const Key&) const = default;
  };
  std::array<GlImageQuad, kSliceAxes> quad_;
  struct Placed {
    bool shown = false;
    PaneRect pane;               // window coordinates
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the image's corners on the window
  };
  std::array<Placed, kSliceAxes> placed_{};
  std::array<SliceImage, kSliceAxes> img_{};
  std::array<Key, kSliceAxes> key_{};
  std::uint64_t remakes_ = 0;
  double remakeCpuMs_ = 0;
};

}  // namespace ll::app
