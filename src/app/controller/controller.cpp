#include "app/controller/controller.hpp"

#include <algorithm>
#include <cmath>

namespace ll::app {

Controller::Controller(ControllerParams p, ViewState initial) : p_(p), initial_(initial), s_(initial) {
  if (s_.lenses.empty()) s_.lenses.push_back({});
}

void Controller::setLayerCount(int n) {
  s_.layerCount = std::max(1, n);
  initial_.layerCount = s_.layerCount;
  s_.layer = std::clamp(s_.layer, 0, s_.layerCount - 1);
  for (auto& l : s_.lenses) l.layer = std::clamp(l.layer, 0, s_.layerCount - 1);
}

void Controller::setViewport(int w, int h) { aspect_ = (w > 0 && h > 0) ? double(w) / h : 1.0; }

void Controller::reset() {
  int n = s_.layerCount;
  s_ = initial_;
  if (s_.lenses.empty()) s_.lenses.push_back({});
  setLayerCount(n);
}

LensState& Controller::lens() {
  s_.activeLens = std::clamp(s_.activeLens, 0, int(s_.lenses.size()) - 1);
  return s_.lenses[std::size_t(s_.activeLens)];
}

void Controller::stepLayer(int delta) {
  int n = s_.layerCount;
  int l = s_.layer + delta;
  l = p_.wrapLayers ? ((l % n) + n) % n : std::clamp(l, 0, n - 1);
  s_.layer = l;
  lens().layer = l;
}

namespace {
bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const gesture::Quat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}
}  // namespace

void Controller::apply(const gesture::GestureEvent& e) {
  using gesture::EventType;
  switch (e.type) {
    case EventType::Model: {
      if (!finite(e.rotation) || !finite(e.translation)) {
        ++counters_.ignored;
        return;
      }
      // The event is in the view frame (leap axes = view axes); the pose lives in world.
      Quat viewFromWorld = viewFromWorldRotation(s_.camera);
      Quat worldFromView = viewFromWorld.conjugate();
      Quat r = e.rotation.normalized();
      bool clamped = false;
      double angle = r.angle() * p_.rotationGain;
      const double maxAngle = p_.maxRotationPerEventDeg * M_PI / 180;
      if (std::fabs(angle) > maxAngle) {
        angle = std::copysign(maxAngle, angle);
        clamped = true;
      }
      if (angle != r.angle()) r = Quat::fromAxisAngle(r.axis(), angle);
      Vec3 t = e.translation * p_.translationGain;
      const double len = length(t);
      if (len > p_.maxTranslationPerEventMm) {
        t = t * (p_.maxTranslationPerEventMm / len);
        clamped = true;
      }
      if (clamped) ++counters_.clamped;
      Quat rWorld = (worldFromView * r * viewFromWorld).normalized();
      s_.model.rotation = (rWorld * s_.model.rotation).normalized();
      s_.model.translation = s_.model.translation + worldFromView.rotate(t);
      break;
    }
    case EventType::Lens: {
      if (!std::isfinite(e.lensX) || !std::isfinite(e.lensY) || !std::isfinite(e.lensRadius)) {
        ++counters_.ignored;
        return;
      }
      LensState& l = lens();
      l.x = std::clamp(e.lensX, 0.0, 1.0);
      l.y = std::clamp(e.lensY, 0.0, 1.0);
      l.radius = std::clamp(e.lensRadius, p_.minLensRadius, p_.maxLensRadius);
      break;
    }
    case EventType::Layer: stepLayer(e.layerStep > 0 ? 1 : e.layerStep < 0 ? -1 : 0); break;
    case EventType::Pose:
    case EventType::Clutch: break;  // state of the hands, not of the view
  }
}

Vec3 Controller::trackballPoint(double x, double y) const {
  // Shoemake's arcball on a unit sphere filling the shorter window side; points outside the
  // sphere go onto its rim.
  double sx = (2 * x - 1) * std::max(aspect_, 1.0), sy = (1 - 2 * y) * std::max(1.0 / aspect_, 1.0);
  double d2 = sx * sx + sy * sy;
  if (d2 <= 1) return {sx, sy, std::sqrt(1 - d2)};
  double d = std::sqrt(d2);
  return {sx / d, sy / d, 0};
}

void Controller::mouseDown(MouseButton b, double x, double y, Modifiers m) {
  lastX_ = x;
  lastY_ = y;
  if (b == MouseButton::Left && !m.shift) rotating_ = true;
  else panning_ = true;
}

void Controller::mouseMove(double x, double y, Modifiers) {
  if (s_.lensFollowsCursor || followHeld_) {
    lens().x = std::clamp(x, 0.0, 1.0);
    lens().y = std::clamp(y, 0.0, 1.0);
  }
  if (rotating_) {
    Vec3 a = trackballPoint(lastX_, lastY_), b = trackballPoint(x, y);
    Vec3 axis = cross(a, b);
    double ang = std::atan2(length(axis), dot(a, b));
    if (ang > 1e-9) {
      gesture::GestureEvent e;
      e.type = gesture::EventType::Model;
      e.rotation = Quat::fromAxisAngle(axis, ang);
      double g = p_.rotationGain;
      p_.rotationGain = 1;  // the mouse is direct manipulation, not scaled like the hand
      apply(e);
      p_.rotationGain = g;
    }
  } else if (panning_) {
    s_.camera.panX += (x - lastX_) * p_.panMmPerScreen / s_.camera.zoom;
    s_.camera.panY -= (y - lastY_) * p_.panMmPerScreen / s_.camera.zoom;
  }
  lastX_ = x;
  lastY_ = y;
}

void Controller::mouseUp(MouseButton) { rotating_ = panning_ = false; }

void Controller::wheel(double steps, Modifiers m) {
  if (m.ctrl) {
    LensState& l = lens();
    l.radius = std::clamp(l.radius * std::pow(p_.lensRadiusPerStep, steps), p_.minLensRadius, p_.maxLensRadius);
  } else {
    s_.camera.zoom = std::clamp(s_.camera.zoom * std::pow(p_.zoomPerWheelStep, steps), 0.05, 50.0);
  }
}

void Controller::keyDown(char key, Modifiers) {
  switch (key) {
    case '[': stepLayer(-1); break;
    case ']': stepLayer(+1); break;
    case 'r': reset(); break;
    case 'l': followHeld_ = true; break;
    case 'L': s_.lensFollowsCursor = !s_.lensFollowsCursor; break;
    case 'm': lens().mode = LensMode((int(lens().mode) + 1) % 3); break;
    case 's': lens().shape = lens().shape == LensShape::Circle ? LensShape::Rectangle : LensShape::Circle; break;
    case '+': wheel(+1, Modifiers{false, true, false}); break;
    case '-': wheel(-1, Modifiers{false, true, false}); break;
    case 'n': {
      LensState l = lens();
      l.x = std::clamp(l.x + 0.1, 0.0, 1.0);
      s_.lenses.push_back(l);
      s_.activeLens = int(s_.lenses.size()) - 1;
      break;
    }
    case 'x':
      if (s_.lenses.size() > 1) {
        s_.lenses.erase(s_.lenses.begin() + s_.activeLens);
        s_.activeLens = std::min(s_.activeLens, int(s_.lenses.size()) - 1);
      }
      break;
    case '\t':
      s_.activeLens = (s_.activeLens + 1) % int(s_.lenses.size());
      s_.layer = lens().layer;
      break;
    default: break;
  }
}

void Controller::keyUp(char key) {
  if (key == 'l') followHeld_ = false;
}

}  // namespace ll::app
