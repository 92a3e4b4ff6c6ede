// Chapter 12, light tracing. Closed forms and an independent estimator, with standard errors from
// independent batches (a light path splats into several pixels, so pixels of one light-traced image
// are not independent; batches with different seeds are): the furnace (albedo 0.5, Le 0.5) gives 1
// and its K-truncations, inside a sphere and inside a box of two-sided polygons; an emitter seen
// directly has its radiance through a pinhole and through a thin lens, and its back is black;
// light tracing agrees with ch10 (path tracing with NEE and MIS) on the Cornell box over the image
// and per 8x8 block, and with ch10 and ch11 at the end of ize_corner's mirror tunnel and on its
// diffuse walls; 1 and 2 threads give the same bits; every scene renders finitely; orthographic
// cameras, POV light_sources, bad options and bad scenes exit 2 and write nothing.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "chapters/12_light_tracing/light_tracing.hpp"
#include "chapters/12_light_tracing/patch_flux.hpp"
#include "common/image/film.hpp"
#include "common/image/image_io.hpp"
#include "common/rng.hpp"
#include "common/scene/loader.hpp"
#include "tests/support/batches.hpp"
#include "tests/support/chapter_binary.hpp"

using namespace ris;
using namespace ris::ch12;

namespace {

using ris::test::batch_stats;
using ris::test::BatchStats;
using ris::test::bin;
using ris::test::region_mean;
using ris::test::run;
using ris::test::slurp;

// Two-sided threshold on z = difference / standard error, the standard error from 16 batches (a t
// statistic with 15 or more degrees of freedom: P(|t| > 5) < 2e-4 per check).
constexpr double kZ = 5.0;
constexpr int kBatches = 16;

Scene load_text(const std::string& text, int w, int h) {
  LoadOptions o;
  o.image_width = w;
  o.image_height = h;
  return load_scene_from_string(text, "test.pov", o);
}

// One light-traced image of the scene (paths_per_pixel light paths per pixel), in process.
Image light_trace(const Scene& scene, int w, int h, int max_depth, uint32_t paths_per_pixel, uint64_t seed,
                  int threads = 2, CameraConnectionMode mode = CameraConnectionMode::Vertex) {
  const World world(scene, 2);
  const Lights lights(scene, LightSamplingMode::Area);
  Film film(w, h, Film::Splats::Yes);
  const LightTracer tracer(world, lights, camera_rays(scene, w, h), max_depth, &film, mode);
  RenderSettings rs;
  rs.spp = paths_per_pixel;
  rs.threads = threads;
  rs.progress = false;
  rs.seed = seed;
  const RenderResult r = render(rs, film, std::cref(tracer));
  REQUIRE(r.nonfinite == 0);
  REQUIRE(film.nonfinite_splats() == 0);
  return light_tracing_image(film, r.samples);
}

// z-tests of the batches against `expected` over the whole image and over blocks of `block` pixels.
void check_against(const std::vector<Image>& batches, double expected, int block) {
  const int w = batches[0].width(), h = batches[0].height();
  auto z_of = [&](int x0, int y0, int x1, int y1) {
    std::vector<double> v;
    for (const Image& im : batches) v.push_back(region_mean(im, x0, y0, x1, y1, 0));
    const BatchStats s = batch_stats(v);
    INFO("mean " << s.mean << " +- " << s.se << " expected " << expected);
    REQUIRE(s.se > 0);
    return (s.mean - expected) / s.se;
  };
  CHECK(std::abs(z_of(0, 0, w, h)) < kZ);
  for (int y = 0; y + block <= h; y += block)
    for (int x = 0; x + block <= w; x += block) {
      INFO("block " << x << ", " << y);
      CHECK(std::abs(z_of(x, y, x + block, y + block)) < kZ);
    }
}

// The closed enclosures of albedo 0.5 and emission 0.5 (on both sides), the camera inside.
const char* const kCamera = "camera { location <0.2, -0.1, 0.3> look_at <1, 0.5, 2> angle 90 right x*4/3 }\n";
const char* const kFurnaceFinish = "texture { pigment { rgb 1 } finish { ambient 0 diffuse 0.5 emission 0.5 } }";

std::string sphere_furnace() {
  return std::string(kCamera) + "sphere { <0, 0, 0>, 2 " + kFurnaceFinish + " }\n";
}
std::string box_furnace() {  // six two-sided polygons (flat emitters, each side picked by the light)
  const char* faces[] = {
      "<-2,-2,-2>, <2,-2,-2>, <2,2,-2>, <-2,2,-2>", "<-2,-2,2>, <2,-2,2>, <2,2,2>, <-2,2,2>",
      "<-2,-2,-2>, <-2,2,-2>, <-2,2,2>, <-2,-2,2>", "<2,-2,-2>, <2,2,-2>, <2,2,2>, <2,-2,2>",
      "<-2,-2,-2>, <2,-2,-2>, <2,-2,2>, <-2,-2,2>", "<-2,2,-2>, <2,2,-2>, <2,2,2>, <-2,2,2>"};
  std::string s = kCamera;
  for (const char* f : faces) {
    const std::string first = std::string(f).substr(0, std::string(f).find('>') + 1);
    s += std::string("polygon { 5, ") + f + ", " + first + " " + kFurnaceFinish + " }\n";
  }
  return s;
}

// A RectLight of radiance 3 facing the camera, 3 x 3 at distance 3: larger than the view (2.2 x 1.6
// there) from every lens point of the tests' lenses.
std::string emitter_wall(const std::string& camera_extra, bool facing) {
  const std::string edges = facing ? "y*3, x*3" : "x*3, y*3";  // y x x = -z: toward the camera
  return "#include \"ris.inc\"\ncamera { location <0, 0, -2> look_at <0, 0, 0> angle 40 right x*4/3 " +
         camera_extra + " }\nRectLight(<0, 0, 1>, " + edges + ", 3)\n";
}

std::string scene_path(const std::string& name) { return std::string(RIS_SOURCE_DIR) + "/scenes/" + name; }

std::filesystem::path out_dir() {
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "ch12";
  std::filesystem::create_directories(dir);
  return dir;
}

// A pixel rectangle [x0, x1) x [y0, y1).
struct Region {
  int x0, y0, x1, y1;
};

// The whole w x h image and each of its bw x bh blocks (default: 32x24 and 8x8).
std::vector<Region> image_and_blocks(int w = 32, int h = 24, int bw = 8, int bh = 8) {
  std::vector<Region> r{{0, 0, w, h}};
  for (int y = 0; y + bh <= h; y += bh)
    for (int x = 0; x + bw <= w; x += bw) r.push_back({x, y, x + bw, y + bh});
  return r;
}

// Two sets of independent batches of the same image agree: per channel and region, the difference
// of the batch means is tested against the standard error of the difference, sqrt(se_a^2 +
// se_b^2), each from its own batches. A region black in every batch of both (e.g. the sky) must be
// black in both.
void check_agree(const std::vector<Image>& a, const std::vector<Image>& b, const std::string& what_a,
                 const std::string& what_b, const std::vector<Region>& regions) {
  for (int c = 0; c < 3; ++c)
    for (const Region& g : regions) {
      std::vector<double> va, vb;
      for (const Image& im : a) va.push_back(region_mean(im, g.x0, g.y0, g.x1, g.y1, c));
      for (const Image& im : b) vb.push_back(region_mean(im, g.x0, g.y0, g.x1, g.y1, c));
      const BatchStats sa = batch_stats(va), sb = batch_stats(vb);
      INFO("channel " << c << " region " << g.x0 << ", " << g.y0 << " - " << g.x1 << ", " << g.y1 << ": "
                      << what_a << " " << sa.mean << " +- " << sa.se << ", " << what_b << " " << sb.mean
                      << " +- " << sb.se);
      if (sa.se == 0 && sb.se == 0) {
        CHECK(sa.mean == sb.mean);
        continue;
      }
      CHECK(std::abs(sa.mean - sb.mean) / std::hypot(sa.se, sb.se) < kZ);
    }
}

Scene load_sized(const std::string& scene, int w, int h) {
  LoadOptions o;
  o.image_width = w;
  o.image_height = h;
  return load_scene(scene, o);
}

// kBatches renders of `scene` at w x h, with seeds 300, 301, ..., by a path-tracing binary
// (`path_tracer`: its name and options, e.g. "ch10_path_mis --max-depth 3").
std::vector<Image> path_traced_batches(const std::string& scene, int w, int h, const std::string& path_tracer,
                                       uint32_t spp) {
  const std::string program = path_tracer.substr(0, path_tracer.find(' '));
  REQUIRE(std::filesystem::exists(bin(program)));
  std::vector<Image> pt;
  // One file per process: CTest runs this file's test cases in parallel, in the same folder.
  const std::filesystem::path p = out_dir() / ("agree_pt_" + std::to_string(getpid()) + ".pfm");
  for (int b = 0; b < kBatches; ++b) {
    REQUIRE(run(bin(program) + path_tracer.substr(program.size()) + " --size " + std::to_string(w) + "x" +
                std::to_string(h) + " --threads 2 --quiet --seed " + std::to_string(300 + b) + " --spp " +
                std::to_string(spp) + " --out " + p.string() + " " + scene) == 0);
    pt.push_back(read_image(p.string()));
    REQUIRE(pt.back().width() == w);
  }
  std::filesystem::remove(p);
  return pt;
}

// kBatches light-traced images of `scene` (in process) with seeds 300, 301, ...
std::vector<Image> light_batches(const Scene& scene, int w, int h, int depth, uint32_t spp,
                                 CameraConnectionMode mode = CameraConnectionMode::Vertex) {
  std::vector<Image> lt;
  for (int b = 0; b < kBatches; ++b) lt.push_back(light_trace(scene, w, h, depth, spp, 300 + b, 2, mode));
  return lt;
}

// Light tracing (in process) and a path-tracing binary render `scene` at depth K, kBatches times
// each with different seeds, 32x24, compared per channel and region (check_agree).
void agree(const std::string& scene, int depth, uint32_t lt_spp, const std::string& path_tracer,
           uint32_t pt_spp, const std::vector<Region>& regions) {
  const int w = 32, h = 24;
  check_agree(light_batches(load_sized(scene, w, h), w, h, depth, lt_spp),
              path_traced_batches(scene, w, h, path_tracer, pt_spp), "light tracing",
              path_tracer.substr(0, path_tracer.find(' ')), regions);
}

void agree_with_ch10(const std::string& scene, int depth, uint32_t lt_spp, uint32_t pt_spp) {
  agree(scene, depth, lt_spp, "ch10_path_mis --max-depth " + std::to_string(depth), pt_spp,
        image_and_blocks());
}

// The flux through the orthographic camera's patch of `scene` (patch_flux.hpp) by gathering or by
// shooting, in process: w x h pixels, spp samples each.
PatchFlux patch_flux(const Scene& scene, bool gather, int w, int h, uint32_t spp, uint64_t seed) {
  const World world(scene, 2);
  const Lights lights(scene, LightSamplingMode::Area);
  Film film(w, h, gather ? Film::Splats::No : Film::Splats::Yes);
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = 2;
  rs.progress = false;
  rs.seed = seed;
  RenderResult r;
  if (gather) {
    const PatchGather sample{world, lights, camera_rays(scene, w, h)};
    r = render(rs, film, std::cref(sample));
  } else {
    const PatchShoot shoot(world, lights, camera_rays(scene, w, h), &film);
    r = render(rs, film, std::cref(shoot));
    REQUIRE(film.nonfinite_splats() == 0);
  }
  REQUIRE(r.nonfinite == 0);
  return patch_flux_of(film, gather ? sensor_patch(scene.camera).area : 1.0);
}

// The unit patch x, z in [-1/2, 1/2] (a x b with `size`) at y = 0 facing up, seen as an orthographic
// camera's rectangle, with `lights` above it.
std::string patch_scene(const std::string& lights, const std::string& size = "right x up z") {
  return "#include \"ris.inc\"\ncamera { orthographic location <0, 0, 0> look_at <0, 1, 0> direction y sky z " +
         size + " }\n" + lights + "\n";
}

}  // namespace

