#include "scene/clip.hpp"

#include <cmath>

#include "core/error.hpp"

namespace ll::scene {

CentredClip centredClip(Vec3 normal, double shift, const std::string& field) {
  const double len = length(normal);
  if (!(len > 0) || !std::isfinite(len))
    throw InputError("", field, "expected a non-zero normal NX,NY,NZ");
  if (!std::isfinite(shift)) throw InputError("", field, "expected a finite shift D in mm");
  return {normal / len, shift};
}

std::vector<CentredClip> centredClips(const std::vector<std::array<double, 4>>& planes, const std::string& field) {
  if (planes.size() > std::size_t(render::kMaxClipPlanes))
    throw InputError("", field, "expected at most " + std::to_string(render::kMaxClipPlanes) + " clip planes");
  std::vector<CentredClip> out;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const auto& p = planes[i];
    out.push_back(centredClip(Vec3{p[0], p[1], p[2]}, p[3], field + "[" + std::to_string(i) + "]"));
  }
  return out;
}

render::ClipPlane clipPlaneOf(const CentredClip& c, const Box& volumeBounds) {
  return render::ClipPlane{Vec3f(c.normal), float(dot(c.normal, volumeBounds.center()) + c.shift)};
}

render::ClipPlanes clipPlanesOf(const std::vector<CentredClip>& clips, const Box& volumeBounds) {
  render::ClipPlanes out;
  for (const CentredClip& c : clips)
    if (out.count < render::kMaxClipPlanes) out.planes[out.count++] = clipPlaneOf(c, volumeBounds);
  return out;
}

}  // namespace ll::scene
