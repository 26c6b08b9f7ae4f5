// layerlens-viewer: the desktop viewer (`layerlens view INPUT` execs this program).
#include <cstdio>
#include <exception>
#include <optional>

#include "app/viewer/core/scene.hpp"
#include "app/viewer/core/session.hpp"
#include "app/viewer/core/viewer_options.hpp"
#include "app/viewer/viewer_app.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  try {
    auto options = ll::app::parseViewerOptions(argc, argv);
    if (!options) return 0;
    // A session names its own input (and frame); its TF replaces the input's default.
    std::optional<ll::app::Session> session;
    if (!options->session.empty()) {
      session = ll::app::loadSession(options->session);
      options->input = session->input;
      options->read.frame = session->frame;
    }
    ll::app::Scene scene = ll::app::loadScene(options->input, options->tf, options->read);
    if (scene.frames > 1)
      std::fprintf(stderr, "layerlens view: note: %s holds %d frames; showing frame %d (the frame slider picks another)\n",
                   scene.source.string().c_str(), scene.frames, scene.frame);
    return ll::app::runViewer(*options, std::move(scene), std::move(session));
  } catch (const ll::Error& e) {
    std::fprintf(stderr, "layerlens view: error: %s\n", e.what());
    return e.kind() == ll::ErrorKind::Internal ? 1 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "layerlens view: error: %s\n", e.what());
    return 1;
  }
}
