// POV-Ray cross-checks (label povray): every scene in scenes/ renders in POV-Ray 3.7 without an
// error or warning; the ris.inc lights, as POV-Ray renders them, agree with their closed forms
// (docs/analytic-oracles.md § A.0, A.2, A.3); and common/camera puts a world point on the pixel
// where POV-Ray draws it. Test scenes are written into the test output directory and include
// ris.inc from the repository with +L<repo>/scenes.
#include "common/camera/camera.hpp"
#include "tests/support/povray.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>

using namespace ris;
using namespace ris::testing;

namespace {

// The course's scenes; a test below checks that this list is exactly scenes/*.pov.
const char* const kScenes[] = {"cornell_box", "veach_mis", "orthogonal_plates", "soft_shadow",
                               "glossy",      "dof",       "motion_blur",       "furnace",
                               "ize_corner",  "smallpt",   "glass",             "smallvcm_mirror",
                               "smallvcm_sun", "door",  "sensor_patch"};

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

// Renders `scene` at w x h, requires a clean run, and returns the image.
ExrImage render_clean(const std::string& scene, const std::string& name, int w, int h,
                      const std::string& extra) {
  std::string exr = std::string(RIS_TEST_OUTPUT_DIR) + "/" + name + ".exr";
  PovrayRun run = run_povray(scene, exr, w, h, extra);
  INFO(run.log);
  REQUIRE(run.exit_code == 0);
  CHECK(join(run.problems()) == "");
  ExrImage image = read_exr(exr);
  REQUIRE(image.width == w);
  REQUIRE(image.height == h);
  return image;
}

void check_scene_renders(const std::string& name) {
  ExrImage image = render_clean(scenes_dir() + "/" + name + ".pov", "scene_" + name, 32, 24, "-A");
  int nonfinite = 0;
  double sum = 0.0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      Rgb p = image.pixel(x, y);
      if (!is_finite(p)) ++nonfinite;
      else sum += p.r + p.g + p.b;
    }
  CHECK(nonfinite == 0);
  CHECK(sum > 0.0);  // something is lit or emits in every scene
}

// The header every test scene starts with (docs/povray-semantics.md § 0).
const char* const kPrelude =
    "#version 3.7;\n"
    "global_settings { assumed_gamma 1.0 }\n"
    "#include \"ris.inc\"\n";

// An orthographic camera at height 0.5 looking straight down (-y) at the floor square
// [-1, 1] x [-1, 1]: image right = +x, image up = +z (sky z; the written direction -y keeps POV-Ray's
// handedness test cross(up, direction) . right positive). Lights above y = 0.5 are not in view.
const char* const kFloorCamera =
    "camera { orthographic location <0, 0.5, 0> direction -y look_at <0, 0, 0> sky z right x*2 up z*2 }\n";

// The floor point seen through pixel (i, j)'s centre, from common/camera's orthographic rays for the
// same camera: the light tests then also pin our orthographic camera to POV-Ray's.
Vec3 floor_point(int i, int j, int n) {
  CameraDesc cam = make_orthographic_camera(Vec3(0, 0.5f, 0), Vec3(0, -1, 0), Vec3(2, 0, 0), Vec3(0, 0, 2));
  Ray ray = generate_ray(cam, n, n, Vec2(i + 0.5f, j + 0.5f), Vec2(0.0f), 0.0f);
  return ray.at(-ray.origin.y / ray.dir.y);
}

// Renders the floor scene (no antialiasing: one ray through each pixel centre) and compares every
// pixel, per channel, with the closed-form radiance `expected(x)`; returns the worst relative error.
double max_floor_error(const std::string& name, const std::string& lights, float albedo,
                       const std::function<Rgb(const Vec3&)>& expected) {
  std::ostringstream scene;
  scene << kPrelude << kFloorCamera << lights << "\nplane { y, 0 texture { pigment { rgb " << albedo
        << " } finish { ambient 0 diffuse 1 } } }\n";
  std::string path = write_test_file(name + ".pov", scene.str());
  const int n = 32;
  ExrImage image = render_clean(path, name, n, n, "-A");
  double worst = 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      Rgb want = expected(floor_point(i, j, n));
      Rgb got = image.pixel(i, j);
      for (int c = 0; c < 3; ++c) {
        REQUIRE(want[c] > 0.0f);
        worst = std::max(worst, std::abs(double(got[c]) / want[c] - 1.0));
      }
    }
  return worst;
}

