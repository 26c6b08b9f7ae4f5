#pragma once
// Leap interaction space -> normalized screen coordinates for the lens.
//
// A tip p (mm, leap frame) is normalized in a box (the service's interactionBox when the frame
// has one, else `fixedBox`): n = (p - center) / size + 0.5, clamped to [0,1]^3. Then
//   screen x = n.x               (right is right)
//   screen y = 1 - n.y           (up is up; screen y grows downwards like image rows)
//   radius   = minRadius + (maxRadius - minRadius) * (1 - n.z)
// so pushing the finger towards the screen (smaller z) widens the lens. Radius is a fraction of
// the image's shorter side, so one mapping serves every image size.
#include "gesture/hand_frame.hpp"

namespace ll::gesture {

struct ScreenMapping {
  bool useInteractionBox = true;
  InteractionBox fixedBox{{0, 200, 0}, {235, 235, 148}};  // the 2.x service's usual box
  double minRadius = 0.05, maxRadius = 0.30;

  struct Result {
    double x, y, radius;
  };
  Result map(Vec3 tip, const HandFrame* frame) const {
    const InteractionBox& b = (useInteractionBox && frame && frame->hasInteractionBox) ? frame->interactionBox : fixedBox;
    Vec3 n;
    for (int k = 0; k < 3; ++k) {
      double v = (tip[k] - b.center[k]) / b.size[k] + 0.5;
      n[k] = v < 0 ? 0 : (v > 1 ? 1 : v);
    }
    return {n.x, 1 - n.y, minRadius + (maxRadius - minRadius) * (1 - n.z)};
  }
};

}  // namespace ll::gesture
