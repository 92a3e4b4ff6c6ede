// Chapter 05, depth of field: the blur spot of an emissive disc off the plane of focus has the
// closed-form circle-of-confusion radius (its second moment) and keeps its flux; a disc on the
// plane of focus stays sharp; `aperture 0` changes no pixel and a pinhole scene draws no lens
// dimension; the thin-lens ray of the exercise against the closed form; threads and the binary's
// command line.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "chapters/02_antialiasing/antialiasing.hpp"
#include "chapters/05_depth_of_field/thin_lens.hpp"
#include "common/image/film.hpp"
#include "common/rng.hpp"
#include "common/scene/loader.hpp"
#include "tests/support/chapter_binary.hpp"

using namespace ris;
using namespace ris::ch05;

namespace {

using ris::test::bin;
using ris::test::run;
using ris::test::slurp;

// The example of docs/analytic-oracles.md § A.7 / § E: lens radius r = 0.1 (aperture 0.4), focus at
// f_d = 5, fov_y = 40 degrees, H = 512. The film is the central kCrop x kCrop pixels of that
// 512 x 512 image (the same pixel scale, kPxPerUnit pixels per film unit), so the spot is centred
// on the crop's centre.
constexpr int kCrop = 48;
const double kPxPerUnit = 256.0 / std::tan(20.0 * kPi / 180.0);  // (H/2) / tan(fov_y / 2)

// A disc of radius s_px pixels (its in-focus image) facing the camera at depth z, emission 1 and no
// albedo, seen through the lens (aperture 0 for a pinhole).
Scene coc_scene(double z, double s_px, double aperture) {
  const double film = kCrop / kPxPerUnit;  // |right| = |up| for the crop
  std::ostringstream sdl;
  sdl.precision(17);
  sdl << "camera { perspective location <0, 0, 0> direction <0, 0, 1> right <" << film
      << ", 0, 0> up <0, " << film << ", 0> aperture " << aperture << " focal_point <0, 0, 5> }\n"
      << "disc { <0, 0, " << z << ">, <0, 0, -1>, " << s_px * z / kPxPerUnit
      << " texture { pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 } } }\n";
  return load_scene_from_string(sdl.str(), "coc.pov");
}

// Per sample: L, and L (|x - c|^2 - m) for two candidate second moments m (x the film position in
// pixels, c the crop's centre): their pixel sums are zero in expectation when m is the spot's
// second moment, with the film's own variance of each pixel mean for the z-test.
struct MomentSamples {
  LensRadiance radiance;
  double m_a = 0, m_b = 0;
  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    const Vec2 x =
        filter_film_position(FilterKind::Box, px, py, ctx.sampler.get_2d(SampleUse::Pixel));
    const double l = radiance(x, ctx).x;
    const double dx = x.x - 0.5 * kCrop, dy = x.y - 0.5 * kCrop, d2 = dx * dx + dy * dy;
    return Rgb(static_cast<float>(l), static_cast<float>(l * (d2 - m_a)),
               static_cast<float>(l * (d2 - m_b)));
  }
};

struct Sums {
  DVec3 sum{0.0}, var{0.0};
  double z(int c, double expected) const { return (sum[c] - expected) / std::sqrt(var[c]); }
};

Sums render_sums(const Film& film) {
  Sums s;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      s.sum += film.pixel(x, y).stats.mean;
      s.var += film.pixel(x, y).stats.variance_of_mean();
    }
  return s;
}

RenderSettings settings(uint32_t spp, int threads, SamplerKind sampler = SamplerKind::Random) {
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = threads;
  rs.sampler = sampler;
  rs.seed = 5;
  rs.progress = false;
  return rs;
}

// Film holds atomics and does not move: the rendered film is returned on the heap.
template <typename F>
std::unique_ptr<Film> render_film(int w, int h, const RenderSettings& rs, const F& f) {
  auto film = std::make_unique<Film>(w, h);
  const RenderResult r = render(rs, *film, std::cref(f));
  REQUIRE(r.nonfinite == 0);
  return film;
}

bool same_pixels(const Film& a, const Film& b) {
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (a.pixel(x, y).stats.mean != b.pixel(x, y).stats.mean) return false;
  return true;
}

}  // namespace