// Lambert's formula (docs/analytic-oracles.md § A.3): the irradiance at x (unit normal n) from a
// uniform Lambertian polygon of radiance 1 lying wholly above x's horizon: (1/2) |sum_i Theta_i n .
// G_i|.
double lambert_polygon_irradiance(const std::vector<DVec3>& poly, const DVec3& x, const DVec3& n) {
  double sum = 0.0;
  for (size_t i = 0; i < poly.size(); ++i) {
    DVec3 a = glm::normalize(poly[i] - x), b = glm::normalize(poly[(i + 1) % poly.size()] - x);
    double theta = 2.0 * std::asin(std::min(1.0, glm::length(b - a) / 2.0));
    sum += theta * glm::dot(n, glm::normalize(glm::cross(a, b)));
  }
  return 0.5 * std::abs(sum);
}

// A RectLight's corners from ris.inc's parameters.
std::vector<DVec3> rect_corners(const DVec3& c, const DVec3& e1, const DVec3& e2) {
  return {c - e1 / 2.0 - e2 / 2.0, c + e1 / 2.0 - e2 / 2.0, c + e1 / 2.0 + e2 / 2.0, c - e1 / 2.0 + e2 / 2.0};
}

}  // namespace

TEST_CASE("scenes/ holds exactly the scenes rendered below", "[povray]") {
  std::set<std::string> found, listed(std::begin(kScenes), std::end(kScenes));
  for (const auto& entry : std::filesystem::directory_iterator(scenes_dir()))
    if (entry.path().extension() == ".pov") found.insert(entry.path().stem().string());
  CHECK(found == listed);
}

TEST_CASE("cornell_box renders in POV-Ray", "[povray]") { check_scene_renders("cornell_box"); }
TEST_CASE("veach_mis renders in POV-Ray", "[povray]") { check_scene_renders("veach_mis"); }
TEST_CASE("orthogonal_plates renders in POV-Ray", "[povray]") { check_scene_renders("orthogonal_plates"); }
TEST_CASE("soft_shadow renders in POV-Ray", "[povray]") { check_scene_renders("soft_shadow"); }
TEST_CASE("glossy renders in POV-Ray", "[povray]") { check_scene_renders("glossy"); }
TEST_CASE("dof renders in POV-Ray", "[povray]") { check_scene_renders("dof"); }
TEST_CASE("motion_blur renders in POV-Ray", "[povray]") { check_scene_renders("motion_blur"); }
TEST_CASE("furnace renders in POV-Ray", "[povray]") { check_scene_renders("furnace"); }
TEST_CASE("ize_corner renders in POV-Ray", "[povray]") { check_scene_renders("ize_corner"); }
TEST_CASE("smallpt renders in POV-Ray", "[povray]") { check_scene_renders("smallpt"); }
TEST_CASE("glass renders in POV-Ray", "[povray]") { check_scene_renders("glass"); }
TEST_CASE("smallvcm_mirror renders in POV-Ray", "[povray]") { check_scene_renders("smallvcm_mirror"); }
TEST_CASE("smallvcm_sun renders in POV-Ray", "[povray]") { check_scene_renders("smallvcm_sun"); }
TEST_CASE("door renders in POV-Ray", "[povray]") { check_scene_renders("door"); }
TEST_CASE("sensor_patch renders in POV-Ray", "[povray]") { check_scene_renders("sensor_patch"); }

// rho E / pi with E from Lambert's formula, for a parallel and a tilted emitter. POV-Ray's error
// here is the jittered 16 x 16 lightlet quadrature of each tile (docs/povray-semantics.md § 3.1).
TEST_CASE("RectLight in POV-Ray gives Lambert's polygon irradiance", "[povray]") {
  const Rgb le(2.0f, 1.0f, 0.5f);
  const float albedo = 0.5f;
  SECTION("parallel unit square at height 1") {
    auto poly = rect_corners(DVec3(0, 1, 0), DVec3(1, 0, 0), DVec3(0, 0, 1));
    double worst = max_floor_error("rect_parallel", "RectLight(<0, 1, 0>, x, z, <2, 1, 0.5>)", albedo,
                                   [&](const Vec3& p) {
                                     double e = lambert_polygon_irradiance(poly, DVec3(p), DVec3(0, 1, 0));
                                     return Rgb(albedo * e / kPiD) * le;
                                   });
    INFO("worst relative error " << worst);
    CHECK(worst < 0.01);
  }
  SECTION("1.2 x 0.8 rectangle tilted by 30 degrees") {
    const DVec3 e2(0.0, 0.8 * 0.5, 0.8 * std::sqrt(0.75));
    auto poly = rect_corners(DVec3(0.2, 1.1, 0.1), DVec3(1.2, 0, 0), e2);
    double worst = max_floor_error(
        "rect_tilted", "RectLight(<0.2, 1.1, 0.1>, x*1.2, <0, 0.4, 0.8*sqrt(0.75)>, <2, 1, 0.5>)", albedo,
        [&](const Vec3& p) {
          double e = lambert_polygon_irradiance(poly, DVec3(p), DVec3(0, 1, 0));
          return Rgb(albedo * e / kPiD) * le;
        });
    INFO("worst relative error " << worst);
    CHECK(worst < 0.01);
  }
}

