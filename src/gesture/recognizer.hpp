#pragma once
// Hand frames -> gesture events (the paper's Sect. 2.4 interaction, made robust):
//  - the model hand (left; right when leftHanded) held open drives the model: each frame the
//    change of its filtered palm basis (normal x direction) is a rotation, the change of its
//    filtered palm position a translation; a dead zone swallows tremor (rubber band: the anchor
//    trails the hand by the dead-zone size, so motion past it is passed on smoothly); the clutch
//    opens when the hand closes (fist/other pose) or leaves, and re-engages without a jump;
//  - the lens hand (right; left when leftHanded) in the point pose (or open, see
//    lensFollowsOpenHand) moves the lens with its filtered index tip (see ScreenMapping), and a
//    circle of its index tip in the point pose steps the layer.
// Either hand may be absent; every rule works with one hand.
#include <map>
#include <vector>

#include "gesture/circle_detector.hpp"
#include "gesture/gesture_event.hpp"
#include "gesture/one_euro.hpp"
#include "gesture/pose.hpp"
#include "gesture/screen_mapping.hpp"

namespace ll::gesture {

struct RecognizerParams {
  bool leftHanded = false;  // swap the roles of the hands
  PoseParams pose;
  OneEuroParams palmFilter{1.0, 0.02, 1.0};   // mm and unit vectors
  OneEuroParams basisFilter{1.5, 0.5, 1.0};
  OneEuroParams tipFilter{0.8, 0.01, 1.0};    // the lens must be steady while the finger rests
  double rotationDeadZoneRad = 0.02;          // ~1.1 degrees
  double translationDeadZoneMm = 2.0;
  double lensEpsilon = 1e-4;                  // normalized: smaller lens moves are not reported
  ScreenMapping screen;
  CircleParams circle;
  bool layerNeedsPoint = true;  // circles step the layer only if the lens hand pointed all along
  // The lens follows the index tip in the point pose (the paper) and, with this, also while the
  // lens hand is open (index extended), so both hands can work at once in natural postures.
  bool lensFollowsOpenHand = true;
};

class Recognizer {
 public:
  explicit Recognizer(RecognizerParams p = {}) : p_(p) {}
  // Feeds one frame; appends the events it causes to `out`.
  void update(const HandFrame& f, std::vector<GestureEvent>& out);
  void reset();
  const RecognizerParams& params() const { return p_; }
  Side modelSide() const { return p_.leftHanded ? Side::Right : Side::Left; }
  Side lensSide() const { return p_.leftHanded ? Side::Left : Side::Right; }
  // Whether a lens hand in this stable pose steers the lens.
  bool steersLens(Pose pose) const { return pose == Pose::Point || (p_.lensFollowsOpenHand && pose == Pose::Open); }

 private:
  struct HandState {
    bool present = false;
    int id = -1;
    PoseTracker pose;
    OneEuro3 palm, normal, dir, tip;
    bool clutched = false;
    Vec3 anchorPos;
    Quat anchorRot;
    CircleDetector circles;
    bool lensSent = false;
    double pointSince = -1;  // when the stable pose last became Point (-1: not pointing)
    double lastX = -1, lastY = -1, lastR = -1;
  };
  HandState& state(Side s) { return s == Side::Left ? left_ : right_; }
  void resetHand(HandState& h);
  void handLost(Side s, double t, std::vector<GestureEvent>& out);
  void modelHand(const Hand& h, HandState& st, double t, std::vector<GestureEvent>& out);
  void lensHand(const HandFrame& f, const Hand& h, HandState& st, double t, std::vector<GestureEvent>& out);

  RecognizerParams p_;
  bool started_ = false;
  std::int64_t t0_ = 0;
  HandState left_, right_;
};

// Palm orientation as a rotation: columns (normal x direction, normal, direction), with the
// normal made orthogonal to the direction.
Quat palmRotation(Vec3 normal, Vec3 direction);

}  // namespace ll::gesture
