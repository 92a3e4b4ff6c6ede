// Tests for common/camera: POV-Ray's ray generation (docs/povray-semantics.md § 5), the thin lens
// and its circle of confusion (docs/analytic-oracles.md § A.7, § E), the inverse maps, and pinhole
// importance; what a chapter's camera simulates (CameraEffects).
#include "common/camera/camera.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/rng.hpp"
#include "common/sampler.hpp"
#include "common/sampling.hpp"
#include "common/scene/loader.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace ris;

namespace {

constexpr int kW = 64;
constexpr int kH = 48;

// A camera with a non-trivial orientation: looking down and to the side, tilted sky.
CameraDesc tilted_camera() {
  return make_look_at_camera(Vec3(1, 2, -5), Vec3(-0.5f, 0.3f, 1), Vec3(0.2f, 1, 0.1f), 50.0f,
                             static_cast<float>(kW) / kH);
}

float max_abs_diff(const Vec3& a, const Vec3& b) {
  Vec3 d = glm::abs(a - b);
  return std::max(d.x, std::max(d.y, d.z));
}

// The distance from point p to the line through the ray.
float distance_to_ray(const Ray& ray, const Vec3& p) {
  Vec3 d = glm::normalize(ray.dir);
  Vec3 q = p - ray.origin;
  return glm::length(q - glm::dot(q, d) * d);
}

Vec2 uniform2(Pcg32& rng) { return Vec2(rng.next_float(), rng.next_float()); }

}  // namespace

TEST_CASE("the centre pixel ray is the camera direction", "[unit][ch01]") {
  CameraDesc cam = tilted_camera();
  Ray ray = generate_ray(cam, kW, kH, Vec2(kW / 2.0f, kH / 2.0f), Vec2(0.5f), 0.25f);
  CHECK(max_abs_diff(ray.dir, glm::normalize(cam.direction)) < 1e-6f);
  CHECK(max_abs_diff(ray.origin, cam.location) == 0.0f);
  CHECK(ray.time == 0.25f);
  CHECK(std::abs(glm::length(ray.dir) - 1.0f) < 1e-6f);
}

TEST_CASE("the image corners are D plus or minus R/2 and U/2", "[unit][ch01]") {
  CameraDesc cam = tilted_camera();
  // Row 0 is the top (+U), column 0 the left (-R); film positions are continuous pixel coordinates.
  struct Corner {
    Vec2 film;
    float r, u;
  } corners[] = {{Vec2(0, 0), -0.5f, 0.5f},
                 {Vec2(kW, 0), 0.5f, 0.5f},
                 {Vec2(0, kH), -0.5f, -0.5f},
                 {Vec2(kW, kH), 0.5f, -0.5f}};
  for (const Corner& c : corners) {
    Ray ray = generate_ray(cam, kW, kH, c.film, Vec2(0.0f), 0.0f);
    Vec3 expected = glm::normalize(cam.direction + c.r * cam.right + c.u * cam.up);
    CHECK(max_abs_diff(ray.dir, expected) < 1e-6f);
  }
}

TEST_CASE("the look_at basis has POV-Ray's handedness right = cross of sky and forward", "[unit][ch01]") {
  // POV-Ray's default view: +z forward, sky +y: right = cross(y, z) = +x, so a point at +x is right
  // of the centre and a point at +y above it (smaller row).
  CameraDesc cam = make_look_at_camera(Vec3(0), Vec3(0, 0, 1), Vec3(0, 1, 0), 40.0f, 4.0f / 3.0f);
  CHECK(max_abs_diff(glm::normalize(cam.right), Vec3(1, 0, 0)) < 1e-6f);
  CHECK(max_abs_diff(cam.up, Vec3(0, 1, 0)) < 1e-6f);
  Vec2 film;
  REQUIRE(project_to_film(cam, kW, kH, Vec3(1, 0.5f, 5), &film));
  CHECK(film.x > kW / 2.0f);
  CHECK(film.y < kH / 2.0f);
  // Looking along +x: right = cross(y, x) = -z (a right-handed gluLookAt would give +z).
  CameraDesc side = make_look_at_camera(Vec3(0), Vec3(1, 0, 0), Vec3(0, 1, 0), 40.0f, 4.0f / 3.0f);
  CHECK(max_abs_diff(glm::normalize(side.right), Vec3(0, 0, -1)) < 1e-6f);
  REQUIRE(project_to_film(side, kW, kH, Vec3(5, 0, -1), &film));
  CHECK(film.x > kW / 2.0f);
}