TEST_CASE("a light path starts with the power of the lights on average",
          "[unit][exercise][ch12][ex_emitted_power]") {
  // Light by power, point by area, cosine direction (Lights::sample_emission; a closed emitter's
  // side by the chapter, probability 1/2 each): E[emitted_power] = sum_l pmf_l Phi_l / pmf_l, the
  // lights' total power Phi. A one-sided RectLight of radiance Le and area A emits pi Le A, a
  // PointLight of intensity I 4 pi I, a SphereLight of radius R pi Le 4 pi R^2 on each side.
  const Scene scene = load_text(
      "#include \"ris.inc\"\nRectLight(<0, 0, 0>, x*2, z, 3)\nPointLight(<0, 3, 0>, 2)\n"
      "SphereLight(<3, 0, 0>, 0.5, 1)\n",
      4, 4);
  const Lights lights(scene, LightSamplingMode::Area);
  REQUIRE(lights.size() == 3);
  const double expected = kPiD * 3 * 2 + 4 * kPiD * 2 + 2 * kPiD * 4 * kPiD * 0.25;
  Pcg32 rng(12, 5);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  int points = 0;
  for (int k = 0; k < n; ++k) {
    EmissionSample e;
    if (!lights.sample_emission(rng.next_float(), Vec2(rng.next_float(), rng.next_float()),
                                Vec2(rng.next_float(), rng.next_float()), &e))
      continue;
    if (is_closed(lights.light(e.light))) choose_closed_side(rng.next_float(), &e);
    points += e.delta_position;
    const double power = emitted_power(e).g;
    sum += power;
    sum2 += power * power;
  }
  const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / (n - 1));
  INFO("mean " << mean << " se " << se << " expected " << expected << "; point-light samples "
               << points);
  REQUIRE(points > 0);
  CHECK(std::abs(mean - expected) < 4.5 * se);
  CHECK(se < 0.005 * expected);  // the test can fail: half a per cent of the value
}

