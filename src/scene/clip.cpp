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

render::ClipPlane clipPlaneOf(const CentredClip& c, const Box& volumeBounds) {
  return render::ClipPlane{Vec3f(c.normal), float(dot(c.normal, volumeBounds.center()) + c.shift)};
}

}  // namespace ll::scene
