// libFuzzer target: viewer session files (app::parseSession), as the viewer's File > Open session
// and `layerlens render --session` read them. A session that parses must hold what the viewer
// relies on (one visibility flag per band, lenses and clip planes within their fixed arrays, the
// active lens and layer in range, finite numbers), must save and parse back to the same text (what
// the viewer saves, it must reopen), and must give a finite camera for a render.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/viewer/core/session.hpp"
#include "core/error.hpp"

namespace {

bool finite(const ll::Vec3f& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check(const ll::app::Session& s) {
  using namespace ll;
  if (s.bandVisible.size() != s.tf.bands.size()) __builtin_trap();
  if (s.view.lenses.size() > std::size_t(kMaxLenses)) __builtin_trap();
  if (s.settings.clip.count < 0 || s.settings.clip.count > render::kMaxClipPlanes) __builtin_trap();
  if (!s.view.lenses.empty() && (s.view.activeLens < 0 || s.view.activeLens >= int(s.view.lenses.size()))) __builtin_trap();
  if (!s.tf.bands.empty() && (s.view.layer < 0 || s.view.layer >= int(s.tf.bands.size()))) __builtin_trap();
  if (s.width < 1 || s.height < 1 || s.width > 16384 || s.height > 16384) __builtin_trap();
  // The render of the session (render --session, the viewer's 3D view) over a 200 mm head.
  const Box bounds{Vec3{-100, -110, -90}, Vec3{100, 90, 110}};
  const app::RenderSnapshot snap = app::snapshotFor(s, bounds);
  const render::Camera& c = snap.camera;
  if (!finite(c.position) || !finite(c.forward) || !finite(c.up) || !finite(c.right) || !std::isfinite(c.tanHalfFovY) ||
      !std::isfinite(c.orthoHalfHeight))
    __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = "/fuzz/session.json";
  ll::app::Session s;
  try {
    s = ll::app::parseSession(std::string(reinterpret_cast<const char*>(data), size), file);
  } catch (const ll::Error&) {
    return 0;
  }
  check(s);
  // Saved and reopened: the same session, to the byte.
  const std::string saved = ll::app::sessionToJson(s);
  try {
    if (ll::app::sessionToJson(ll::app::parseSession(saved, file)) != saved) __builtin_trap();
  } catch (const ll::Error&) {
    __builtin_trap();  // the viewer saved a session it cannot reopen
  }
  return 0;
}
