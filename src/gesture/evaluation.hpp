#pragma once
// Replays a recording through the recognizer and measures it: poses, events, circles against
// the service's own circle labels, lens steadiness, two-handed use. Shared by
// `layerlens gesture eval` and the tests, so the documented numbers are the tested ones.
#include <map>
#include <string>
#include <vector>

#include "gesture/recognizer.hpp"
#include "gesture/recording.hpp"

namespace ll::gesture {

// Runs the recognizer over all frames; events in time order.
std::vector<GestureEvent> replayEvents(const Recording& rec, const RecognizerParams& p);

struct CircleMatchParams {
  double minProgress = 1.0;  // reference circles: the service's progress (turns) ...
  double minRadius = 10;     // ... and radius (mm) to count
  double slackSeconds = 0.1; // intervals overlap when they come within this of each other
  // The service reports a circle first when ~0.75 turn is already drawn (its minimum arc), so a
  // circle first reported this early began before the recording did: its path is not in the
  // file, and it is not counted (neither found nor missed; detections on it are ignored).
  double minFirstReportSeconds = 0.35;
};

struct CircleLabel {
  int handId = 0, fingerId = 0;  // fingerId: pointable id
  double t0 = 0, t1 = 0;
  double progress = 0, radius = 0;
};

struct RecordingEval {
  std::string name;
  int frames = 0, malformed = 0, twoHandFrames = 0;
  double seconds = 0;
  std::vector<int> handIds;
  std::map<std::string, int> posesFound;  // pose name -> times it was entered
  std::map<std::string, int> eventsByType;
  // Circles: our detector on every fingertip track vs. the service's circles.
  std::vector<CircleLabel> references;  // counted ones only
  std::vector<CircleLabel> detections;
  int ignoredDetections = 0;  // matched only a reference below the thresholds (neither TP nor FP)
  int truePositives = 0, falsePositives = 0, matchedReferences = 0;
  bool labelled = false;  // the service reported gestures at all (gesture recognition was on)
  // The same at hand level: detections (and references) of one hand that overlap in time are one
  // hand circle (a hand circling moves all its fingertips in loops at once).
  int handReferences = 0, handDetections = 0, handTruePositives = 0, handFalsePositives = 0,
      handMatchedReferences = 0, handIgnored = 0;
  int layerEvents = 0;
  // Lens steadiness at 512x512: RMS distance (px) of the lens centre from its own 0.1 s moving
  // average, over the frames where the lens hand steers the lens and holds (raw tip slower than
  // holdSpeed mm/s); raw = the same mapping without the filter.
  int lensFrames = 0, holdFrames = 0;
  double lensJitterPx = 0, rawJitterPx = 0;
  // Frames where the model hand was engaged and the lens hand steered the lens at the same time.
  int bothHandsFrames = 0;
  int modelAndLensFrames = 0;  // ... and in which both a Model and a Lens event were emitted
};

RecordingEval evaluateRecording(const Recording& rec, const RecognizerParams& p, const CircleMatchParams& m = {},
                                double holdSpeed = 100);

// Reference circles of a recording (all of them; `counted` selects those passing `m`).
std::vector<CircleLabel> referenceCircles(const Recording& rec, const CircleMatchParams& m, bool counted);

}  // namespace ll::gesture