TEST_CASE("the flux through a sensor patch by gathering and by shooting matches its closed forms",
          "[analytic][ch12]") {
  // The measuring equation with W_e = 1 on a patch (slide 16), the direct flux (patch_flux.hpp):
  //   a parallel Lambertian rectangle of radiance L, the patch's twin at distance c: pi L A F, F of
  //   Howell C-11 (docs/analytic-oracles.md § A.4: 0.199825 for unit squares at c = 1, 0.475576
  //   for 1 x 1.5 rectangles at c = 0.5);
  //   a point light of intensity I at height h over the patch's centre: I Omega, Omega the solid
  //   angle of the patch (§ A.10: 4 asin(1 / (1 + 4 h^2)) for the unit square, 2 pi / 3 at h =
  //   1/2, 0.805432 at h = 1).
  struct Case {
    std::string scene;
    double flux;
  };
  const double pi = 3.14159265358979323846;
  const std::vector<Case> cases = {
      {patch_scene("RectLight(<0, 1, 0>, x, z, 2)"), pi * 2 * 0.199825},
      {patch_scene("RectLight(<0, 0.5, 0>, x, z*1.5, 1)", "right x up z*1.5"), pi * 1.5 * 0.475576},
      {patch_scene("PointLight(<0, 0.5, 0>, 3)"), 3 * 2 * pi / 3},
      {patch_scene("PointLight(<0, 1, 0>, 1)"), 0.805432},
  };
  for (const Case& c : cases) {
    const Scene scene = load_text(c.scene, 8, 8);
    for (bool gather : {true, false}) {
      const PatchFlux f = patch_flux(scene, gather, 8, 8, gather ? 256 : 2048, 41);
      INFO(c.scene << (gather ? "gather" : "shoot") << ": " << f.flux.r << " +- " << f.std_error.r << ", closed form "
                   << c.flux);
      REQUIRE(f.std_error.r > 0);
      // The check values have 6 digits: their rounding (< 5e-7 relative) is far below the errors.
      CHECK(std::abs(f.flux.r - c.flux) < 5 * f.std_error.r);
    }
  }
  // An occluder between the light and the patch, for which no closed form is written here: gathering
  // and shooting still agree (a particle stopped by the box must not land).
  const Scene shadowed = load_text(patch_scene("RectLight(<0, 1, 0>, x, z, 2)\nPointLight(<0.1, 0.7, 0>, 1)\n"
                                               "box { <-0.3, 0.3, -0.2>, <0.2, 0.35, 0.4> pigment { rgb 0 } }"),
                                   8, 8);
  const PatchFlux g = patch_flux(shadowed, true, 8, 8, 256, 42), s = patch_flux(shadowed, false, 8, 8, 2048, 43);
  INFO("shadowed: gather " << g.flux.r << " +- " << g.std_error.r << ", shoot " << s.flux.r << " +- " << s.std_error.r);
  CHECK(std::abs(g.flux.r - s.flux.r) < 5 * std::hypot(g.std_error.r, s.std_error.r));
  const PatchFlux open = patch_flux(load_text(patch_scene("RectLight(<0, 1, 0>, x, z, 2)\nPointLight(<0.1, 0.7, 0>, 1)"),
                                              8, 8), true, 8, 8, 256, 44);
  CHECK(open.flux.r - g.flux.r > 5 * std::hypot(open.std_error.r, g.std_error.r));
}