// E = I cos(theta) / d^2, pixel rho E / pi (docs/analytic-oracles.md § A.0).
TEST_CASE("PointLight in POV-Ray gives I cos over d squared", "[povray]") {
  const Vec3 light(0.3f, 1.0f, 0.2f);
  const float albedo = 0.8f;
  double worst = max_floor_error("point_light", "PointLight(<0.3, 1, 0.2>, 2)", albedo, [&](const Vec3& p) {
    Vec3 d = light - p;
    float cos_theta = d.y / glm::length(d);
    return Rgb(albedo * 2.0f * cos_theta / glm::dot(d, d) / kPi);
  });
  INFO("worst relative error " << worst);
  CHECK(worst < 0.01);
}

// A receiver that sees the whole sphere above its horizon: E = pi Le (R/d)^2 cos(omega), omega the
// angle between the normal and the direction to the centre (docs/analytic-oracles.md § A.2).
TEST_CASE("SphereLight in POV-Ray gives pi Le sin squared theta_max cos", "[povray]") {
  const Vec3 centre(-0.2f, 1.0f, 0.1f);
  const float radius = 0.2f, le = 3.0f, albedo = 0.6f;
  double worst = max_floor_error("sphere_light", "SphereLight(<-0.2, 1, 0.1>, 0.2, 3)", albedo,
                                 [&](const Vec3& p) {
                                   Vec3 d = centre - p;
                                   float d2 = glm::dot(d, d);
                                   float cos_omega = d.y / std::sqrt(d2);
                                   return Rgb(albedo * le * radius * radius / d2 * cos_omega);
                                 });
  INFO("worst relative error " << worst);
  CHECK(worst < 0.01);
}

// The emitter surface POV-Ray shows: radiance Le on the front, black behind, and it reflects
// nothing even under a strong light.
TEST_CASE("RectLight in POV-Ray is one-sided and reflects nothing", "[povray]") {
  std::string scene = std::string(kPrelude) +
                      "camera { orthographic location <0, 0, -5> look_at <0, 0, 0> right x*2 up y*2 }\n"
                      "RectLight(<-0.5, 0, 0>, y*0.8, x*0.8, <1.5, 0.5, 0.25>)\n"  // faces -z: the camera
                      "RectLight(<0.5, 0, 0>, x*0.8, y*0.8, <1.5, 0.5, 0.25>)\n"   // faces +z: away
                      "PointLight(<0, 0, -3>, 100)\n";
  std::string path = write_test_file("rect_sides.pov", scene);
  ExrImage image = render_clean(path, "rect_sides", 16, 16, "-A");
  for (int j = 5; j < 11; ++j) {
    for (int i = 1; i < 7; ++i) CHECK(image.pixel(i, j) == Rgb(1.5f, 0.5f, 0.25f));
    for (int i = 9; i < 15; ++i) CHECK(image.pixel(i, j) == Rgb(0.0f));
  }
}

// Three small emissive spheres seen by a tilted look_at camera: the centroid of each one's image in
// POV-Ray lies where project_to_film puts its centre (POV-Ray's handedness and pixel convention).
TEST_CASE("a world point lands on the same pixel in POV-Ray and in common/camera", "[povray][ch01]") {
  const int w = 96, h = 72;
  const Vec3 location(1, 2, -5), look_at(-0.5f, 0.3f, 1), sky(0.2f, 1, 0.1f);
  const Vec3 points[] = {Vec3(-1.0f, 1.2f, 1.0f), Vec3(0.8f, -0.4f, 2.0f), Vec3(-0.3f, 0.2f, 0.0f)};
  const char* const colours[] = {"<1, 0, 0>", "<0, 1, 0>", "<0, 0, 1>"};
  std::ostringstream scene;
  scene << kPrelude
        << "camera { location <1, 2, -5> look_at <-0.5, 0.3, 1> sky <0.2, 1, 0.1> "
           "right x*image_width/image_height angle 50 }\n";
  for (int k = 0; k < 3; ++k)
    scene << "sphere { <" << points[k].x << ", " << points[k].y << ", " << points[k].z
          << ">, 0.1 texture { pigment { rgb " << colours[k]
          << " } finish { ambient 0 diffuse 0 emission 1 } } }\n";
  std::string path = write_test_file("camera_points.pov", scene.str());
  ExrImage image = render_clean(path, "camera_points", w, h, "-A");
  CameraDesc cam = make_look_at_camera(location, look_at, sky, 50.0f, float(w) / h);
  for (int k = 0; k < 3; ++k) {
    double sx = 0.0, sy = 0.0, sw = 0.0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double v = image.pixel(x, y)[k];
        sx += v * (x + 0.5);
        sy += v * (y + 0.5);
        sw += v;
      }
    REQUIRE(sw > 0.0);
    Vec2 film;
    REQUIRE(project_to_film(cam, w, h, points[k], &film));
    INFO("sphere " << k << ": POV-Ray centroid (" << sx / sw << ", " << sy / sw << "), ours (" << film.x
                   << ", " << film.y << ")");
    CHECK(std::abs(sx / sw - film.x) < 0.5);
    CHECK(std::abs(sy / sw - film.y) < 0.5);
  }
}