TEST_CASE("angle is the full horizontal field of view", "[unit][ch01]") {
  const float angle = 65.0f;
  CameraDesc cam = make_look_at_camera(Vec3(0, 1, 0), Vec3(3, 1, 4), Vec3(0, 1, 0), angle, 1.5f);
  Ray left = generate_ray(cam, kW, kH, Vec2(0, kH / 2.0f), Vec2(0.0f), 0.0f);
  Ray right = generate_ray(cam, kW, kH, Vec2(kW, kH / 2.0f), Vec2(0.0f), 0.0f);
  CHECK(angle_between(left.dir, right.dir) == Approx(angle * kPi / 180.0f).epsilon(1e-5));
  // Square pixels: |R| / W == |U| / H.
  CHECK(glm::length(cam.right) / kW == Approx(glm::length(cam.up) * 1.5f / kW).epsilon(1e-6));
}

TEST_CASE("orthographic rays are parallel and their origins span R and U", "[unit][ch01]") {
  CameraDesc cam = make_orthographic_camera(Vec3(0.5f), Vec3(0, -1, 0), Vec3(1, 0, 0), Vec3(0, 0, 1));
  cam.aperture = 0.8f;  // ignored: an orthographic camera has no lens
  CHECK_FALSE(cam.has_lens());
  Ray a = generate_ray(cam, kW, kH, Vec2(0, 0), Vec2(0.1f, 0.9f), 0.0f);
  Ray b = generate_ray(cam, kW, kH, Vec2(kW, kH), Vec2(0.7f, 0.2f), 0.0f);
  CHECK(max_abs_diff(a.dir, Vec3(0, -1, 0)) == 0.0f);
  CHECK(max_abs_diff(b.dir, Vec3(0, -1, 0)) == 0.0f);
  CHECK(max_abs_diff(a.origin, Vec3(0, 0.5f, 1)) < 1e-6f);
  CHECK(max_abs_diff(b.origin, Vec3(1, 0.5f, 0)) < 1e-6f);
}

TEST_CASE("without an aperture no lens sample is used", "[unit][ch05]") {
  CameraDesc cam = tilted_camera();
  REQUIRE_FALSE(cam.has_lens());
  Ray a = generate_ray(cam, kW, kH, Vec2(10.3f, 7.9f), Vec2(0.0f, 0.0f), 0.0f);
  Ray b = generate_ray(cam, kW, kH, Vec2(10.3f, 7.9f), Vec2(0.99f, 0.37f), 0.0f);
  CHECK(a.origin == b.origin);
  CHECK(a.dir == b.dir);
  CHECK(lens_point(cam, Vec2(0.9f, 0.1f)) == cam.location);
}

TEST_CASE("project_to_film inverts generate_ray", "[unit][ch12]") {
  CameraDesc persp = tilted_camera();
  CameraDesc ortho = persp;
  ortho.projection = CameraDesc::Projection::Orthographic;
  Pcg32 rng(7, 1);
  for (const CameraDesc& cam : {persp, ortho}) {
    for (int i = 0; i < 1000; ++i) {
      Vec2 film(rng.next_float() * kW, rng.next_float() * kH);
      Ray ray = generate_ray(cam, kW, kH, film, Vec2(0.0f), 0.0f);
      Vec3 p = ray.at(0.5f + 20.0f * rng.next_float());
      Vec2 back;
      REQUIRE(project_to_film(cam, kW, kH, p, &back));
      CHECK(glm::length(back - film) < 2e-3f);
    }
  }
  // Behind the camera and outside the image there is no film position.
  Vec2 film;
  CHECK_FALSE(project_to_film(persp, kW, kH, persp.location - persp.direction, &film));
  CHECK_FALSE(project_to_film(persp, kW, kH, persp.location + persp.direction + persp.right, &film));
}

TEST_CASE("thin-lens rays through any lens point meet on the focal plane", "[unit][ch05]") {
  CameraDesc cam = tilted_camera();
  cam.aperture = 0.8f;
  cam.focal_distance = 7.0f;
  REQUIRE(cam.has_lens());
  Vec3 axis = glm::normalize(cam.direction);
  Pcg32 rng(3, 5);
  for (int i = 0; i < 200; ++i) {
    Vec2 film(rng.next_float() * kW, rng.next_float() * kH);
    Ray pinhole = generate_ray(cam, kW, kH, film, Vec2(0.5f), 0.0f);
    Vec3 p_focus = cam.location + pinhole.dir * (cam.focal_distance / glm::dot(pinhole.dir, axis));
    for (int j = 0; j < 8; ++j) {
      Ray ray = generate_ray(cam, kW, kH, film, uniform2(rng), 0.0f);
      // The lens lies in the plane through `location` perpendicular to D, within radius aperture/4.
      CHECK(std::abs(glm::dot(ray.origin - cam.location, axis)) < 1e-5f);
      CHECK(glm::length(ray.origin - cam.location) <= cam.lens_radius() * (1 + 1e-6f));
      CHECK(distance_to_ray(ray, p_focus) < 1e-5f * cam.focal_distance);
      // And the inverse through that lens point returns the film position.
      Vec2 back;
      REQUIRE(project_to_film_through_lens(cam, kW, kH, ray.origin, ray.at(3.0f), &back));
      CHECK(glm::length(back - film) < 2e-3f);
    }
  }
}