TEST_CASE("the light-traced furnace gives Le over 1 minus r and its truncations",
          "[analytic][exercise][ch12]") {
  // docs/analytic-oracles.md § A.5: Le (1 + r + ... + r^K) with Le = r = 0.5: K = 0, 1, 32 -> 0.5,
  // 0.75, 1.
  const int w = 16, h = 12;
  for (const std::string& text : {sphere_furnace(), box_furnace()}) {
    const Scene scene = load_text(text, w, h);
    for (const auto& [depth, expected] : {std::pair{0, 0.5}, std::pair{1, 0.75}, std::pair{32, 1.0}}) {
      std::vector<Image> batches;
      for (int b = 0; b < kBatches; ++b) batches.push_back(light_trace(scene, w, h, depth, 8, 100 + b));
      INFO((text == sphere_furnace() ? "sphere" : "box") << " furnace, K = " << depth);
      check_against(batches, expected, 4);
    }
  }
}

TEST_CASE("an emitter seen directly has its radiance through a pinhole and a thin lens",
          "[analytic][exercise][ch12][ex_camera_importance]") {
  // Depth 0 only: the emitter's points connected to the camera (what camera_importance weighs),
  // without the power a longer light path starts with (emitted_power).
  const int w = 16, h = 12;
  for (const std::string extra : {"", "aperture 0.4 focal_point <0, 0, 1>", "aperture 1 focal_point <0, 0, 5>"}) {
    const Scene scene = load_text(emitter_wall(extra, true), w, h);
    REQUIRE(scene.camera.has_lens() == !extra.empty());
    std::vector<Image> batches;
    for (int b = 0; b < kBatches; ++b) batches.push_back(light_trace(scene, w, h, 0, 16, 200 + b));
    INFO("camera extras: " << extra);
    check_against(batches, 3.0, 4);
  }
  // The back of a one-sided RectLight emits nothing: exactly black.
  const Scene back = load_text(emitter_wall("", false), w, h);
  CHECK(region_mean(light_trace(back, w, h, 0, 4, 1), 0, 0, w, h, 0) == 0.0);
}

