// surface_radiance: what a surface hit shows before any light transport — the radiance it emits
// toward the ray, and the eye light of the distribution-ray-tracing chapters (a light at the eye:
// every visible point is lit head-on from the viewer's side).
#pragma once

#include <cmath>

#include "common/math.hpp"
#include "common/world.hpp"

namespace ris {

// Le of the hit toward the ray's origin: emitters emit on both sides (as in POV-Ray), except
// one-sided ones (ris.inc RectLight), which emit only on the side their geometric normal faces.
inline Rgb emitted_radiance(const SurfaceHit& h) {
  const Material& m = *h.material;
  const bool emits = m.is_emitter() && (!m.one_sided || h.front_face);
  return emits ? m.emission : Rgb(0.0f);
}

// Albedo x |cos theta| + Le: the eye light. dir is the ray's direction (unit).
inline Rgb eye_light_radiance(const SurfaceHit& h, const Vec3& dir) {
  return h.material->albedo * std::abs(glm::dot(h.ns, dir)) + emitted_radiance(h);
}

}  // namespace ris
