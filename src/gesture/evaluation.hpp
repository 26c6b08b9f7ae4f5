#pragma once
// Replays a recording through the recognizer and measures it: poses, events, circles against
// the service's own circle labels, lens steadiness, two-handed use. Shared by
// `layerlens gesture eval` and the tests, so the documented numbers are the tested ones.
#include <algorithm>
#include <cmath>
#include <cstdint>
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
  int id = -1;                   // the service's gesture id (-1 for our detections)
  double t0 = 0, t1 = 0;
  double progress = 0, radius = 0;
  double alignment = 1, palmSwingDeg = 0;  // our detections only (see Circle)
  // Ground-truth units: one per completed turn (progress crossing 1, 2, 3, ...), as our
  // detector emits one event per turn. At least 1.
  int turns() const { return std::max(1, int(std::floor(progress + 1e-9))); }
};

// How a detection was judged against the references.
enum class MatchStatus { TruePositive, FalsePositive, Ignored };

// Circles of one recording or of several, matched one to one: a detection takes one unused turn
// of a counted reference of the same hand and finger overlapping it in time; a detection that
// overlaps only references whose turns are all taken is a false positive (a second event for
// one turn), one that overlaps only uncounted references is ignored.
struct CircleScore {
  int truePositives = 0, falsePositives = 0, ignored = 0;
  int referenceTurns = 0, foundTurns = 0;
  std::vector<MatchStatus> status;  // per detection
  std::vector<int> found;           // per reference: turns matched
  double precision() const { return truePositives + falsePositives > 0 ? double(truePositives) / (truePositives + falsePositives) : 1.0; }
  double recall() const { return referenceTurns > 0 ? double(foundTurns) / referenceTurns : 1.0; }
  double f1() const { double p = precision(), r = recall(); return p + r > 0 ? 2 * p * r / (p + r) : 0.0; }
  void add(const CircleScore& o);
};

CircleScore matchCircles(const std::vector<CircleLabel>& detections, const std::vector<CircleLabel>& references,
                         const std::vector<CircleLabel>& dontCare, double slackSeconds);

struct RecordingEval {
  std::string name;
  int frames = 0, malformed = 0, twoHandFrames = 0;
  double seconds = 0;
  std::int64_t firstUs = 0, lastUs = 0;  // the service's clock: recordings that overlap are one session
  std::vector<int> handIds;
  std::map<std::string, int> posesFound;  // pose name -> times it was entered
  std::map<std::string, int> eventsByType;
  // Circles: our detector on every fingertip track vs. the service's circles.
  std::vector<CircleLabel> references;  // counted ones only
  std::vector<CircleLabel> dontCare;    // below the thresholds, or begun before the file
  // Every full turn the geometric criteria found, before the pointing and palm criteria (which
  // only accept or reject a found turn, so these are the same for all their thresholds).
  std::vector<CircleLabel> candidates;
  std::vector<CircleLabel> detections;  // candidates that pass the recognizer's CircleParams
  CircleScore circles;                  // detections vs. references, per finger
  bool labelled = false;  // the service reported gestures at all (gesture recognition was on)
  // The same at hand level: detections (and references) of one hand that overlap in time are one
  // hand circle (a hand circling moves all its fingertips in loops at once).
  int handReferences = 0, handDetections = 0;
  CircleScore handCircles;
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

// Per-finger circle score of one evaluated recording with other pointing/palm thresholds.
CircleScore scoreCircles(const RecordingEval& ev, double minAlignment, double maxPalmSwingDeg, const CircleMatchParams& m = {});

// The pointing/palm thresholds of CircleParams, chosen on labelled recordings: the grid point
// with the best per-finger F1; ties go to the least restrictive (lowest alignment, then largest
// swing), so that nothing is rejected that the data do not ask to reject.
struct CircleThresholds {
  double minAlignment = 0, maxPalmSwingDeg = 180;
  double trainF1 = 0;
};
CircleThresholds selectCircleThresholds(const std::vector<const RecordingEval*>& train, const CircleMatchParams& m = {});

// Leave one session out over the labelled recordings (a session: recordings whose service
// timestamps overlap, e.g. one take subsampled to several frame rates): thresholds chosen on the
// others, scored on the held-out one.
struct HeldOutSession {
  std::vector<std::string> recordings;
  CircleThresholds chosen;
  CircleScore test;
};
std::vector<HeldOutSession> leaveOneSessionOut(const std::vector<RecordingEval>& evals, const CircleMatchParams& m = {});

// The totals over a folder of recordings (`layerlens gesture eval`): circle scores summed over
// the labelled recordings (per finger and per hand), the detections in recordings without labels
// (precision needs labels: recordings made with the service's gestures off have none), leave one
// session out, and the thresholds selected on all labelled recordings.
struct EvaluationSummary {
  CircleScore total, hand, loso;
  int unlabelledDetections = 0;
  std::vector<HeldOutSession> sessions;
  CircleThresholds selectedOnAll;
};
EvaluationSummary summarizeEvaluations(const std::vector<RecordingEval>& evals, const CircleMatchParams& m = {});

}  // namespace ll::gesture