TEST_CASE("the blur spot has the closed-form circle of confusion and keeps its flux",
          "[analytic][ch05]") {
  // A.7: a point at z = 10 spreads into a uniform disc of radius R = r |z - f_d| / (z f_d) in film
  // units, 7.03 px. The disc of radius s (in-focus image) spreads into the convolution of the two
  // uniform discs: second moment R^2/2 + s^2/2 about the centre, flux pi s^2 (emission 1).
  const double r_px = 0.1 * 5.0 / (10.0 * 5.0) * kPxPerUnit, s_px = 3.0;
  REQUIRE(r_px == Approx(7.03).margin(0.005));
  const Scene scene = coc_scene(10.0, s_px, 0.4);
  REQUIRE(scene.camera.has_lens());
  REQUIRE(scene.camera.lens_radius() == Approx(0.1f));
  REQUIRE(scene.camera.focal_distance == Approx(5.0f));
  const World world(scene, 2);
  const double moment = 0.5 * r_px * r_px + 0.5 * s_px * s_px;
  const double wrong =
      0.5 * (1.03 * r_px) * (1.03 * r_px) + 0.5 * s_px * s_px;  // a 3% larger radius
  const MomentSamples f{
      LensRadiance{world, camera_rays(scene, kCrop, kCrop, CameraEffects::of_chapter(5))},
      moment, wrong};
  const Sums s = render_sums(*render_film(kCrop, kCrop, settings(256, 2), f));
  const double flux = kPi * s_px * s_px;
  INFO("flux " << s.sum.x << " expected " << flux << "; second moment "
               << moment + s.sum.y / s.sum.x << " expected " << moment << "; radius "
               << std::sqrt(2 * (moment + s.sum.y / s.sum.x) - s_px * s_px) << " px, expected "
               << r_px);
  CHECK(std::abs(s.z(0, flux)) < 4.5);
  CHECK(std::abs(s.z(1, 0.0)) < 4.5);
  CHECK(std::abs(s.z(2, 0.0)) > 6.0);  // the test resolves a 3% error of the radius

  // The same disc on the plane of focus (z = f_d, radius 3 px there too): the same flux.
  const Scene focused = coc_scene(5.0, s_px, 0.4);
  const World world_f(focused, 2);
  const MomentSamples g{
      LensRadiance{world_f, camera_rays(focused, kCrop, kCrop, CameraEffects::of_chapter(5))},
      0.5 * s_px * s_px, 0.0};
  const Sums t = render_sums(*render_film(kCrop, kCrop, settings(256, 2), g));
  CHECK(std::abs(t.z(0, flux)) < 4.5);
  CHECK(std::abs(t.sum.x - s.sum.x) / std::sqrt(t.var.x + s.var.x) < 4.5);
}

TEST_CASE("a disc on the plane of focus stays sharp through the lens", "[analytic][ch05]") {
  // Every lens ray through a point of the focal plane comes from one film point: a pixel wholly
  // inside the disc's image is exactly 1 and one wholly outside exactly 0, as with a pinhole; off
  // the focal plane the same pixels are partly lit.
  const double s_px = 6.0, margin = 0.01;
  const Scene focused = coc_scene(5.0, s_px, 0.4), blurred = coc_scene(6.0, s_px, 0.4);
  const World wf(focused, 2), wb(blurred, 2);
  const DepthOfField df{
      LensRadiance{wf, camera_rays(focused, kCrop, kCrop, CameraEffects::of_chapter(5))},
      FilterKind::Box};
  const DepthOfField db{
      LensRadiance{wb, camera_rays(blurred, kCrop, kCrop, CameraEffects::of_chapter(5))},
      FilterKind::Box};
  const auto a = render_film(kCrop, kCrop, settings(16, 2), df),
             b = render_film(kCrop, kCrop, settings(16, 2), db);
  int inside = 0, outside = 0, blurred_differs = 0;
  for (int y = 0; y < kCrop; ++y)
    for (int x = 0; x < kCrop; ++x) {
      double near = 1e9, far = 0;
      for (int c = 0; c < 4; ++c) {
        const double dx = x + (c & 1) - 0.5 * kCrop, dy = y + (c >> 1) - 0.5 * kCrop;
        far = std::max(far, std::hypot(dx, dy));
      }
      const double cx = std::clamp(0.5 * kCrop, double(x), x + 1.0),
                   cy = std::clamp(0.5 * kCrop, double(y), y + 1.0);
      near = std::hypot(cx - 0.5 * kCrop, cy - 0.5 * kCrop);
      const double v = a->pixel(x, y).stats.mean.x, vb = b->pixel(x, y).stats.mean.x;
      if (far < s_px - margin) {
        ++inside;
        CHECK(v == 1.0);
        blurred_differs += vb != 1.0;
      } else if (near > s_px + margin) {
        ++outside;
        CHECK(v == 0.0);
        blurred_differs += vb != 0.0;
      }
    }
  CHECK(inside > 60);
  CHECK(outside > 1500);
  CHECK(blurred_differs > 20);
}