TEST_CASE("the back of a one-sided RectLight stays black at every depth", "[analytic][ch12]") {
  const int w = 16, h = 12;
  const Scene back = load_text(emitter_wall("", false), w, h);
  for (int depth : {1, 4}) CHECK(region_mean(light_trace(back, w, h, depth, 4, 1), 0, 0, w, h, 0) == 0.0);
}

TEST_CASE("light tracing and ch10 agree on the Cornell box over the image and per 8x8 block",
          "[analytic][ch12]") {
  agree_with_ch10(scene_path("cornell_box.pov"), 3, 32, 8);
}

TEST_CASE("light tracing and ch10 agree through a thin lens with a point light on dof.pov",
          "[analytic][ch12]") {
  agree_with_ch10(scene_path("dof.pov"), 2, 32, 4);
}

TEST_CASE("photons that hit the lens see an emitter's radiance and agree with vertex connection and ch10",
          "[analytic][ch12]") {
  // --camera-connection lens-hit (slide 28: measure "only when photons hit the measurement
  // device"). An emitter wall of radiance 3 seen directly through two lenses: W_e alone turns the
  // particles that cross the aperture into the radiance 3 (a wrong lens area or cos^4 fails it).
  const int w = 16, h = 12;
  for (const std::string extra : {"aperture 0.4 focal_point <0, 0, 1>", "aperture 1 focal_point <0, 0, 5>"}) {
    INFO("camera extras: " << extra);
    check_against(light_batches(load_text(emitter_wall(extra, true), w, h), w, h, 0, 1024,
                                CameraConnectionMode::LensHit),
                  3.0, 4);
  }
  // The furnace (albedo 0.5, Le 0.5) through a lens: K = 0, 1, 32 scattering events give 0.5,
  // 0.75 and 1: the segment after the K-th event counts, the one after it does not.
  std::string furnace = sphere_furnace();
  furnace.replace(furnace.find("right x*4/3"), 11, "right x*4/3 aperture 0.6 focal_point <1, 0.5, 2>");
  const Scene lens_furnace = load_text(furnace, w, h);
  REQUIRE(lens_furnace.camera.has_lens());
  for (const auto& [depth, expected] : {std::pair{0, 0.5}, std::pair{1, 0.75}, std::pair{32, 1.0}}) {
    INFO("furnace, K = " << depth);
    check_against(light_batches(lens_furnace, w, h, depth, 256, CameraConnectionMode::LensHit), expected, 4);
  }
  // dof.pov (a point light, diffuse spheres on a floor, the lens of radius 0.2) at K = 2: lens hits
  // against vertex connection and against ch10, over the image and per 8x6 block.
  const std::string dof = scene_path("dof.pov");
  const Scene scene = load_sized(dof, w, h);
  const std::vector<Image> lens = light_batches(scene, w, h, 2, 2048, CameraConnectionMode::LensHit);
  check_agree(lens, light_batches(scene, w, h, 2, 32), "lens hits", "vertex connection",
              image_and_blocks(w, h, 8, 6));
  check_agree(lens, path_traced_batches(dof, w, h, "ch10_path_mis --max-depth 2", 16), "lens hits", "ch10",
              image_and_blocks(w, h, 8, 6));
}

