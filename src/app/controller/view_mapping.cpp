#include "app/controller/view_mapping.hpp"

#include <algorithm>
#include <cmath>

#include "render/kernel/camera_setup.hpp"

namespace ll::app {

ll::LensMode toRenderLensMode(app::LensMode m) {
  switch (m) {
    case app::LensMode::Select: return ll::LensMode::Select;
    case app::LensMode::CutAway: return ll::LensMode::Cutaway;
    case app::LensMode::XRay: return ll::LensMode::XRay;
  }
  return ll::LensMode::Select;
}

RenderView renderViewFor(const ViewState& v, const Box& bounds, int width, int height, render::Projection projection,
                         int bandCount) {
  RenderView out;
  width = std::max(1, width);
  height = std::max(1, height);
  const CameraPose pose = cameraPose(v.camera, bounds);
  const double halfFov = 0.5 * pose.fovYDeg * 3.14159265358979323846 / 180.0;
  const double focal = length(pose.target - pose.eye);
  out.camera = render::lookAt(pose.eye, pose.target, pose.up, projection, std::tan(halfFov), focal * std::tan(halfFov),
                              width, height);
  out.worldFromModel = worldFromVolume(v.model, bounds.center());
  const float shorter = float(std::min(width, height));
  for (const LensState& l : v.lenses) {
    if (!l.enabled || bandCount <= 0) continue;
    Lens L;
    L.cx = float(l.x) * float(width);
    L.cy = float(l.y) * float(height);
    L.radius = float(l.radius) * shorter;
    L.shape = l.shape == LensShape::Circle ? ll::LensShape::Circle : ll::LensShape::RoundedRect;
    L.soft = float(std::clamp(l.softBorder, 0.0, 1.0)) * L.radius;
    L.band = std::clamp(l.layer, 0, bandCount - 1);
    L.mode = toRenderLensMode(l.mode);
    L.depthNear = float(l.depthNear);
    L.depthFar = float(l.depthFar);
    if (!out.lenses.add(L)) break;
  }
  return out;
}

}  // namespace ll::app
