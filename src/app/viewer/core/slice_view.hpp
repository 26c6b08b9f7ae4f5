#pragma once
// The slice panes (axial, coronal, sagittal) without a window: where each pane sits in the
// layout, how a pane pixel maps to a world point and back, the orientation letters on its edges,
// and the pane's image (the volume resampled on the world grid, window/level, the layer overlay
// and the lens footprint), made on the CPU only when the slice or its look changes.
//
// Frames: world is RAS+ mm of the volume as its header places it (the slices do not follow the
// 3D view's model pose; the cursor lives in this frame too). Pane pixels: x right, y DOWN, in the
// window's screen coordinates. Conventions: radiological puts the patient's right on the screen's
// left in the axial and coronal panes (viewed from the feet / the front), neurological puts it
// on the right; the sagittal pane shows anterior on the left in both (the nose points left).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/image.hpp"
#include "core/math.hpp"
#include "core/names.hpp"
#include "core/volume.hpp"
#include "lens/lens.hpp"
#include "render/kernel/render_params.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::app {

enum class SliceAxis : int { Axial = 0, Coronal = 1, Sagittal = 2 };
inline constexpr int kSliceAxes = 3;
const char* sliceAxisName(SliceAxis a);

enum class Layout : int { ThreeD = 0, Slices = 1, Quad = 2 };
inline constexpr NameEntry<Layout> kLayoutNames[] = {
    {"3d", Layout::ThreeD}, {"slices", Layout::Slices}, {"quad", Layout::Quad}};

enum class Convention : int { Radiological = 0, Neurological = 1 };
inline constexpr NameEntry<Convention> kConventionNames[] = {
    {"radiological", Convention::Radiological}, {"neurological", Convention::Neurological}};

struct PaneRect {
  float x = 0, y = 0, w = 0, h = 0;
  bool contains(double px, double py) const { return w > 0 && h > 0 && px >= x && py >= y && px < x + w && py < y + h; }
};

// Pane index: the three SliceAxis values, then the 3D view.
inline constexpr int kPane3d = 3;
struct PaneLayout {
  PaneRect pane[4];  // w == 0: not shown in this layout
};
// quad: axial top left, sagittal top right, coronal bottom left, 3D bottom right (a 1-pixel
// gap between panes); slices: the three slices side by side; 3d: the 3D view alone.
PaneLayout layoutPanes(Layout layout, const PaneRect& view);
// The pane under a point, or -1.
int paneAt(const PaneLayout& l, double px, double py);

// A slice pane's axes as world unit vectors: screen right, screen up, and the plane's normal.
struct SlicePlane {
  SliceAxis axis = SliceAxis::Axial;
  Vec3 right, up, normal;
  int normalAxis = 2;  // the world axis the plane is normal to (0 x, 1 y, 2 z)
};
SlicePlane slicePlane(SliceAxis axis, Convention convention);

// The anatomical letter of a world direction's dominant axis (+x R, -x L, +y A, -y P, +z S, -z I).
char directionLetter(const Vec3& worldDirection);
// The letters on a pane's left, right, top and bottom edges.
struct EdgeLetters {
  char left, right, top, bottom;
};
EdgeLetters edgeLetters(const SlicePlane& plane);

// One slice shown in a pane: the plane through the cursor, the volume's world box fitted into
// the pane (uniform scale, centred, zoom > 1 magnifies about the pane centre).
struct SliceFrame {
  SlicePlane plane;
  PaneRect pane;
  Vec3 centreWorld;   // the world point at the pane's centre (on the plane)
  double mmPerPixel = 1;

  Vec3 worldAt(double px, double py) const;                  // pane pixel -> world (on the plane)
  void paneAt(const Vec3& world, double& px, double& py) const;  // world -> pane pixel (projected)
};
SliceFrame sliceFrame(SliceAxis axis, Convention convention, const Box& worldBounds, const Vec3& cursorWorld,
                      const PaneRect& pane, double zoom = 1.0);

// World distance of one slice step along the plane's normal: one voxel of the volume axis that
// runs most along it (the spacing itself for an axis-aligned volume).
double sliceStepMm(const Volume& volume, const SlicePlane& plane);

// Grey-value display: value `level - window/2` is black, `level + window/2` white.
struct WindowLevel {
  double window = 1, level = 0.5;
};
struct WindowPreset {
  const char* name;
  WindowLevel wl;
};
// CT presets in HU (radiopaedia's head windows): brain W80 L40, soft tissue W400 L50, bone W1800 L400.
inline constexpr WindowPreset kCtWindowPresets[] = {
    {"brain", {80, 40}}, {"soft tissue", {400, 50}}, {"bone", {1800, 400}}};
// The automatic window: the 1st to 99th percentile of the histogram's voxels above its lowest bin
// (the background of an MRI, the air of a CT), so a few bright voxels do not wash the slice out.
WindowLevel autoWindowLevel(const Histogram& histogram);

// The lens's region (the cone through its window, cut to its depth range) as the slices outline
// it: a world point (the volume's frame) is inside when the displayed point worldFromModel * p
// projects inside a lens and lies within its depth range.
struct LensFootprint {
  render::Camera camera;
  Mat4 worldFromModel = Mat4::identity();
  LensSet lenses;
  bool enabled = false;
  float weightAt(const Vec3& world) const;  // the strongest lens's weight, 0 outside every lens
};

struct SliceLook {
  WindowLevel wl;
  const TransferFunction* tf = nullptr;       // overlay colours: the band a voxel's value falls in
  const std::vector<std::uint8_t>* bandVisible = nullptr;  // hidden bands get no overlay
  float overlayOpacity = 0.35f;                // 0: no overlay
  double valueLo = 0, valueHi = 0;             // the volume's value range (the overlay's band table; 0, 0: none)
  LensFootprint footprint;                     // outlined in yellow where enabled
};

// A slice resampled on the world grid: texel (i, j) (j = 0 the top row) has its centre at
// origin + right * (i + 0.5) * texelMm - up * (j + 0.5) * texelMm, with origin the top-left
// corner of the volume's world box seen in the plane (at the cursor's depth).
struct SliceImage {
  Image rgba;
  Vec3 originWorld;  // top-left corner of texel (0, 0)
  double texelMm = 1;
  SlicePlane plane;
};
// Grey values trilinear (outside the volume: black, transparent); the overlay nearest-voxel, so
// it shows the voxels' own bands (no interpolated labels across a band border).
SliceImage renderSlice(const Volume& volume, const SlicePlane& plane, const Box& worldBounds, const Vec3& cursorWorld,
                       const SliceLook& look);

// The band a value falls in for the overlay: the band with the largest trapezoid weight there
// (the layered MRI's disjoint bands: the tissue), or -1.
int overlayBand(const TransferFunction& tf, float value);

}  // namespace ll::app
