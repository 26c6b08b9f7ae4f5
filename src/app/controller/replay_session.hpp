#pragma once
// A recorded hand session as a sequence of view states: the movie of what the session does to
// the view. `layerlens render VOLUME --replay FILE --frames N -o DIR` renders these (wired in
// cmd_render.cpp by the renderer/lead: for each state, cameraPose() + worldFromVolume() + the
// lenses -> one image).
#include <vector>

#include "app/controller/controller.hpp"
#include "gesture/recognizer.hpp"
#include "gesture/recording.hpp"

namespace ll::app {

struct ReplayOptions {
  gesture::RecognizerParams recognizer;
  ControllerParams controller;
  ViewState initial;
};

// The view state at `frames` evenly spaced times from the first to the last frame of the
// recording (frames == 1: the end state). Every event up to a time is applied before sampling.
std::vector<ViewState> replaySession(const gesture::Recording& rec, int frames, const ReplayOptions& opts = {});

}  // namespace ll::app
