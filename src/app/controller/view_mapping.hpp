#pragma once
// app/controller's ViewState (renderer-free numbers) -> what the renderer takes: the camera,
// the model pose matrix and the lenses in pixels, for a render view of width x height pixels.
#include "app/controller/view_state.hpp"
#include "core/math.hpp"
#include "lens/lens.hpp"
#include "render/kernel/render_params.hpp"

namespace ll::app {

struct RenderView {
  render::Camera camera;
  Mat4 worldFromModel = Mat4::identity();
  LensSet lenses;
};

// bounds: the volume's world bounding box (its centre is the pivot of the model pose).
// bandCount clamps each lens's layer. Orthographic cameras frame the same height as perspective
// ones at the focal distance.
RenderView renderViewFor(const ViewState& v, const Box& bounds, int width, int height, render::Projection projection,
                         int bandCount);

ll::LensMode toRenderLensMode(app::LensMode m);

}  // namespace ll::app