TEST_CASE("light tracing ch10 and ch11 agree on ize_corner at the tunnel's end and where the camera sees diffuse walls",
          "[analytic][ch12]") {
  // Ize's scene (ch11's experiment): the end of the mirror tunnel is lit only through mirror chains;
  // light tracing reaches it from the light and connects it to the camera, which sees it directly
  // (pixels 10-12 x 15-17 at 32x24), while a path tracer reaches it from the camera. Mirror-seen
  // pixels are left out (a camera -> mirror -> ... path cannot be connected): the 8x8 blocks that
  // hold part of the tunnel's mouth (pixels 7-15 x 12-20). Depth 64 for both, far beyond the
  // chains that carry the light (the bias of depth 10 there is -50%); ch11 with the throughput
  // roulette of its experiment's reference. Measured standard errors at the tunnel's end: 1.3-2 %
  // for each; ch10 at depth 10 fails there in every channel (41 % low, z = 14-21).
  std::vector<Region> regions{{10, 15, 13, 18}};
  for (const Region& b : image_and_blocks())
    if (b.x1 - b.x0 == 8 && !(b.x0 < 16 && b.y1 > 12)) regions.push_back(b);
  REQUIRE(regions.size() == 9);
  agree(scene_path("ize_corner.pov"), 64, 64, "ch10_path_mis --max-depth 64", 32, regions);
  agree(scene_path("ize_corner.pov"), 64, 64, "ch11_russian_roulette --rr throughput --rr-start 4 --max-depth 64",
        32, regions);
}

