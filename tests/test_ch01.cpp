// Chapter 01, ray casting: AOVs against closed forms, the camera ray against POV-Ray's in double,
// pixel coverage of an orthographic camera, determinism over threads, and the binary's behaviour.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "chapters/01_ray_casting/ray_casting.hpp"
#include "common/image/film.hpp"
#include "common/rng.hpp"
#include "tests/support/chapter_binary.hpp"

using namespace ris;
using namespace ris::ch01;

namespace {

using ris::test::bin;
using ris::test::run;
using ris::test::slurp;

constexpr int kW = 48, kH = 36;

Image render_aov(const Scene& scene, Aov aov, PixelSampling pixel, uint32_t spp = 1,
                 int threads = 2, int w = kW, int h = kH) {
  World world(scene, threads);
  RayCaster caster{world, camera_rays(scene, w, h, CameraEffects::of_chapter(1)), aov, pixel};
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = threads;
  rs.progress = false;
  Film film(w, h);
  RenderResult r = render(rs, film, std::cref(caster));
  REQUIRE(r.nonfinite == 0);
  return film.mean_image();
}

Material diffuse(Rgb albedo) {
  Material m;
  m.albedo = albedo;
  return m;
}

// A sphere of radius 1 at (0, 0, 5) seen by a 60-degree pinhole camera at the origin.
Scene sphere_scene() {
  Scene s;
  s.materials = {Material{}, diffuse(Rgb(0.25f, 0.5f, 0.75f))};
  SceneSphere sp;
  sp.geom = Sphere{Vec3(0, 0, 5), 1.0f};
  sp.material = 1;
  s.spheres.push_back(sp);
  s.camera = make_look_at_camera(Vec3(0.0f), Vec3(0, 0, 1), Vec3(0, 1, 0), 30.0f, float(kW) / kH);
  return s;
}

// The pinhole direction through the centre of pixel (i, j), in double (camera.hpp's formula).
DVec3 centre_direction(const CameraDesc& c, int i, int j) {
  double u = (i + 0.5) / kW - 0.5, v = 0.5 - (j + 0.5) / kH;
  return glm::normalize(DVec3(c.direction) + u * DVec3(c.right) + v * DVec3(c.up));
}

// The nearest root of |o + t d - c|^2 = r^2 for unit d, or -1.
double sphere_t(DVec3 o, DVec3 d, DVec3 c, double r) {
  DVec3 oc = o - c;
  double b = glm::dot(oc, d), q = glm::dot(oc, oc) - r * r, disc = b * b - q;
  if (disc < 0.0) return -1.0;
  return -b - std::sqrt(disc);
}

}  // namespace

TEST_CASE("camera_ray is the POV-Ray camera ray computed again in double",
          "[exercise][ch01][ex_camera_ray]") {
  // The oracle: docs/povray-semantics.md § 5 in double, F = (u/W - 1/2) R + (1/2 - v/H) U; a
  // pinhole ray leaves location along D + F, an orthographic one leaves location + F along D.
  const CameraDesc cams[] = {
      make_look_at_camera(Vec3(1, 2, -3), Vec3(0, 0.5f, 0), Vec3(0, 1, 0), 55.0f, 4.0f / 3.0f),
      make_look_at_camera(Vec3(-4, 1, 2), Vec3(0, 0, 0), Vec3(0.2f, 1, 0), 90.0f, 2.0f),
      make_orthographic_camera(Vec3(0, 0, -5), Vec3(0, 0, 2), Vec3(4, 0, 0), Vec3(0, 3, 0)),
  };
  Pcg32 rng(1, 1);
  for (const CameraDesc& cam : cams) {
    const bool ortho = cam.projection == CameraDesc::Projection::Orthographic;
    for (int i = 0; i < 200; ++i) {
      Vec2 film(320 * rng.next_float(), 240 * rng.next_float());
      const DVec3 f = (double(film.x) / 320 - 0.5) * DVec3(cam.right) +
                      (0.5 - double(film.y) / 240) * DVec3(cam.up);
      const DVec3 origin = DVec3(cam.location) + (ortho ? f : DVec3(0.0));
      const DVec3 dir = glm::normalize(DVec3(cam.direction) + (ortho ? DVec3(0.0) : f));
      Ray mine = camera_ray(cam, 320, 240, film);
      CHECK(glm::length(DVec3(mine.dir) - dir) < 1e-6);
      CHECK(glm::length(DVec3(mine.origin) - origin) < 1e-6 * (1.0 + glm::length(origin)));
      CHECK(glm::length(mine.dir) == Approx(1.0f).epsilon(1e-6));
      CHECK(mine.time == 0.0f);
      CHECK(mine.tmax == kInfinity);
    }
  }
}

