#include "gesture/pose.hpp"

namespace ll::gesture {

Pose rawPose(const Hand& h, Pose current, const PoseParams& p) {
  bool ext[5] = {false, false, false, false, false};
  bool seen[5] = {false, false, false, false, false};
  for (const auto& f : h.fingers) {
    ext[int(f.type)] = f.extended;
    seen[int(f.type)] = true;
  }
  int longFingers = int(ext[1]) + int(ext[2]) + int(ext[3]) + int(ext[4]);
  double fistGrab = current == Pose::Fist ? p.fistGrabExit : p.fistGrabEnter;
  if (h.grabStrength >= fistGrab || (seen[1] && longFingers == 0 && h.grabStrength > 0.3)) return Pose::Fist;
  if (ext[1] && !ext[2] && !ext[3] && !ext[4]) return Pose::Point;
  // Open: at least four digits out (the thumb may be tucked); once open, three suffice.
  int digits = longFingers + int(ext[0]);
  int need = current == Pose::Open ? 3 : 4;
  if (digits >= need && longFingers >= 3 && h.grabStrength <= p.openGrabMax) return Pose::Open;
  return Pose::Other;
}

Pose PoseTracker::update(const Hand& h, double t) {
  Pose raw = rawPose(h, stable_, p_);
  if (stable_ == Pose::None) {  // a hand that just appeared takes its first pose at once
    stable_ = candidate_ = raw;
    candidateSince_ = t;
    return stable_;
  }
  if (raw != candidate_) {
    candidate_ = raw;
    candidateSince_ = t;
  }
  if (candidate_ != stable_ && t - candidateSince_ >= p_.holdSeconds) stable_ = candidate_;
  return stable_;
}

}  // namespace ll::gesture
