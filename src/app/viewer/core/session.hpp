#pragma once
// A viewer session: the whole view state (input, TF, layers shown, lenses, layer, camera, model
// pose, render settings, cursor, layout, slice look) as a versioned JSON file, so a view can be
// reopened in the viewer or rendered headless (`layerlens render --session FILE -o out.png`)
// into the same image as the viewer's 3D view.
//
// Format (docs/viewer.md): {"format": "layerlens-session", "version": 1, "input": PATH, ...}.
// Parsing checks every field and throws ll::InputError(file, field, what was expected).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "app/controller/view_state.hpp"
#include "app/viewer/core/render_snapshot.hpp"
#include "app/viewer/core/slice_view.hpp"
#include "core/math.hpp"
#include "render/kernel/render_params.hpp"
#include "transfer/transfer_function.hpp"

namespace ll::app {

inline constexpr int kSessionVersion = 1;

// What the slice panes show and how (the part of the view the 3D render does not need).
struct SliceState {
  Layout layout = Layout::ThreeD;
  Convention convention = Convention::Radiological;
  WindowLevel wl;
  float overlayOpacity = 0.35f;
  bool showFootprint = true;
  bool lookHere = false;      // the active lens follows the cursor
  double lookHereDepthMm = 20;  // the lens's depth range ends this far behind the cursor
  Vec3 cursor;                // world (RAS+ mm, the volume's own frame)
};

struct Session {
  std::filesystem::path input;  // absolute when saved by the viewer
  int frame = 0;                // of a 4-D input
  TransferFunction tf;          // data units, as edited
  std::vector<std::uint8_t> bandVisible;
  ViewState view;
  render::Projection projection = render::Projection::Perspective;
  render::RenderSettings settings;  // downsample/stepScale are the worker's, not saved
  ProgressiveOptions progressive;
  int width = 512, height = 512;    // the 3D view's render size in pixels
  SliceState slices;
};

std::string sessionToJson(const Session& s);
// `file` names the source in errors; relative input paths resolve against the file's folder.
Session parseSession(const std::string& text, const std::filesystem::path& file);
Session loadSession(const std::filesystem::path& file);
void saveSession(const Session& s, const std::filesystem::path& file);  // atomically

// The render snapshot of a view (what the viewer submits and `render --session` renders): the
// camera, model pose and lenses of `view` for a width x height render of a volume with these
// world bounds.
RenderSnapshot snapshotFor(const ViewState& view, const TransferFunction& tf, const std::vector<std::uint8_t>& bandVisible,
                           const render::RenderSettings& settings, const ProgressiveOptions& progressive,
                           render::Projection projection, const Box& worldBounds, int width, int height);
RenderSnapshot snapshotFor(const Session& s, const Box& worldBounds);

// "Look here": the active lens's centre goes to the projection of `cursorWorld` (the volume's
// frame; the model pose is applied) and its depth range runs from the eye to depthBehindMm
// behind the point, so the lens shows its layer at the point. False (nothing changed) when the
// point is behind the eye or there is no enabled lens.
bool lookHere(ViewState& view, const Box& worldBounds, int width, int height, render::Projection projection,
              const Vec3& cursorWorld, double depthBehindMm);

}  // namespace ll::app