TEST_CASE("aperture 0 changes no pixel and a pinhole draws no lens dimension", "[unit][ch05]") {
  const std::string body =
      " right x*4/3 angle 40 focal_point <0, 0.5, 2> }\n"
      "sphere { <0, 0.5, 2>, 0.5 texture { pigment { rgb <0.2, 0.8, 0.2> } } }\n"
      "sphere { <1, 0.5, 5>, 0.5 texture { pigment { rgb 1 } finish { emission 2 } } }\n"
      "plane { y, 0 texture { pigment { rgb 0.5 } finish { diffuse 1 } } }\n";
  const std::string camera = "camera { location <0, 1.5, -5> look_at <0, 0.5, 2>";
  const Scene plain = load_scene_from_string(camera + body, "a.pov");
  const Scene zero = load_scene_from_string(camera + " aperture 0" + body, "b.pov");
  const Scene lens = load_scene_from_string(camera + " aperture 0.8" + body, "c.pov");
  CHECK_FALSE(zero.effects.depth_of_field);
  CHECK(lens.effects.depth_of_field);
  const World wp(plain, 2), wz(zero, 2), wl(lens, 2);
  for (SamplerKind k : {SamplerKind::Random, SamplerKind::Sobol}) {
    const RenderSettings rs = settings(4, 2, k);
    const DepthOfField fp{
        LensRadiance{wp, camera_rays(plain, 40, 30, CameraEffects::of_chapter(5))},
        FilterKind::Tent};
    const DepthOfField fz{
        LensRadiance{wz, camera_rays(zero, 40, 30, CameraEffects::of_chapter(5))},
        FilterKind::Tent};
    CHECK(same_pixels(*render_film(40, 30, rs, fp), *render_film(40, 30, rs, fz)));
  }
  // The number of Lens requests of each pixel sample, as an image: 0 without a lens, 1 with one.
  const auto lens_dims = [](const World& w, const Scene& s) {
    return [&w, &s](int px, int py, ThreadContext& ctx) {
      DepthOfField{LensRadiance{w, camera_rays(s, 40, 30, CameraEffects::of_chapter(5))},
                   FilterKind::Box}(px, py, ctx);
      return Rgb(static_cast<float>(ctx.sampler.dimensions_used(SampleUse::Lens)),
                 static_cast<float>(ctx.sampler.dimensions_used_total()), 0.0f);
    };
  };
  const Sums none = render_sums(*render_film(40, 30, settings(2, 2), lens_dims(wz, zero)));
  const Sums one = render_sums(*render_film(40, 30, settings(2, 2), lens_dims(wl, lens)));
  CHECK(none.sum.x == 0.0);
  CHECK(none.sum.y == 40.0 * 30.0);  // only the Pixel dimension
  CHECK(one.sum.x == 40.0 * 30.0);
  CHECK(one.sum.y == 2.0 * 40.0 * 30.0);
}

TEST_CASE("thin_lens_ray runs from the lens point to the pinhole ray's point on the plane of focus",
          "[exercise][ch05][ex_thin_lens_ray]") {
  CameraDesc cam = make_look_at_camera(Vec3(0.3f, 1.5f, -5), Vec3(0, 0.5f, 2), Vec3(0, 1, 0), 40.0f,
                                       4.0f / 3.0f);
  cam.aperture = 0.8f;
  cam.focal_distance = 7.28f;
  const Vec3 view = glm::normalize(cam.direction);
  // The oracle, in double (pbrt-v4's thin lens): the pinhole ray's direction d = D + F through the
  // film point meets the plane of focus, at distance f_d along the view direction, in
  // p_focus = location + d f_d / (d . view); the ray runs from the lens point to p_focus.
  const auto p_focus = [&](Vec2 film) {
    const DVec3 d = DVec3(cam.direction) + (double(film.x) / 64 - 0.5) * DVec3(cam.right) +
                    (0.5 - double(film.y) / 48) * DVec3(cam.up);
    return DVec3(cam.location) + d * (double(cam.focal_distance) / glm::dot(d, DVec3(view)));
  };
  Pcg32 rng(hash_u64(11), 3);
  for (int i = 0; i < 200; ++i) {
    const Vec2 film(rng.next_float() * 64, rng.next_float() * 48);
    const Vec2 u1(rng.next_float(), rng.next_float()), u2(rng.next_float(), rng.next_float());
    const Ray a = thin_lens_ray(cam, 64, 48, film, u1);
    const Ray c = thin_lens_ray(cam, 64, 48, film, u2);
    INFO("sample " << i);
    const DVec3 lens(lens_point(cam, u1));
    CHECK(glm::length(DVec3(a.origin) - lens) < 1e-5);
    CHECK(glm::length(DVec3(a.dir) - glm::normalize(p_focus(film) - lens)) < 1e-5);
    CHECK(std::abs(glm::length(a.dir) - 1.0f) < 1e-6f);
    // Both lens rays meet the focal plane in the same point.
    const auto on_focal_plane = [&](const Ray& r) {
      const float t =
          (cam.focal_distance - glm::dot(r.origin - cam.location, view)) / glm::dot(r.dir, view);
      return r.origin + t * r.dir;
    };
    CHECK(glm::length(on_focal_plane(a) - on_focal_plane(c)) < 1e-4f);
    CHECK(glm::length(a.origin - c.origin) <= 2 * cam.lens_radius() + 1e-6f);
  }
  CameraDesc pin = cam;
  pin.aperture = 0.0f;
  const Ray p = thin_lens_ray(pin, 64, 48, Vec2(10.5f, 7.25f), Vec2(0.9f, 0.1f));
  const Ray q = camera_ray(pin, 64, 48, Vec2(10.5f, 7.25f));
  CHECK((p.origin == q.origin && p.dir == q.dir));  // without a lens: the pinhole ray
}