TEST_CASE("light tracing and ch10 agree under shading normals of smooth triangles", "[analytic][ch12]") {
  // The floor's interpolated normals lean up to ~17 degrees off its geometric normal: without
  // Veach's adjoint correction (1997, 5.3) the light-traced floor is off by |n_s . w| / |n_g . w|.
  const std::filesystem::path scene = out_dir() / "smooth_floor.pov";
  write_bytes_atomically(
      scene.string(),
      "#include \"ris.inc\"\n"
      "camera { location <0, 1, -3.9> look_at <0, 0.6, 0> right x*4/3 angle 40 }\n"
      "RectLight(<0, 1.99, 0>, x*0.5, z*0.5, 25)\n"
      "#declare W = texture { pigment { rgb 0.7 } finish { ambient 0 diffuse 1 } }\n"
      "smooth_triangle { <-1,0,-1>, <0.3,1,0>, <1,0,-1>, <-0.2,1,0.1>, <1,0,1>, <0,1,-0.3> texture { W } }\n"
      "smooth_triangle { <-1,0,-1>, <0.3,1,0>, <1,0,1>, <0,1,-0.3>, <-1,0,1>, <0.2,1,0.3> texture { W } }\n"
      "polygon { 5, <-1,2,-1>, <1,2,-1>, <1,2,1>, <-1,2,1>, <-1,2,-1> texture { W } }\n"
      "polygon { 5, <-1,0,1>, <1,0,1>, <1,2,1>, <-1,2,1>, <-1,0,1> texture { W } }\n"
      "polygon { 5, <-1,0,-1>, <-1,0,1>, <-1,2,1>, <-1,2,-1>, <-1,0,-1> texture { W } }\n"
      "polygon { 5, <1,0,-1>, <1,0,1>, <1,2,1>, <1,2,-1>, <1,0,-1> texture { W } }\n");
  agree_with_ch10(scene.string(), 2, 32, 8);
}

TEST_CASE("ch12 images are bit-identical for 1 and 2 threads", "[unit][ch12]") {
  const std::filesystem::path dir = out_dir();
  for (const char* name : {"cornell_box.pov", "dof.pov", "motion_blur.pov", "furnace.pov"}) {
    std::string bytes[2];
    for (int t = 1; t <= 2; ++t) {
      const std::filesystem::path out = dir / ("threads" + std::to_string(t) + ".pfm");
      REQUIRE(run(bin("ch12_light_tracing") + " --size 24x18 --spp 4 --quiet --threads " + std::to_string(t) +
                  " --out " + out.string() + " " + scene_path(name)) == 0);
      bytes[t - 1] = slurp(out.string());
    }
    INFO(name);
    REQUIRE(!bytes[0].empty());
    CHECK(bytes[0] == bytes[1]);
  }
}

