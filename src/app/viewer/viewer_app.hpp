#pragma once
// The viewer's window and main loop (GUI thread). Owns the GLFW window, the ImGui context, the
// image quad and the render thread; feeds mouse, keys and hands into the view state; submits a
// snapshot per changed frame; shows the newest finished pass.
#include <memory>
#include <optional>

#include "app/viewer/core/scene.hpp"
#include "app/viewer/core/session.hpp"
#include "app/viewer/core/viewer_options.hpp"

namespace ll::app {

// Exit codes: 0 ok, 2 bad input, 3 no window could be opened (no display / no OpenGL 3.3).
inline constexpr int kExitNoDisplay = 3;

// session: a saved view to restore (its input is `scene`).
int runViewer(const ViewerOptions& options, Scene scene, std::optional<Session> session = std::nullopt);

}  // namespace ll::app