// The scene encodes Howell's C-14 geometry: with direct light only, the orthographic image of the
// floor averages albedo x Le x F = 0.5 x 10 x 0.200044 (docs/analytic-oracles.md § A.4). The error
// here is POV-Ray's lightlet and pixel-centre quadrature of the 1/r^2 peak at the common edge (-0.2
// %).
TEST_CASE("orthogonal_plates in POV-Ray averages albedo Le F", "[povray][ch07]") {
  const int n = 64;
  ExrImage image = render_clean(scenes_dir() + "/orthogonal_plates.pov", "orthogonal_plates_mean", n, n, "-A");
  double sum = 0.0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) sum += image.pixel(x, y).g;
  double mean = sum / (n * n);
  INFO("image mean " << mean);
  CHECK(mean == Approx(0.5 * 10.0 * 0.200044).epsilon(0.01));
}

// Without radiosity POV-Ray shows the furnace's emission only: Le = 1 at every pixel (the K = 0
// truncation of Le / (1 - r)), which pins the scene's pigment and emission.
TEST_CASE("furnace in POV-Ray shows its emission at every pixel", "[povray][ch08]") {
  ExrImage image = render_clean(scenes_dir() + "/furnace.pov", "furnace_emission", 16, 12, "-A");
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) CHECK(image.pixel(x, y) == Rgb(1.0f));
}

// POV-Ray's focal blur is our thin lens: a small emissive sphere off the focal plane images to a
// uniform disk whose radius R is the one common/camera predicts (lens radius aperture/4). R comes
// from the image's second moment about its centroid, m2 = R^2/2 + rho^2/2 + 1/6 (the CoC disk
// convolved with the sphere's own image disk of radius rho and the pixel box, whose second moments
// add). POV-Ray measured 1.002 R; a lens of radius aperture/2 or /8 would be off by a factor 2.
TEST_CASE("a defocused point in POV-Ray blurs to our circle of confusion", "[povray][ch05]") {
  const int n = 192;
  const char* const scene =
      "#version 3.7;\n"
      "global_settings { assumed_gamma 1.0 }\n"
      "camera { location <0, 0, 0> look_at <0, 0, 1> right x*image_width/image_height angle 40\n"
      "  aperture 1.6 focal_point <0, 0, 5> blur_samples 128 confidence 0.999999 variance 0 }\n"
      "sphere { <0, 0, 10>, 0.1 texture { pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 } } }\n";
  ExrImage image = render_clean(write_test_file("coc.pov", scene), "coc", n, n, "-A");
  CameraDesc cam = make_look_at_camera(Vec3(0), Vec3(0, 0, 1), Vec3(0, 1, 0), 40.0f, 1.0f);
  cam.aperture = 1.6f;
  cam.focal_distance = 5.0f;
  Vec2 centre, rim;
  REQUIRE(project_to_film(cam, n, n, Vec3(0, 0, 10), &centre));
  REQUIRE(project_to_film_through_lens(cam, n, n, lens_point(cam, Vec2(0.5f, 0.0f)), Vec3(0, 0, 10), &rim));
  const double coc_px = glm::length(rim - centre);
  Vec2 sphere_edge;
  REQUIRE(project_to_film(cam, n, n, Vec3(0.1f, 0, 10), &sphere_edge));
  const double rho = glm::length(sphere_edge - centre);

  double s = 0.0, sx = 0.0, sy = 0.0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      double v = image.pixel(x, y).g;
      s += v;
      sx += v * (x + 0.5);
      sy += v * (y + 0.5);
    }
  REQUIRE(s > 0.0);
  const double cx = sx / s, cy = sy / s;
  double m2 = 0.0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) m2 += image.pixel(x, y).g * (sqr(x + 0.5 - cx) + sqr(y + 0.5 - cy));
  m2 /= s;
  const double measured = std::sqrt(2.0 * (m2 - 1.0 / 6.0) - rho * rho);
  INFO("POV-Ray CoC radius " << measured << " px, ours " << coc_px << " px, centroid (" << cx << ", " << cy
                             << "), ours (" << centre.x << ", " << centre.y << ")");
  CHECK(measured == Approx(coc_px).epsilon(0.02));
  CHECK(std::abs(cx - centre.x) < 0.5);
  CHECK(std::abs(cy - centre.y) < 0.5);
}
