// camera: POV-Ray's camera, exactly as POV-Ray 3.7 builds it (references/povray-semantics.md § 5),
// with the thin lens and the shutter. The scene parser fills a CameraDesc; this module turns film
// positions (and lens and time samples, only when the scene needs them) into rays.
#pragma once

#include "common/math.hpp"
#include "common/ray.hpp"

namespace ris {

struct CameraDesc {
  enum class Projection { Perspective, Orthographic };
  Projection projection = Projection::Perspective;
  // The final POV-Ray vectors in world space, after `angle`, `look_at` and the camera's transforms:
  // a ray through continuous pixel position (u, v) of a W x H image (row 0 at the top, pixel
  // centres at +0.5) has direction D + (u/W - 0.5) R + (0.5 - v/H) U from `location` (perspective).
  Vec3 location{0.0f, 0.0f, 0.0f};
  Vec3 direction{0.0f, 0.0f, 1.0f};
  Vec3 right{1.33f, 0.0f, 0.0f};
  Vec3 up{0.0f, 1.0f, 0.0f};
  float aperture = 0.0f;        // POV-Ray's aperture; the thin lens radius is aperture / 4 (measured)
  float focal_distance = 1.0f;  // |focal_point - location|, or |direction| when focal_point is omitted
  int blur_samples = 0;         // POV-Ray's blur_samples (ours samples the lens when aperture > 0)

  bool has_lens() const { return aperture > 0.0f && projection == Projection::Perspective; }
  float lens_radius() const { return aperture * 0.25f; }
};

}  // namespace ris
