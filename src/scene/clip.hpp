#pragma once
// A clip plane as people give one: a normal (any non-zero length) and a shift, meaning the plane
// through the volume's centre moved `shift` mm along the unit normal, the side the normal points
// to kept (the volume's own RAS+ frame, so the plane turns with the head). What `render --clip`,
// the Python API's `clip=` and the viewer's free planes mean; render::ClipPlane is the kernel's
// absolute form (dot(normal, p) >= offset).
#include <array>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "render/kernel/render_params.hpp"

namespace ll::scene {

struct CentredClip {
  Vec3 normal{1, 0, 0};  // unit
  double shift = 0;      // mm along normal from the volume's centre
};

// Checks and normalises; a zero or non-finite normal or a non-finite shift is an InputError
// naming `field`.
CentredClip centredClip(Vec3 normal, double shift, const std::string& field);

// Up to render::kMaxClipPlanes planes given as (nx, ny, nz, d), each through centredClip: more
// planes is an InputError naming `field`, a bad plane one naming `field[i]`.
std::vector<CentredClip> centredClips(const std::vector<std::array<double, 4>>& planes, const std::string& field);

// The kernel's plane for a volume with these world bounds.
render::ClipPlane clipPlaneOf(const CentredClip& c, const Box& volumeBounds);
// ... and the frame's set (RenderSettings::clip) of all of them, in order.
render::ClipPlanes clipPlanesOf(const std::vector<CentredClip>& clips, const Box& volumeBounds);

}  // namespace ll::scene
