#pragma once
// The virtual lens (paper Sect. 2.4, DESIGN.md "Lens"): a window on the screen plus the band it
// shows. Its region of interest (ROI) is the cone from the eye through the window (a cylinder
// for an orthographic camera), optionally cut to a depth range. A ray belongs to the cone
// exactly when its pixel lies inside the window, so the ROI test is a 2-D test on the ray's
// pixel; no 3-D cone geometry is needed per sample.
//
// Host-device (LL_HD): the one kernel evaluates lensWeight() per ray, on the CPU and with nvcc.
// Plain data, no allocation, no std:: calls that are not device-safe.
#include <cmath>

#include "core/hd.hpp"

namespace ll {

enum class LensShape : int { Circle = 0, RoundedRect = 1 };

// What the lens shows inside its ROI, relative to the context TF:
//   Select   (the paper) only the selected band keeps its opacity (optionally boosted); every
//            other band is 0.
//   Cutaway  the bands before the selected one (the outer layers: skin before muscle before
//            bone; CSF before GM before WM) are removed, the selected one and those after it
//            stay: the lens peels the head down to the selected layer.
//   XRay     the selected band keeps (boosted) opacity, every other band is scaled by xray.
enum class LensMode : int { Select = 0, Cutaway = 1, XRay = 2 };

inline constexpr int kMaxLenses = 4;

struct Lens {
  // Window, in FULL-resolution image pixels (x right, y down; pixel (x, y) has its centre at
  // (x + 0.5, y + 0.5)), the same frame as RayContext::px/py.
  float cx = 256.f, cy = 256.f;
  float radius = 80.f;      // circle radius; rounded rectangle: half width
  LensShape shape = LensShape::Circle;
  float aspect = 1.f;       // rounded rectangle: half height = radius * aspect
  float corner = 16.f;      // rounded rectangle: corner radius in pixels
  // Soft border in pixels, INSIDE the window: the weight is 1 up to `soft` pixels from the edge
  // and falls smoothly (smoothstep) to 0 at the edge. Outside the window the weight is exactly
  // 0, so pixels outside the window are the context render, bit for bit.
  float soft = 0.f;
  // Depth range of the ROI: view depth (mm along the camera's forward axis, from the eye for a
  // perspective camera, from the image plane for an orthographic one). depthFar <= depthNear:
  // no limit (the whole cone).
  float depthNear = 0.f, depthFar = 0.f;
  int band = 0;             // selected band (index into the TF's bands)
  LensMode mode = LensMode::Select;
  float boost = 1.f;        // opacity factor of the selected band inside (clamped to 1)
  float xray = 0.15f;       // opacity factor of the other bands in XRay mode

  LL_HD_INLINE bool hasDepth() const { return depthFar > depthNear; }
};

// Up to kMaxLenses lenses at once. Where windows overlap, the later lens wins (it is applied on
// top of the earlier ones). contextFade scales the context TF's opacity outside every ROI
// (1: the context unchanged; the paper's "semi-transparent out parts" are fade < 1).
struct LensSet {
  Lens lenses[kMaxLenses];
  int count = 0;
  float contextFade = 1.f;

  LL_HD_INLINE bool empty() const { return count <= 0; }
  // Host helper: appends (ignored when full). Returns false when full.
  bool add(const Lens& l) {
    if (count >= kMaxLenses) return false;
    lenses[count++] = l;
    return true;
  }
};

// Signed distance in pixels from the window's edge (negative inside).
LL_HD_INLINE float lensSignedDistance(const Lens& l, float px, float py) {
  float dx = px - l.cx, dy = py - l.cy;
  if (l.shape == LensShape::Circle) return sqrtf(dx * dx + dy * dy) - l.radius;
  // Rounded box (Inigo Quilez's exact SDF): q = |p| - (half - r); d = |max(q,0)| + min(max(q),0) - r.
  float hw = l.radius, hh = l.radius * (l.aspect > 0.f ? l.aspect : 1.f);
  float r = l.corner < 0.f ? 0.f : l.corner;
  float m = hw < hh ? hw : hh;
  if (r > m) r = m;
  float qx = fabsf(dx) - (hw - r), qy = fabsf(dy) - (hh - r);
  float ox = qx > 0.f ? qx : 0.f, oy = qy > 0.f ? qy : 0.f;
  float inner = qx > qy ? qx : qy;
  return sqrtf(ox * ox + oy * oy) + (inner < 0.f ? inner : 0.f) - r;
}

// Lens weight of the ray through pixel (px, py): 1 inside, 0 outside, a smoothstep across the
// soft border. Monotone: non-increasing in the distance from the centre along any ray from it.
LL_HD_INLINE float lensWeight(const Lens& l, float px, float py) {
  float d = lensSignedDistance(l, px, py);
  if (d >= 0.f) return 0.f;
  if (!(l.soft > 0.f) || d <= -l.soft) return 1.f;
  float t = -d / l.soft;  // (0, 1)
  return t * t * (3.f - 2.f * t);
}

}  // namespace ll