// docs/analytic-oracles.md § A.7 and § E: lens radius r = 0.1, focal distance f_d = 5, a point at
// depth z = 10, vertical field of view 40 degrees, H = 512: the point images to a uniform disk of
// radius r |z - f_d| / (z f_d) (H/2) / tan(20 deg) = 7.0335 px.
TEST_CASE("the circle of confusion of a defocused point has the thin-lens radius", "[analytic][ch05]") {
  const int size = 512;
  CameraDesc cam;
  cam.location = Vec3(0);
  cam.direction = Vec3(0, 0, 0.5f / std::tan(20.0f * kPi / 180.0f));  // |U| = 1: fov_y = 40 deg
  cam.right = Vec3(1, 0, 0);
  cam.up = Vec3(0, 1, 0);
  cam.aperture = 0.4f;  // radius aperture/4 = 0.1
  cam.focal_distance = 5.0f;
  const double expected_px = 0.1 * 5.0 / (10.0 * 5.0) * (size / 2.0) / std::tan(20.0 * kPiD / 180.0);
  REQUIRE(expected_px == Approx(7.03).margin(0.005));
  const Vec3 point(0, 0, 10);
  const Vec2 centre(size / 2.0f, size / 2.0f);

  // The rim of the lens (u on the square's boundary) images onto the rim of the disk.
  for (int i = 0; i < 64; ++i) {
    float t = (i + 0.5f) / 64.0f;
    for (Vec2 u : {Vec2(t, 0.0f), Vec2(t, kOneMinusEpsilon), Vec2(0.0f, t), Vec2(kOneMinusEpsilon, t)}) {
      Vec2 film;
      REQUIRE(project_to_film_through_lens(cam, size, size, lens_point(cam, u), point, &film));
      CHECK(glm::length(film - centre) == Approx(expected_px).epsilon(1e-4));
    }
  }
  // Random lens points: the image is a uniform disk, so (rho / R)^2 is uniform on [0, 1]:
  // mean 1/2, variance 1/12. A z-test on the mean with the sample's own standard error.
  Pcg32 rng(11, 2);
  const int n = 20000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    Vec2 film;
    REQUIRE(project_to_film_through_lens(cam, size, size, lens_point(cam, uniform2(rng)), point, &film));
    double q = sqr(glm::length(film - centre) / expected_px);
    REQUIRE(q <= 1.0 + 1e-4);
    sum += q;
    sum2 += q * q;
  }
  double mean = sum / n;
  double stderr_mean = std::sqrt((sum2 / n - mean * mean) / (n - 1));
  INFO("mean (rho/R)^2 = " << mean << " +- " << stderr_mean);
  CHECK(std::abs(mean - 0.5) < 5.0 * stderr_mean);
  CHECK(stderr_mean == Approx(std::sqrt(1.0 / 12.0 / n)).epsilon(0.05));

  // On the focal plane the point is sharp: every lens point gives the same film position.
  Vec2 sharp0;
  REQUIRE(project_to_film_through_lens(cam, size, size, lens_point(cam, Vec2(0.5f)), Vec3(0.3f, -0.2f, 5), &sharp0));
  for (int i = 0; i < 100; ++i) {
    Vec2 film;
    REQUIRE(project_to_film_through_lens(cam, size, size, lens_point(cam, uniform2(rng)), Vec3(0.3f, -0.2f, 5), &film));
    CHECK(glm::length(film - sharp0) < 1e-3f);
  }
}