TEST_CASE("ch05 images are bit-identical for 1 and 2 threads", "[unit][ch05]") {
  LoadOptions lo;
  lo.image_width = 40;
  lo.image_height = 30;
  const Scene scene = load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/dof.pov", lo);
  REQUIRE(scene.camera.has_lens());
  const World world(scene, 2);
  for (SamplerKind k : {SamplerKind::Random, SamplerKind::Stratified, SamplerKind::Sobol}) {
    const DepthOfField f{
        LensRadiance{world, camera_rays(scene, 40, 30, CameraEffects::of_chapter(5))},
        FilterKind::Gaussian};
    CHECK(same_pixels(*render_film(40, 30, settings(8, 1, k), f),
                      *render_film(40, 30, settings(8, 2, k), f)));
  }
}

TEST_CASE("the ch05 binary lists depth_of_field only with a lens and exits 2 on bad input",
          "[unit][ch05]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "ch05";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  int scenes = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(RIS_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".pov") continue;
    const std::string stats = (dir / (entry.path().stem().string() + ".json")).string();
    INFO(entry.path().string());
    REQUIRE(run(bin("ch05_depth_of_field") + " --quiet --size 32x24 --spp 2 --threads 2 --stats " +
                stats + " " + entry.path().string()) == 0);
    const std::string json = slurp(stats);
    CHECK(json.find("\"nonfinite_samples\": 0") != std::string::npos);
    const bool dof = entry.path().stem() == "dof";
    CHECK((json.find("\"depth_of_field\"") != std::string::npos) == dof);
    if (dof) CHECK(json.find("\"lens_radius\": 0.2") != std::string::npos);
    ++scenes;
  }
  CHECK(scenes >= 5);
  const ris::test::BadInputRuns bad = ris::test::run_bad_inputs(
      "ch05_depth_of_field", dir.string(), "#version 3.7;\ncamera { aperture }\n", std::string(RIS_SOURCE_DIR) + "/scenes/dof.pov",
      {"--filter mitchell", "--spp 0"});
  REQUIRE(bad.exit_statuses.size() == 4);
  for (int status : bad.exit_statuses) CHECK(status == 2);  // bad scene, missing scene, bad options
  CHECK(bad.files_written == 0);
}

TEST_CASE("a static pinhole scene gives chapter 02's image bit for bit", "[unit][ch05]") {
  // Same sampler, seed and filter: with no lens and no time drawn, the pixel dimension lines up and
  // the rays are chapter 02's.
  LoadOptions lo;
  lo.image_width = 40;
  lo.image_height = 30;
  const Scene scene = load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/cornell_box.pov", lo);
  REQUIRE_FALSE(scene.camera.has_lens());
  REQUIRE_FALSE(scene.effects.motion_blur);
  const World world(scene, 2);
  for (FilterKind filter : {FilterKind::Box, FilterKind::Gaussian})
    for (SamplerKind k : {SamplerKind::Random, SamplerKind::Sobol}) {
      const ch02::SceneAntialiaser theirs{
          ch02::SceneRadiance{world, camera_rays(scene, 40, 30, CameraEffects::of_chapter(2))},
          filter};
      const DepthOfField mine{
          LensRadiance{world, camera_rays(scene, 40, 30, CameraEffects::of_chapter(5))},
          filter};
      CHECK(same_pixels(*render_film(40, 30, settings(4, 2, k), theirs),
                        *render_film(40, 30, settings(4, 2, k), mine)));
    }
}