TEST_CASE("depth AOV of a plane and a sphere is the analytic distance per pixel",
          "[analytic][ch01]") {
  // Plane z = 4 facing the camera: depth = 4 / cos(angle to the axis) for the pixel-centre ray.
  Scene plane = sphere_scene();
  plane.spheres.clear();
  ScenePlane pl;
  pl.geom = Plane{Vec3(0, 0, -1), -4.0f};
  pl.material = 1;
  plane.planes.push_back(pl);
  Image img = render_aov(plane, Aov::Depth, PixelSampling::Centre);
  double worst = 0;
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) {
      double expected = 4.0 / centre_direction(plane.camera, i, j).z;
      worst = std::max(worst, std::abs(img.at(i, j).x - expected) / expected);
      CHECK(img.at(i, j).x == img.at(i, j).z);
    }
  CHECK(worst < 1e-5);
  // The sphere: the nearest root per pixel; pixels whose ray misses show 0.
  Scene sphere = sphere_scene();
  img = render_aov(sphere, Aov::Depth, PixelSampling::Centre);
  int covered = 0;
  worst = 0;
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) {
      double t = sphere_t(DVec3(0.0), centre_direction(sphere.camera, i, j), DVec3(0, 0, 5), 1.0);
      if (t < 0.0) {
        CHECK(img.at(i, j).x == 0.0f);
        continue;
      }
      ++covered;
      worst = std::max(worst, std::abs(img.at(i, j).x - t) / t);
    }
  CHECK(covered > 100);
  CHECK(worst < 1e-4);
}

TEST_CASE("normal and albedo AOVs of a sphere are its analytic normal and its albedo",
          "[analytic][ch01]") {
  Scene s = sphere_scene();
  const Image normal = render_aov(s, Aov::Normal, PixelSampling::Centre);
  const Image albedo = render_aov(s, Aov::Albedo, PixelSampling::Centre);
  double worst = 0;
  int covered = 0;
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) {
      const DVec3 d = centre_direction(s.camera, i, j);
      const double t = sphere_t(DVec3(0.0), d, DVec3(0, 0, 5), 1.0);
      CHECK(albedo.at(i, j) == (t > 0.0 ? s.materials[1].albedo : Rgb(0.0f)));
      if (t < 0.0) continue;
      ++covered;
      const Vec3 shown = 2.0f * normal.at(i, j) - Vec3(1.0f);
      worst = std::max(worst, glm::length(DVec3(shown) - (t * d - DVec3(0, 0, 5))));
    }
  CHECK(covered > 100);
  CHECK(worst < 1e-4);
}

TEST_CASE("orthographic camera of a unit square covers exactly its pixels", "[analytic][ch01]") {
  // The film spans [-2, 2] x [-2, 2] with 16 x 16 pixels of 1/4: the square [0, 1]^2 covers
  // pixel columns 8..11 (u = (x / 4 + 1/2) 16) and rows 4..7 (v = (1/2 - y / 4) 16) fully.
  Scene s;
  s.materials = {Material{}, diffuse(Rgb(1.0f))};
  SceneTriangle a, b;
  a.geom = Triangle{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)};
  b.geom = Triangle{Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  a.material = b.material = 1;
  s.triangles = {a, b};
  s.camera = make_orthographic_camera(Vec3(0, 0, -3), Vec3(0, 0, 1), Vec3(4, 0, 0), Vec3(0, 4, 0));
  for (PixelSampling mode : {PixelSampling::Centre, PixelSampling::Area}) {
    Image img = render_aov(s, Aov::Albedo, mode, mode == PixelSampling::Area ? 16 : 1, 2, 16, 16);
    int wrong = 0;
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i) {
        bool inside = i >= 8 && i < 12 && j >= 4 && j < 8;
        wrong += img.at(i, j) != Rgb(inside ? 1.0f : 0.0f);
      }
    CHECK(wrong == 0);
  }
  // The depth of an orthographic ray is the distance from the film plane: 3 everywhere on the
  // square.
  Image depth = render_aov(s, Aov::Depth, PixelSampling::Area, 4, 2, 16, 16);
  CHECK(depth.at(9, 5).x == Approx(3.0f).epsilon(1e-6));
}

