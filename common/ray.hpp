// ray: a ray with its time (for motion blur) and the end of its valid interval.
// Robust origin offsetting lives with the shapes (no scene-scale epsilon anywhere).
#pragma once

#include "common/math.hpp"

namespace ris {

struct Ray {
  Vec3 origin{0.0f};
  Vec3 dir{0.0f, 0.0f, 1.0f};  // not necessarily unit length
  float tmax = kInfinity;      // hits are searched in (0, tmax)
  float time = 0.0f;           // in the shutter interval [0, 1]

  Vec3 at(float t) const { return origin + t * dir; }
};

}  // namespace ris