// The pinhole pdf integrates to the right solid angle: with film positions uniform over the image,
// E[1 / pdf_sa] is the solid angle of the image rectangle, 4 asin(a b / sqrt((a^2+d^2)(b^2+d^2)))
// for half-sides a, b at distance d. And We cos = pdf_sa.
TEST_CASE("pinhole importance is normalised over the film", "[analytic][ch12]") {
  CameraDesc cam = make_look_at_camera(Vec3(1, 0, 2), Vec3(4, 1, -1), Vec3(0, 1, 0), 70.0f, 1.5f);
  const double a = glm::length(cam.right) / 2.0, b = glm::length(cam.up) / 2.0;
  const double d = glm::length(cam.direction);
  const double solid_angle = 4.0 * std::asin(a * b / std::sqrt((a * a + d * d) * (b * b + d * d)));
  Pcg32 rng(5, 9);
  const int n = 50000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    Vec2 film(rng.next_float() * kW, rng.next_float() * kH);
    Ray ray = generate_ray(cam, kW, kH, film, Vec2(0.0f), 0.0f);
    float pdf = pinhole_pdf_sa(cam, kW, kH, ray.dir);
    REQUIRE(pdf > 0.0f);
    float cos_theta = glm::dot(ray.dir, glm::normalize(cam.direction));
    CHECK(pinhole_importance(cam, kW, kH, ray.dir) * cos_theta == Approx(pdf).epsilon(1e-5));
    sum += 1.0 / pdf;
    sum2 += 1.0 / (double(pdf) * pdf);
  }
  double mean = sum / n;
  double stderr_mean = std::sqrt((sum2 / n - mean * mean) / (n - 1));
  INFO("solid angle " << solid_angle << ", estimate " << mean << " +- " << stderr_mean);
  CHECK(std::abs(mean - solid_angle) < 5.0 * stderr_mean);
  // Outside the image and behind the camera the importance is zero.
  CHECK(pinhole_importance(cam, kW, kH, -cam.direction) == 0.0f);
  CHECK(pinhole_importance(cam, kW, kH, cam.direction + cam.right) == 0.0f);
}

TEST_CASE("a degenerate look_at camera is an error", "[unit][ch01]") {
  CHECK_THROWS_AS(make_look_at_camera(Vec3(0), Vec3(0, 5, 0), Vec3(0, 1, 0), 40.0f, 1.0f),
                  std::invalid_argument);
  CHECK_THROWS_AS(make_look_at_camera(Vec3(1), Vec3(1), Vec3(0, 1, 0), 40.0f, 1.0f), std::invalid_argument);
  CHECK_THROWS_AS(make_look_at_camera(Vec3(0), Vec3(0, 0, 1), Vec3(0, 1, 0), 180.0f, 1.0f),
                  std::invalid_argument);
}

TEST_CASE("chapter N samples the lens from chapter 05 on and the shutter from 06 on and names the rest",
          "[unit]") {
  // A camera with an aperture that pans over the shutter: every chapter's camera sample draws a
  // lens point only from chapter 05 on, a time only from chapter 06 on, and names each effect it
  // leaves out; before chapter 05 the ray is the pinhole ray of the camera at clock 0, bit for bit.
  const Scene scene = load_scene_from_string(
      "camera { location <0, 0, -5> look_at <0, 0, 0> aperture 0.4 focal_point <0, 0, 0> "
      "translate x*clock }\nsphere { <0, 0, 0>, 1 texture { pigment { rgb 1 } } }\n",
      "lens_and_pan.pov");
  REQUIRE(scene.camera.has_lens());
  REQUIRE(scene.effects.motion_blur);
  CHECK(scene.camera_at_time(0.0f).location == scene.camera.location);  // the camera at clock 0
  CHECK(scene.camera_at_time(1.0f).location.x == Approx(scene.camera.location.x + 1.0f));
  for (int chapter = 1; chapter <= 13; ++chapter) {
    INFO("chapter " << chapter);
    std::vector<std::string> left_out;
    const CameraRays rays =
        camera_rays(scene, kW, kH, CameraEffects::of_chapter(chapter), &left_out);
    Sampler sampler(SamplerKind::Random, 1, 3);
    sampler.start_pixel_sample(5, 7, 0);
    const Vec2 film(10.25f, 30.5f);
    const Ray ray = rays.ray(film, sampler);
    CHECK(sampler.dimensions_used(SampleUse::Lens) == (chapter >= 5 ? 1 : 0));
    CHECK(sampler.dimensions_used(SampleUse::Time) == (chapter >= 6 ? 1 : 0));
    CHECK(left_out.size() == size_t(chapter < 5) + size_t(chapter < 6));
    if (chapter < 5) {
      CHECK(left_out[0].find("aperture") != std::string::npos);
      const Ray pinhole = camera_ray(scene.camera, kW, kH, film);
      CHECK((ray.origin == pinhole.origin && ray.dir == pinhole.dir && ray.time == 0.0f));
    }
    if (chapter < 6) CHECK(left_out.back().find("shutter time 0") != std::string::npos);
  }
}
