// camera_connection: joining a scene point to the camera, the measurement end of light tracing
// (ch12; bidirectional path tracing's t = 1 strategy is the same connection). A light path's
// vertex x is connected to a point on the lens; the film position of the camera ray through both
// says which pixel the contribution lands in (it is splatted there: Film::splat), and the camera's
// importance W_e says how much it counts (Veach 1997, 8.1; pbrt-v4 PerspectiveCamera::We/SampleWi).
#pragma once

#include <cmath>
#include <stdexcept>  // the exercise stub throws std::logic_error

#include "common/camera/camera.hpp"
#include "common/math.hpp"

namespace ris {

// The camera end of a connection from a scene point x.
struct CameraConnection {
  Vec2 film{0.0f};    // the film position whose camera ray passes through x
  Vec3 p_lens{0.0f};  // the point on the lens (the pinhole: the camera's location)
  Vec3 wi{0.0f};      // unit direction from x toward p_lens
  float dist = 0.0f;  // |p_lens - x|
  // W_e(p_lens, -wi) cos_cam / (dist^2 p_lens_area): what multiplies the radiance-side factors
  // (beta f |n_g . wi|) of the vertex. W_e is normalised over the whole film (the film average of
  // L is the measurement), so the splat goes to Film::splat_image(W H / light paths). It is also
  // the camera ray's density perspective_pdf_sa per unit solid angle over dist^2: times |n . wi|
  // at x, the density per unit area with which the camera would have found x (ch13's MIS).
  float weight = 0.0f;
};

// Connects x to the camera: a point on the lens from lens_u (uniform by area; ignored for a
// pinhole), the film position of the ray from that lens point through x, and the weight.
// False when x is behind the camera or outside the image, and for an orthographic camera (its
// importance is a delta in direction: no point connects to it).
//
// Importance (Veach 1997, 8.1; pbrt-v4 PerspectiveCamera::We): film positions uniform over the
// image and lens points uniform over the lens of area A_lens give rays whose density is
// 1 / (A_lens A_1 cos^3 theta) per (lens area x solid angle), A_1 = A / d^2 the image's area at
// unit distance and theta the ray's angle to n. W_e = that density / cos theta, so that the
// measurement integral of W_e L cos dw dA_lens is the film average of L:
//     W_e = d^2 / (A A_lens cos^4 theta)       (a pinhole: A_lens -> 1 and the lens point is
//     fixed).
// The lens point is sampled with density 1 / A_lens, and the solid angle at the lens converts to
// area at x with |n_g . wi| / dist^2 (that factor is the vertex's), so both cameras give
//     weight = W_e cos theta / (dist^2 (1 / A_lens)) = d^2 / (A cos^3 theta dist^2).
inline bool connect_to_camera(const CameraDesc& cam, int width, int height, const Vec3& x,
                              Vec2 lens_u, CameraConnection* c) {
  if (cam.projection != CameraDesc::Projection::Perspective) return false;
  const bool lens = cam.has_lens();
  c->p_lens = lens ? lens_point(cam, lens_u) : cam.location;
  const bool on_film =
      lens ? project_to_film_through_lens(cam, width, height, c->p_lens, x, &c->film)
           : project_to_film(cam, width, height, x, &c->film);
  if (!on_film) return false;
  const Vec3 to_lens = c->p_lens - x;
  const float dist2 = glm::dot(to_lens, to_lens);
  if (!(dist2 > 0.0f)) return false;
  c->dist = std::sqrt(dist2);
  c->wi = to_lens / c->dist;
  const FilmPlane plane = film_plane(cam);
  const float cos_cam = -glm::dot(c->wi, plane.n);
  if (!(cos_cam > 0.0f)) return false;
  // BEGIN EXERCISE ch12/camera_importance
  const float cos3 = cos_cam * cos_cam * cos_cam;
  c->weight = plane.distance * plane.distance / (plane.area * cos3 * dist2);
  // END EXERCISE
  return std::isfinite(c->weight) && c->weight > 0.0f;
}

}  // namespace ris