TEST_CASE("the ch12 binary renders every scene it supports with no nonfinite sample", "[stability][ch12]") {
  const std::filesystem::path dir = out_dir();
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(RIS_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".pov") continue;
    const std::string stem = entry.path().stem().string();
    const Scene scene = load_scene(entry.path().string());
    const bool supported = scene.camera.projection == CameraDesc::Projection::Perspective && scene.pov_lights.empty();
    const std::filesystem::path stats = dir / (stem + ".json");
    std::filesystem::remove(stats);
    INFO(stem);
    const int status = run(bin("ch12_light_tracing") + " --spp 2 --size 16x12 --threads 2 --quiet --stats " +
                           stats.string() + " " + entry.path().string());
    if (!supported) {
      CHECK(status == 2);
      CHECK(!std::filesystem::exists(stats));
      continue;
    }
    ++scenes;
    REQUIRE(status == 0);
    const std::string json = slurp(stats.string());
    CHECK(json.find("\"program\": \"ch12_light_tracing\"") != std::string::npos);
    CHECK(json.find("\"nonfinite_samples\": 0") != std::string::npos);
    CHECK(json.find("\"light_paths\": 384") != std::string::npos);
    CHECK(json.find("\"spp_equivalent\": 2") != std::string::npos);
  }
  CHECK(scenes >= 8);
}

TEST_CASE("the ch12 binary rejects orthographic cameras POV light_sources and bad input with exit 2",
          "[unit][ch12]") {
  const std::filesystem::path dir = out_dir();
  const std::filesystem::path png = dir / "bad.png", stats = dir / "bad.json";
  auto write = [&](const std::string& name, const std::string& text) {
    const std::filesystem::path p = dir / name;
    write_bytes_atomically(p.string(), text);
    return p.string();
  };
  const std::string ortho = write("ortho.pov", "#include \"ris.inc\"\ncamera { orthographic location <0,0,-2> "
                                               "look_at <0,0,0> }\nRectLight(<0,0,1>, x*2, y*2, 3)\n");
  const std::string pov_light = write("pov_light.pov", "camera { location <0,0,-2> look_at <0,0,0> }\n"
                                                       "light_source { <0, 1, -1> color rgb 1 }\n"
                                                       "plane { z, 1 pigment { rgb 1 } }\n");
  const std::string broken = write("broken.pov", "camera { location <0,0,-2> look_at <0,0,0> \nsphere { 0, 1 }\n");
  const std::string good = scene_path("cornell_box.pov"), patch = scene_path("sensor_patch.pov");
  const std::string out = " --spp 1 --size 8x8 --quiet --out " + png.string() + " --stats " + stats.string() + " ";
  const std::string ch12 = bin("ch12_light_tracing");
  for (const std::string& cmd : {ch12 + out + ortho, ch12 + out + pov_light, ch12 + out + broken,
                                 ch12 + " --max-depth -1" + out + good, ch12 + " --max-depth x" + out + good,
                                 ch12 + " --size 0x8" + out + good, ch12 + " --bogus" + out + good,
                                 ch12 + out + (dir / "missing.pov").string(),
                                 ch12 + " --camera-connection lens-hit" + out + good,
                                 ch12 + " --camera-connection lens" + out + scene_path("dof.pov"),
                                 ch12 + " --patch-flux gather" + out + good, ch12 + " --patch-flux bogus" + out + patch,
                                 ch12 + " --patch-flux shoot --max-depth 2" + out + patch,
                                 ch12 + " --patch-flux gather --camera-connection vertex" + out + patch}) {
    std::filesystem::remove(png);
    std::filesystem::remove(stats);
    INFO(cmd);
    CHECK(run(cmd) == 2);
    CHECK(!std::filesystem::exists(png));
    CHECK(!std::filesystem::exists(stats));
  }
  CHECK(run(ch12 + out + good) == 0);
  CHECK(std::filesystem::exists(png));
  CHECK(run(ch12 + " --camera-connection lens-hit" + out + scene_path("dof.pov")) == 0);
  CHECK(slurp(stats.string()).find("\"camera_connection\": \"lens-hit\"") != std::string::npos);
  for (const char* estimator : {"gather", "shoot"}) {
    INFO(estimator);
    REQUIRE(run(ch12 + " --patch-flux " + estimator + out + patch) == 0);
    const std::string json = slurp(stats.string());
    CHECK(json.find("\"patch_flux\": \"" + std::string(estimator) + "\"") != std::string::npos);
    CHECK(json.find("\"flux_std_error\"") != std::string::npos);
    CHECK(json.find("\"patch_area\": 1") != std::string::npos);
  }
}
