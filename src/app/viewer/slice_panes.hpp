#pragma once
// The slice panes on screen: one texture per pane (the CPU-resampled slice of
// app/viewer/core/slice_view.hpp, remade only when its slice or look changes, so panes redraw
// at the display's rate), the crosshair at the cursor, the orientation letters and the pane
// titles. Drawn with ImGui's background draw list, under the panels.
#include <epoxy/gl.h>

#include <array>
#include <cstdint>
#include <vector>

#include "app/viewer/core/slice_view.hpp"
#include "app/viewer/gui_state.hpp"

namespace ll::app {

double threadCpuMs();  // CPU time of the calling thread, ms

class SlicePanes {
 public:
  SlicePanes();  // needs a current GL context
  ~SlicePanes();
  SlicePanes(const SlicePanes&) = delete;
  SlicePanes& operator=(const SlicePanes&) = delete;

  // footprintGeneration changes whenever the lens footprint (camera, pose, lenses) changes.
  void draw(const GuiState& s, const PaneLayout& layout, const LensFootprint& footprint,
            std::uint64_t footprintGeneration);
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
  std::array<GLuint, kSliceAxes> tex_{};
  std::array<SliceImage, kSliceAxes> img_{};
  std::array<Key, kSliceAxes> key_{};
  std::uint64_t remakes_ = 0;
  double remakeCpuMs_ = 0;
};

}  // namespace ll::app
