#pragma once
// The viewer's movies (the Movie panel): the view states of a turntable of the current view or of
// a replayed hand recording, each rendered like the viewer's sharp pass (snapshotFor + the
// render thread's adapter) into one MP4 (ll::video). Runs on the calling thread.
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "app/controller/view_state.hpp"
#include "app/viewer/core/render_snapshot.hpp"
#include "core/volume.hpp"

namespace ll::app {

// n states, the camera turned 360/n degrees apart about the view-up axis from `start`.
std::vector<ViewState> turntableStates(const ViewState& start, int n);

// Renders every state with the look (TF, layers shown, settings, projection) of `look` at
// width x height and writes the MP4 atomically. progress(i, n) after each frame. memoryCap: the
// movie's renderer's (CpuFrameRenderer's; 0: its default budget). Throws ll::InputError when
// movies are unavailable, the renderer is over memoryCap (before the file is made) or the file
// cannot be written.
void recordMovie(const std::filesystem::path& path, const std::vector<ViewState>& states, const RenderSnapshot& look,
                 render::Projection projection, std::shared_ptr<const Volume> volume, bool labelSampling, int width,
                 int height, int fps, int threads, const std::function<void(int, int)>& progress = {},
                 std::uint64_t memoryCap = 0);

}  // namespace ll::app
