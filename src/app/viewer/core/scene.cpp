#include "app/viewer/core/scene.hpp"

#include "core/error.hpp"

namespace ll::app {

Scene loadScene(const std::filesystem::path& path, const std::string& tfSpec, const io::ReadOptions& read) {
  scene::ResolvedInput in = scene::resolveInput(path, read, tfSpec);
  Scene s;
  s.source = path;
  s.volume = in.volume;
  s.histogram = in.volume->histogram(256);
  s.tf = std::move(in.tf);
  s.tfOrigin = std::move(in.tfOrigin);
  s.why = std::move(in.why);
  s.layered = in.layered;
  s.modality = in.modality;
  // Layered inputs sample by label even under a non-disjoint --tf: the band borders are real.
  s.labelSampling = in.layered || in.labelSampling;
  s.initialLayer = in.initialLayer;
  s.view = in.view;
  s.frame = in.frame;
  s.frames = in.frames;
  s.read = read;
  s.tfSpec = tfSpec;
  return s;
}

Scene reloadFrame(const Scene& scene, int frame) {
  io::ReadOptions read = scene.read;
  read.frame = frame;
  return loadScene(scene.source, scene.tfSpec, read);
}

CameraState cameraFor(const scene::DefaultView& v) {
  // CameraState: azimuth 0, elevation 0 looks at the face; +90 azimuth puts the eye on the
  // patient's left (as render::makeViewCamera's azimuth); elevation raises the eye.
  CameraState c;
  switch (v.view) {
    case render::NamedView::Anterior: break;
    case render::NamedView::Posterior: c.azimuthDeg = 180; break;
    case render::NamedView::Left: c.azimuthDeg = 90; break;
    case render::NamedView::Right: c.azimuthDeg = -90; break;
    case render::NamedView::Superior: c.elevationDeg = 89; break;
    case render::NamedView::Inferior: c.elevationDeg = -89; break;
  }
  c.azimuthDeg += v.azimuthDeg;
  c.elevationDeg += v.elevationDeg;
  c.zoom = v.zoom;
  return c;
}

}  // namespace ll::app