TEST_CASE("area pixel sampling averages to the covered fraction of a pixel", "[analytic][ch01]") {
  // A half-plane edge through the middle of a pixel column: with spp samples uniform over the
  // pixel the covered fraction is binomial(spp, 1/2) / spp; a z-test on the mean over the column.
  Scene s;
  s.materials = {Material{}, diffuse(Rgb(1.0f))};
  SceneTriangle a;
  a.geom = Triangle{Vec3(0.125f, -10, 0), Vec3(10, -10, 0), Vec3(10, 10, 0)};
  SceneTriangle b;
  b.geom = Triangle{Vec3(0.125f, -10, 0), Vec3(10, 10, 0), Vec3(0.125f, 10, 0)};
  a.material = b.material = 1;
  s.triangles = {a, b};
  s.camera = make_orthographic_camera(Vec3(0, 0, -3), Vec3(0, 0, 1), Vec3(4, 0, 0), Vec3(0, 4, 0));
  const uint32_t spp = 64;
  Image img = render_aov(s, Aov::Albedo, PixelSampling::Area, spp, 2, 16, 16);
  // x = 0.125 is the middle of pixel column 8 (which spans x in [0, 0.25]).
  double sum = 0;
  for (int j = 0; j < 16; ++j) sum += img.at(8, j).x;
  const double mean = sum / 16, se = std::sqrt(0.25 / (spp * 16.0));
  CHECK(std::abs(mean - 0.5) < 5 * se);
  CHECK(img.at(7, 3).x == 0.0f);
  CHECK(img.at(9, 3).x == 1.0f);
}

TEST_CASE("ch01 images are bit-identical for 1 and 2 threads", "[unit][ch01]") {
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/cornell_box.pov";
  std::string out[2];
  for (int t = 1; t <= 2; ++t) {
    out[t - 1] = std::string(RIS_TEST_OUTPUT_DIR) + "/ch01_threads_" + std::to_string(t) + ".pfm";
    REQUIRE(run(bin("ch01_ray_casting") + " --quiet --size 64x48 --spp 3 --seed 9 --threads " +
                std::to_string(t) + " --out " + out[t - 1] + " " + scene) == 0);
  }
  const std::string a = slurp(out[0]), b = slurp(out[1]);
  CHECK(a.size() > 64 * 48 * 12);
  CHECK(a == b);
}

TEST_CASE("ch01 exits 2 on a bad scene and writes nothing", "[unit][ch01]") {
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/ch01_bad";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    std::ofstream bad(dir + "/bad.pov");
    bad << "#version 3.7;\nsphere { <0, 0, 0>, }\n";
  }
  CHECK(run(bin("ch01_ray_casting") + " --out " + dir + "/a.png --stats " + dir + "/a.json " + dir +
            "/bad.pov") == 2);
  CHECK(run(bin("ch01_ray_casting") + " --out " + dir + "/b.png " + dir + "/missing.pov") == 2);
  CHECK(run(bin("ch01_ray_casting") + " --aov colour " + dir + "/bad.pov") == 2);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    files += e.path().filename() != "bad.pov";
  CHECK(files == 0);
}

TEST_CASE("every scene renders with no nonfinite samples and lists no simulated effect",
          "[unit][ch01]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_SOURCE_DIR) / "scenes";
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".pov") continue;
    for (const char* aov : {"shaded", "normal", "depth"}) {
      const std::string stats = std::string(RIS_TEST_OUTPUT_DIR) + "/ch01_" +
                                entry.path().stem().string() + "_" + aov + ".json";
      INFO(entry.path().string() << " --aov " << aov);
      REQUIRE(run(bin("ch01_ray_casting") + " --quiet --size 80x60 --threads 2 --aov " + aov +
                  " --stats " + stats + " " + entry.path().string()) == 0);
      const std::string json = slurp(stats);
      CHECK(json.find("\"nonfinite_samples\": 0") != std::string::npos);
      CHECK(json.find("\"effects\": []") != std::string::npos);
      CHECK(json.find("\"spp\": 1,") != std::string::npos);
    }
    ++scenes;
  }
  CHECK(scenes >= 5);
}
