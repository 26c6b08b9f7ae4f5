#include "gesture/recognizer.hpp"

namespace ll::gesture {

Quat palmRotation(Vec3 normal, Vec3 direction) {
  Vec3 d = normalize(direction);
  Vec3 n = normalize(normal - d * dot(normal, d));
  Vec3 x = cross(n, d);
  return Quat::fromBasis(x, n, d);
}

void Recognizer::reset() {
  started_ = false;
  resetHand(left_);
  resetHand(right_);
}

void Recognizer::resetHand(HandState& h) {
  h.present = false;
  h.id = -1;
  h.pose = PoseTracker(p_.pose);
  h.palm = OneEuro3(p_.palmFilter);
  h.normal = OneEuro3(p_.basisFilter);
  h.dir = OneEuro3(p_.basisFilter);
  h.tip = OneEuro3(p_.tipFilter);
  h.clutched = false;
  h.circles = CircleDetector(p_.circle);
  h.lensSent = false;
}

void Recognizer::handLost(Side s, double t, std::vector<GestureEvent>& out) {
  HandState& st = state(s);
  if (!st.present) return;
  if (st.clutched) {
    GestureEvent e;
    e.type = EventType::Clutch;
    e.t = t;
    e.side = s;
    e.handId = st.id;
    e.engaged = false;
    out.push_back(e);
  }
  GestureEvent e;
  e.type = EventType::Pose;
  e.t = t;
  e.side = s;
  e.handId = st.id;
  e.pose = Pose::None;
  out.push_back(e);
  resetHand(st);
}

void Recognizer::update(const HandFrame& f, std::vector<GestureEvent>& out) {
  if (!started_) {
    started_ = true;
    t0_ = f.timestampUs;
  }
  double t = double(f.timestampUs - t0_) * 1e-6;
  for (Side s : {Side::Left, Side::Right}) {
    const Hand* h = f.hand(s);
    HandState& st = state(s);
    if (!h || (st.present && h->id != st.id)) handLost(s, t, out);  // a new id is a new hand
    if (!h) continue;
    if (!st.present) {
      st.present = true;
      st.id = h->id;
    }
    Pose before = st.pose.pose();
    Pose now = st.pose.update(*h, t);
    if (now != before) {
      GestureEvent e;
      e.type = EventType::Pose;
      e.t = t;
      e.side = s;
      e.handId = h->id;
      e.pose = now;
      out.push_back(e);
    }
    if (s == modelSide()) modelHand(*h, st, t, out);
    else lensHand(f, *h, st, t, out);
  }
}

void Recognizer::modelHand(const Hand& h, HandState& st, double t, std::vector<GestureEvent>& out) {
  Vec3 pos = st.palm.filter(h.palmPosition, t);
  Vec3 nrm = st.normal.filter(h.palmNormal, t);
  Vec3 dir = st.dir.filter(h.direction, t);
  Quat rot = palmRotation(nrm, dir);
  bool open = st.pose.pose() == Pose::Open;
  if (open != st.clutched) {
    st.clutched = open;
    st.anchorPos = pos;
    st.anchorRot = rot;
    GestureEvent e;
    e.type = EventType::Clutch;
    e.t = t;
    e.side = modelSide();
    e.handId = h.id;
    e.engaged = open;
    out.push_back(e);
    return;
  }
  if (!open) return;
  GestureEvent e;
  e.type = EventType::Model;
  e.t = t;
  e.side = modelSide();
  e.handId = h.id;
  bool moved = false;
  // Rubber-band dead zones: only the part of the motion beyond the zone is passed on.
  Quat delta = (rot * st.anchorRot.conjugate()).normalized();
  double ang = delta.angle();
  if (ang > p_.rotationDeadZoneRad) {
    Quat step = Quat::fromAxisAngle(delta.axis(), ang - p_.rotationDeadZoneRad);
    st.anchorRot = (step * st.anchorRot).normalized();
    e.rotation = step;
    moved = true;
  }
  Vec3 d = pos - st.anchorPos;
  double len = length(d);
  if (len > p_.translationDeadZoneMm) {
    Vec3 step = d * (1 - p_.translationDeadZoneMm / len);
    st.anchorPos = st.anchorPos + step;
    e.translation = step;
    moved = true;
  }
  if (moved) out.push_back(e);
}

void Recognizer::lensHand(const HandFrame& f, const Hand& h, HandState& st, double t, std::vector<GestureEvent>& out) {
  const Finger* index = h.finger(FingerType::Index);
  if (!index) return;
  bool pointing = st.pose.pose() == Pose::Point;
  if (!pointing) st.pointSince = -1;
  else if (st.pointSince < 0) st.pointSince = t;
  // The whole circle must be drawn while pointing (a circle that began as an open-hand wave is no
  // command); the pose needs holdSeconds to settle, hence the slack.
  auto c = st.circles.update(t, index->tipPosition, index->direction, h.palmNormal);
  if (c && (!p_.layerNeedsPoint || (pointing && st.pointSince <= c->t0 + p_.pose.holdSeconds))) {
    GestureEvent e;
    e.type = EventType::Layer;
    e.t = t;
    e.side = lensSide();
    e.handId = h.id;
    e.layerStep = c->clockwise;
    e.circle = *c;
    out.push_back(e);
  }
  Vec3 tip = st.tip.filter(index->tipPosition, t);  // filtered even when not steering: no lag on entry
  if (!steersLens(st.pose.pose())) {
    st.lensSent = false;
    return;
  }
  auto m = p_.screen.map(tip, &f);
  if (st.lensSent && std::fabs(m.x - st.lastX) < p_.lensEpsilon && std::fabs(m.y - st.lastY) < p_.lensEpsilon &&
      std::fabs(m.radius - st.lastR) < p_.lensEpsilon)
    return;
  st.lensSent = true;
  st.lastX = m.x;
  st.lastY = m.y;
  st.lastR = m.radius;
  GestureEvent e;
  e.type = EventType::Lens;
  e.t = t;
  e.side = lensSide();
  e.handId = h.id;
  e.lensX = m.x;
  e.lensY = m.y;
  e.lensRadius = m.radius;
  out.push_back(e);
}

}  // namespace ll::gesture
