// camera: POV-Ray's camera, exactly as POV-Ray 3.7 builds it (docs/povray-semantics.md § 5),
// with the thin lens and the shutter. The scene parser fills a CameraDesc; this module turns film
// positions (and lens and time samples, only when the scene needs them) into rays, and maps world
// points back onto the film for light tracing.
//
// Film coordinates: a W x H image, continuous pixel position (u, v) with u to the right, v down,
// pixel (i, j) covering [i, i+1) x [j, j+1) (row 0 at the top; pixel centres at +0.5).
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

// A camera built in code the way POV-Ray builds `camera { location L look_at A sky S angle a
// right x*aspect up y }` (§ 5, step 3): D = normalize(A - L), R = normalize(cross(sky, D)) * aspect
// (POV-Ray's handedness: right = cross(sky, forward), not forward x up), U = cross(D, R) / |R|,
// and |D| = aspect / (2 tan(a/2)), so that `angle` is the full horizontal field of view.
CameraDesc make_look_at_camera(const Vec3& location, const Vec3& look_at, const Vec3& sky,
                               float angle_deg, float aspect);

// An orthographic camera built in code: parallel rays along `direction`, starting on the rectangle
// location + [-1/2, 1/2] right + [-1/2, 1/2] up (e.g. one that exactly covers a receiver, for the
// form-factor tests of docs/analytic-oracles.md § A.4).
CameraDesc make_orthographic_camera(const Vec3& location, const Vec3& direction, const Vec3& right,
                                    const Vec3& up);

// The film offset F = (u/W - 0.5) R + (0.5 - v/H) U of continuous pixel position (u, v) (§ 5):
// chapter 01's exercise camera_ray, part 1 (camera_ray.cpp).
Vec3 film_offset(const CameraDesc& cam, int width, int height, Vec2 film_pos);

// The pinhole or orthographic ray through film position (u, v), POV-Ray's (§ 5): a pinhole ray
// leaves `location` in direction D + F, an orthographic ray leaves location + F in direction D.
// Unit direction, infinite tmax, time 0; a lens is ignored. Chapter 01's exercise camera_ray, part 2
// (camera_ray.cpp).
Ray camera_ray(const CameraDesc& cam, int width, int height, Vec2 film_pos);

// The pinhole ray's direction through film position (u, v): D + F; for an orthographic camera the
// rays are parallel to D (and start at location + F). Not normalised.
Vec3 film_direction(const CameraDesc& cam, int width, int height, Vec2 film_pos);

// The world position of lens sample lens_u in [0,1)^2: location + r (a X + b Y), where (a, b) is the
// concentric-disk warp of lens_u (Shirley and Chiu 1997), r = aperture/4 and X = normalize(up x
// direction), Y = normalize(direction x X) as in POV-Ray's JitterCameraRay. Without a lens it is
// `location` and lens_u is ignored (thin_lens.cpp).
Vec3 lens_point(const CameraDesc& cam, Vec2 lens_u);

// The thin-lens ray through film position film_pos from lens sample lens_u (pbrt-v4 cameras.cpp,
// "Modify ray for depth of field"): the pinhole ray meets the plane perpendicular to D at distance
// focal_distance in a point p_focus; the ray runs from the lens point to p_focus, so every point of
// that plane is sharp. Unit direction, time 0. Without a lens: camera_ray (lens_u ignored).
// Chapter 05's exercise thin_lens_ray (thin_lens.cpp).
Ray thin_lens_ray(const CameraDesc& cam, int width, int height, Vec2 film_pos, Vec2 lens_u);

// The camera ray for film position film_pos (continuous pixel coordinates), lens sample lens_u
// (ignored, and no lens sample needed, when !cam.has_lens()) and shutter time `time` in [0, 1]
// (stored in the ray; a moving camera is evaluated at that time by the scene, which passes the
// CameraDesc of that instant): thin_lens_ray with a lens, else camera_ray.
// The returned direction has unit length; tmax is infinite.
Ray generate_ray(const CameraDesc& cam, int width, int height, Vec2 film_pos, Vec2 lens_u, float time);

// The inverse of generate_ray through the lens centre (the pinhole; for a thin lens the film point
// every lens point shares for points on the focal plane): the film position whose pinhole (or
// orthographic) ray passes through world_point. False if the point is behind the camera, on its
// plane, or outside the image [0, W) x [0, H).
bool project_to_film(const CameraDesc& cam, int width, int height, const Vec3& world_point,
                     Vec2* film_pos);

// The inverse of generate_ray for a given lens point (from lens_point): the film position whose
// thin-lens ray from lens_pos passes through world_point. The ray from lens_pos to world_point
// meets the focal plane at p_focus, and the film position is the pinhole projection of p_focus.
// Without a lens it is project_to_film.
bool project_to_film_through_lens(const CameraDesc& cam, int width, int height,
                                  const Vec3& lens_pos, const Vec3& world_point, Vec2* film_pos);

// The film plane of a perspective camera: unit normal n (along D), distance d = D . n from the
// pinhole, area A = |R x U| of the image rectangle at that distance (POV-Ray's vectors, above).
struct FilmPlane {
  Vec3 n{0.0f, 0.0f, 1.0f};
  float distance = 1.0f;
  float area = 1.0f;
};
FilmPlane film_plane(const CameraDesc& cam);

// The solid-angle density of a perspective camera ray's unit direction when the film position is
// uniform over the whole film: d^2 / (A cos^3 theta), theta the angle to the film normal (0 behind
// the film plane; no test of the image's bounds). The same for a pinhole and, from its lens point,
// for a thin lens: the ray through the focal plane's point p_focus, uniform over that plane's image
// rectangle of area A (f / d)^2 at distance f / cos theta, has density (f / cos)^2 / (A (f/d)^2
// cos) = d^2 / (A cos^3).
float perspective_pdf_sa(const FilmPlane& plane, const Vec3& unit_dir);

// Camera importance of a perspective pinhole camera (pbrt-v4 PerspectiveCamera::We, Veach 1997,
// 8.1): the measurement I = integral of We(w) L(w) cos(theta) dw over directions w leaving
// `location`, with We(w) = d^2 / (A cos^4 theta) inside the image and 0 outside, where A = |R x U|
// is the film's area on the image plane at distance d = |D . n| (n = unit normal of the film,
// cos theta = w . n). This We is normalised over the whole film: I is the film average of L. The
// box-filtered pixel (i, j) has importance W H We(w) where w falls in that pixel, 0 elsewhere.
// Returns 0 for an orthographic camera or a lens (use the thin-lens formulas there).
float pinhole_importance(const CameraDesc& cam, int width, int height, const Vec3& dir);

// The solid-angle pdf of generate_ray's direction when film_pos is uniform over the whole film:
// pdf_sa(w) = d^2 / (A cos^3 theta), i.e. We(w) cos(theta) (same notation as above). 0 outside.
float pinhole_pdf_sa(const CameraDesc& cam, int width, int height, const Vec3& dir);

}  // namespace ris
