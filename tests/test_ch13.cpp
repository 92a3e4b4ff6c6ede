// Chapter 13, bidirectional path tracing. A light subpath splats into many pixels (t = 1), so the
// pixels of one image are not independent: every statistical check takes its standard error from
// independent batches (renders with different seeds) and Student's t (tests/support/batches), and
// each test case is one family at level 0.01 (Sidak over its checks). Closed forms: the furnace
// and its truncations at K = 0, 1, 3, 32 and under roulette, the floor under a square emitter per
// block (every heuristic, and the complete strategies alone). Independent estimators: ch10 (and
// ch12 where it applies) on every scene of scenes/ per block. Identities: the MIS weights of every
// strategy of random paths sum to 1 for every heuristic; the weighted strategy images sum to the
// full image; a complete strategy alone agrees with its row of weighted strategies. Then the
// binary: 1 and 2 threads give the same bits, every scene renders finitely, bad input exits 2.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "chapters/10_path_mis/path_mis.hpp"
#include "chapters/12_light_tracing/light_tracing.hpp"
#include "chapters/13_bidirectional/bidirectional.hpp"
#include "common/image/film.hpp"
#include "common/image/image_io.hpp"
#include "common/scene/loader.hpp"
#include "tests/support/batches.hpp"
#include "tests/support/chapter_binary.hpp"
#include "tests/support/chi2.hpp"

using namespace ris;
using namespace ris::ch13;

namespace {

using ris::test::batch_stats;
using ris::test::BatchStats;
using ris::test::bin;
using ris::test::region_mean;
using ris::test::run;
using ris::test::slurp;

constexpr int kBatches = 16;

const MisParams kHeuristics[] = {{Heuristic::Balance, 2.0f, 0.1f},
                                 {Heuristic::Power, 2.0f, 0.1f},
                                 {Heuristic::Cutoff, 2.0f, 0.3f},
                                 {Heuristic::Maximum, 2.0f, 0.1f}};

std::string scene_path(const std::string& name) {
  return std::string(RIS_SOURCE_DIR) + "/scenes/" + name;
}

LoadOptions size_options(int w, int h) {
  LoadOptions o;
  o.image_width = w;
  o.image_height = h;
  return o;
}
Scene load_text(const std::string& text, int w, int h) {
  return load_scene_from_string(text, "test.pov", size_options(w, h));
}

std::filesystem::path out_dir() {
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "ch13";
  std::filesystem::create_directories(dir);
  return dir;
}

Options no_roulette(int max_depth, const MisParams& mis = {}) {
  Options o;
  o.max_depth = max_depth;
  o.mis = mis;
  o.roulette.mode = RouletteMode::None;
  return o;
}

// One bidirectional image in process (splats included), and optionally its strategy images.
Image render_bdpt(const Scene& scene, const World& world, const Lights& lights, const Options& o,
                  uint32_t spp, uint64_t seed, StrategyImages* images = nullptr,
                  uint64_t* samples = nullptr) {
  const int w = scene.image_width, h = scene.image_height;
  Film film(w, h, Film::Splats::Yes);
  const Bidirectional tracer(world, lights, camera_rays(scene, w, h), o, &film, images, 2);
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = 2;
  rs.progress = false;
  rs.seed = seed;
  const RenderResult r = render(rs, film, std::cref(tracer));
  REQUIRE(r.nonfinite == 0);
  REQUIRE(film.nonfinite_splats() == 0);
  if (samples) *samples = r.samples;
  return film_image(film, r.samples);
}

// kBatches images with seeds base + b.
std::vector<Image> bdpt_batches(const Scene& scene, const Options& o, uint32_t spp, uint64_t base,
                                LightSamplingMode mode = LightSamplingMode::SolidAngle) {
  const World world(scene, 2);
  const Lights lights(scene, mode);
  std::vector<Image> images;
  for (int b = 0; b < kBatches; ++b)
    images.push_back(render_bdpt(scene, world, lights, o, spp, base + b));
  return images;
}

BatchStats region_stats(const std::vector<Image>& batches, int x0, int y0, int x1, int y1, int c) {
  std::vector<double> v;
  for (const Image& im : batches) v.push_back(region_mean(im, x0, y0, x1, y1, c));
  return batch_stats(v);
}

// A batch mean against an exact value by Student's t. An estimator without variance (its standard
// error below float precision of the value: the maximum heuristic in the sphere furnace gives every
// path to strategies that are exact there) must hit the value to float precision instead.
ris::test::WelchTest mean_test(const BatchStats& a, double expected) {
  if (a.se > 1e-6 * std::abs(expected)) return ris::test::t_test(a, expected);
  ris::test::WelchTest t;
  t.t = (a.mean - expected) / (1e-6 * std::abs(expected));
  t.p = std::abs(a.mean - expected) <= 1e-5 * std::abs(expected) ? 1.0 : 0.0;
  return t;
}

// A test case's statistical checks as one family: every p-value must reach the Sidak level of
// 0.01 over the family's size. Each check says what it compared.
class Family {
 public:
  void add(const std::string& what, const ris::test::WelchTest& t) { checks_.push_back({what, t}); }
  void check() const {
    REQUIRE(!checks_.empty());
    const double level = ris::test::sidak_level(0.01, static_cast<int>(checks_.size()));
    int failed = 0;
    for (const auto& [what, t] : checks_) {
      INFO(what << ": t " << t.t << " dof " << t.dof << " p " << t.p << " level " << level);
      CHECK(t.p >= level);
      failed += t.p < level;
    }
    INFO(checks_.size() << " checks, " << failed << " below level " << level);
    CHECK(failed == 0);
  }
  size_t size() const { return checks_.size(); }

 private:
  std::vector<std::pair<std::string, ris::test::WelchTest>> checks_;
};

// Blocks of size bw x bh tiling the image, and the whole image.
template <typename F>
void for_regions(int w, int h, int bw, int bh, F f) {
  f(0, 0, w, h);
  for (int y = 0; y + bh <= h; y += bh)
    for (int x = 0; x + bw <= w; x += bw) f(x, y, x + bw, y + bh);
}

std::string region_name(int x0, int y0, int x1, int y1) {
  std::ostringstream s;
  s << "[" << x0 << "," << x1 << ")x[" << y0 << "," << y1 << ")";
  return s.str();
}

// --- random paths for the weight identity ------------------------------------------------------

// The light walk's vertices along x_0 .. x_{s-1}, where x_j = z[n-1-j] is a camera walk's path read
// from its light end x_0 (an emitter): the step functions of the light walk (subpaths.hpp) with the
// directions of the given path, so every pdf is the one the light walk would have computed.
std::vector<Vertex> replay_light_subpath(const Lights& lights, const Vertex& x0, const Vertex* z,
                                         int n, int s) {
  std::vector<Vertex> y(static_cast<size_t>(std::max(s, 1)));
  EmissionSample e;
  e.p = x0.p();
  e.n = x0.ng();
  e.light = x0.light;
  e.Le = lights.light(x0.light).le;
  e.delta_position = lights.light(x0.light).is_delta();
  e.pdf_area = emission_pdf_area(lights, x0.light);
  y[0] = light_vertex(lights, e, x0.ng(), 0.0f);
  for (int j = 1; j < s; ++j) {
    Vertex& prev = y[static_cast<size_t>(j - 1)];
    // The walk left prev toward x_j through the lobe the path takes there.
    if (prev.kind == Vertex::Kind::Surface) prev.delta = z[n - j].delta;
    y[static_cast<size_t>(j)] = surface_vertex(z[n - 1 - j].sh, prev, Rgb(1.0f), lights);
    link(j >= 2 ? &y[static_cast<size_t>(j - 2)] : nullptr, prev, y[static_cast<size_t>(j)], lights,
         FilmPlane{});
    if (j == 1) y[1].pdf_nee = nee_density(lights, y[0].light, y[0].p(), y[0].ng(), y[1].receiver);
  }
  return y;
}

// The sum over strategies s = 0 .. n-1 of the MIS weights of the path x_0 = x0 (a light point),
// x_1 .. x_{n-1} = z[n-2] .. z[0] (a camera walk's vertices; when x0 is z[n-1] itself the path is
// the camera walk's own). A strategy whose join would end on a delta vertex of the path is
// skipped (it cannot make the path). *possible counts the strategies weighed.
double weight_sum(const MisParams& mis, const Lights& lights, const CameraDesc& cam,
                  const Vertex& x0, const Vertex* z, int n, int* possible, std::string* detail) {
  const FilmPlane plane = film_plane(cam);
  WeightScratch w(n + 1);
  std::vector<Vertex> zc(z, z + n);  // the camera subpath; x0 in place of z[n-1]
  zc[static_cast<size_t>(n - 1)] = x0;
  double sum = 0;
  *possible = 0;
  for (int s = 0; s < n; ++s) {
    const int t = n - s;
    const bool light_end_delta = s >= 2 && zc[static_cast<size_t>(n - s)].delta;
    const bool camera_end_delta = s >= 1 && t >= 2 && zc[static_cast<size_t>(t - 1)].delta;
    if (light_end_delta || camera_end_delta) continue;
    float weight = 0.0f;
    if (s == 0) {
      if (x0.kind != Vertex::Kind::Surface) continue;  // a point light is never hit
      weight = path_weight(mis, nullptr, 0, zc.data(), t, emitter_hit_pdfs(lights, zc.data(), t),
                           light_end(lights, x0.light), w);
    } else {
      std::vector<Vertex> y = replay_light_subpath(lights, x0, zc.data(), n, s);
      if (s == 1 && t >= 2) {
        LightSample ls;
        ls.p = x0.p();
        ls.n = x0.kind == Vertex::Kind::Surface ? x0.ng() : Vec3(0.0f);
        ls.light = x0.light;
        ls.delta = lights.light(x0.light).is_delta();
        y[0] = nee_vertex(lights, ls);
      }
      Vertex lens = camera_vertex(cam, plane, cam.location, 0.0f);
      const Vertex* camera = t == 1 ? &lens : zc.data();
      weight = path_weight(mis, y.data(), s, camera, t,
                           connection_pdfs(lights, plane, y.data(), s, camera, t),
                           light_end(lights, x0.light), w);
    }
    ++*possible;
    sum += weight;
    *detail += " (" + std::to_string(s) + "," + std::to_string(t) + ")=" + std::to_string(weight);
    if (std::getenv("RIS_DEBUG_Q")) {
      double qs = 0;
      for (int i = 0; i < n; ++i) qs += w.q[static_cast<size_t>(i)];
      *detail += " q:";
      for (int i = 0; i < n; ++i) *detail += " " + std::to_string(w.q[static_cast<size_t>(i)] / qs);
      *detail += "\n";
    }
  }
  return sum;
}

// A closed box of emitting walls (two-sided polygons) of several materials, a mirror wall among
// them, a glass ball, a SphereLight and a PointLight inside.
std::string weight_test_scene() {
  const char* faces[] = {
      "<-2,-2,-2>, <2,-2,-2>, <2,2,-2>, <-2,2,-2>", "<-2,-2,2>, <2,-2,2>, <2,2,2>, <-2,2,2>",
      "<-2,-2,-2>, <-2,2,-2>, <-2,2,2>, <-2,-2,2>", "<2,-2,-2>, <2,2,-2>, <2,2,2>, <2,-2,2>",
      "<-2,-2,-2>, <2,-2,-2>, <2,-2,2>, <-2,-2,2>", "<-2,2,-2>, <2,2,-2>, <2,2,2>, <-2,2,2>"};
  const char* finishes[] = {
      "pigment { rgb 0.6 } finish { ambient 0 diffuse 1 emission 0.5 }",
      "pigment { rgb 1 } finish { ambient 0 diffuse 0.2 reflection 0.7 emission 0.3 }",
      "pigment { rgb <0.7, 0.3, 0.2> } finish { ambient 0 diffuse 0.5 phong 0.4 phong_size 30 "
      "emission 0.4 }",
      "pigment { rgb 0.5 } finish { ambient 0 diffuse 1 emission 1 }",
      "pigment { rgb 0.4 } finish { ambient 0 diffuse 0.6 phong 0.3 phong_size 400 emission 0.2 }",
      "pigment { rgb 0.5 } finish { ambient 0 diffuse 1 emission 0.5 }"};
  std::string s =
      "#include \"ris.inc\"\ncamera { location <0.2, -0.1, -1.5> look_at <0, 0, 1> angle 80 right "
      "x*4/3 }\n"
      "SphereLight(<-1, 1, 0.5>, 0.3, 4)\nPointLight(<1, -1, 0>, 2)\n"
      "sphere { <0.6, 0.4, 0.8>, 0.5 texture { pigment { rgbf 1 } finish { ambient 0 diffuse 0 "
      "reflection { 0, 1 "
      "fresnel on } } } interior { ior 1.5 } }\n";
  for (int i = 0; i < 6; ++i) {
    const std::string f = faces[i];
    const std::string first = f.substr(0, f.find('>') + 1);
    s += "polygon { 5, " + f + ", " + first + " texture { " + finishes[i] + " } }\n";
  }
  return s;
}

// A floor of smooth triangles whose normals lean ~17 degrees off the geometric normal in a box
// (ch12's test scene): the light subpath's shading-normal correction (Veach 1997, 5.3) and the
// join's cosines matter there.
std::string smooth_floor_scene() {
  return "#include \"ris.inc\"\n"
         "camera { location <0, 1, -3.9> look_at <0, 0.6, 0> right x*4/3 angle 40 }\n"
         "RectLight(<0, 1.99, 0>, x*0.5, z*0.5, 25)\n"
         "#declare W = texture { pigment { rgb 0.7 } finish { ambient 0 diffuse 1 } }\n"
         "smooth_triangle { <-1,0,-1>, <0.3,1,0>, <1,0,-1>, <-0.2,1,0.1>, <1,0,1>, <0,1,-0.3> "
         "texture { W } }\n"
         "smooth_triangle { <-1,0,-1>, <0.3,1,0>, <1,0,1>, <0,1,-0.3>, <-1,0,1>, <0.2,1,0.3> "
         "texture { W } }\n"
         "polygon { 5, <-1,2,-1>, <1,2,-1>, <1,2,1>, <-1,2,1>, <-1,2,-1> texture { W } }\n"
         "polygon { 5, <-1,0,1>, <1,0,1>, <1,2,1>, <-1,2,1>, <-1,0,1> texture { W } }\n"
         "polygon { 5, <-1,0,-1>, <-1,0,1>, <-1,2,1>, <-1,2,-1>, <-1,0,-1> texture { W } }\n"
         "polygon { 5, <1,0,-1>, <1,0,1>, <1,2,1>, <1,2,-1>, <1,0,-1> texture { W } }\n";
}

// --- the floor under a square emitter ----------------------------------------------------------

// docs/analytic-oracles.md § A.3: the form factor from a point under the corner of an a x b
// rectangle at height c (odd in a and in b, so rectangles not above the point follow by
// superposition).
double f_corner(double a, double b, double c) {
  const double x = a / c, y = b / c;
  return (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
          y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y))) /
         (2 * kPiD);
}
// From the floor point (px, pz) to the a x b rectangle centred above the origin at height c.
double f_rectangle(double px, double pz, double a, double b, double c) {
  double f = 0;
  for (double sx : {-1.0, 1.0})
    for (double sz : {-1.0, 1.0}) f += f_corner(a / 2 + sx * px, b / 2 + sz * pz, c);
  return f;
}

}  // namespace

TEST_CASE("Student's t two-sided p-values match the tables", "[unit][ch13]") {
  CHECK(ris::test::student_t_two_sided(2.228, 10) == Approx(0.05).epsilon(1e-3));
  CHECK(ris::test::student_t_two_sided(2.750, 30) == Approx(0.01).epsilon(2e-3));
  CHECK(ris::test::student_t_two_sided(1.0, 1) == Approx(0.5).epsilon(1e-9));  // Cauchy
  CHECK(ris::test::student_t_two_sided(0.0, 5) == Approx(1.0));
  CHECK(ris::test::student_t_two_sided(1.959964, 1e7) ==
        Approx(0.05).epsilon(1e-4));  // normal limit
}

TEST_CASE("the MIS weights of every strategy of random paths sum to one for every heuristic",
          "[unit][exercise][ch13][ex_mis_weight]") {
  // Random camera walks in a box whose walls all emit: every vertex z_k closes a path x_0 = z_k,
  // ..., x_{n-1} = z_0 that all n strategies may have made. Each strategy's weight is computed as
  // the renderer does it, from the subpaths the two walks would have left (the light subpath
  // replayed along the path with the light walk's own step functions) and the densities its join
  // recomputes; the same path with the PointLight as x_0 has no strategy 0. Tolerance: float
  // rounding of the same densities evaluated from different directions.
  const int w = 16, h = 12;
  const Scene scene = load_text(weight_test_scene(), w, h);
  const World world(scene, 2);
  int point_light = -1;
  for (LightSamplingMode mode : {LightSamplingMode::SolidAngle, LightSamplingMode::Area}) {
    const Lights lights(scene, mode);
    for (size_t i = 0; i < lights.size(); ++i)
      if (lights.light(static_cast<int>(i)).kind == Light::Kind::Point)
        point_light = static_cast<int>(i);
    REQUIRE(point_light >= 0);
    Vertex point;
    point.kind = Vertex::Kind::Light;
    point.sh.hit.p = lights.light(point_light).position;
    point.sh.hit.ng = Vec3(0.0f);
    point.light = point_light;
    point.delta = true;
    const Walks walks{world, lights, RouletteParams{RouletteMode::None}};
    std::vector<Vertex> z(8);
    int paths = 0, with_choice = 0, with_delta = 0;
    double worst = 0;
    for (uint32_t i = 0; i < 600; ++i) {
      Sampler sampler(SamplerKind::Random, 1, 1234);
      sampler.start_pixel_sample(i % w, (i / w) % h, i);
      const Vec2 film_pos = Vec2(static_cast<float>(i % w), static_cast<float>((i / w) % h)) +
                            sampler.get_2d(SampleUse::Pixel);
      uint64_t rays = 0;
      const Ray ray = generate_ray(scene.camera, w, h, film_pos, Vec2(0.5f), 0.0f);
      const int nz = walks.camera_walk(scene.camera, ray, 8, z.data(), sampler, &rays);
      for (int k = 1; k < nz; ++k) {
        for (const bool to_point : {false, true}) {
          if (!to_point && z[static_cast<size_t>(k)].light < 0)
            continue;  // (the glass ball emits nothing)
          const int n = to_point ? k + 2 : k + 1;
          const Vertex& x0 = to_point ? point : z[static_cast<size_t>(k)];
          std::vector<Vertex> path(z.begin(), z.begin() + n - 1);
          path.push_back(x0);
          for (const MisParams& mis : kHeuristics) {
            int possible = 0;
            std::string detail;
            const double sum =
                weight_sum(mis, lights, scene.camera, x0, path.data(), n, &possible, &detail);
            if (possible == 0) continue;
            std::string deltas;
            for (int j = 0; j < n; ++j)
              deltas += path[static_cast<size_t>(n - 1 - j)].delta ? "D" : ".";
            float shortest = kInfinity;
            for (int j = 0; j + 1 < n; ++j)
              shortest = std::min(shortest, glm::length(path[static_cast<size_t>(j + 1)].p() -
                                                        path[static_cast<size_t>(j)].p()));
            deltas += " shortest edge " + std::to_string(shortest);
            INFO(heuristic_name(mis.heuristic)
                 << " path of " << n << " vertices (delta x_0..: " << deltas
                 << "), to the point light " << to_point << ", weights" << detail);
            CHECK(sum == Approx(1.0).margin(1e-5));
            worst = std::max(worst, std::abs(sum - 1));
            ++paths;
            with_choice += possible > 1;
          }
          for (int j = 1; j < n - 1; ++j) with_delta += path[static_cast<size_t>(j)].delta;
        }
      }
    }
    INFO(paths << " path weightings, largest |sum - 1| " << worst << ", " << with_choice
               << " with more than one strategy, " << with_delta << " delta vertices");
    CHECK(with_choice > 2000);
    CHECK(with_delta > 50);
  }
}

TEST_CASE("the emission densities match what sample_emission draws for every kind of light",
          "[unit][ch13]") {
  // A one-sided RectLight, a two-sided emissive triangle, a SphereLight and an emissive box
  // (closed: the side is chosen by choose_closed_side), a PointLight.
  const Scene scene = load_text(
      "#include \"ris.inc\"\ncamera { location <0, 0, -5> look_at <0, 0, 0> }\n"
      "RectLight(<0, 2, 0>, x, z*0.5, 3)\nSphereLight(<2, 0, 0>, 0.5, 2)\n"
      "PointLight(<-2, 0, 0>, 5)\n"
      "triangle { <0,0,1>, <1,0,1>, <0,1,1> pigment { rgb 1 } finish { emission 2 } }\n"
      "box { <-1,-1,3>, <0,0,4> pigment { rgb 1 } finish { emission 1 } }\n",
      8, 8);
  const Lights lights(scene, LightSamplingMode::Area);
  REQUIRE(lights.size() == 5);
  Pcg32 rng(7, 3);
  int kinds_seen[8] = {};
  for (int i = 0; i < 4000; ++i) {
    const Vec2 u_pos(rng.next_float(), rng.next_float()), u_dir(rng.next_float(), rng.next_float());
    EmissionSample e;
    REQUIRE(lights.sample_emission(rng.next_float(), u_pos, u_dir, &e));
    const Vec3 n_light = e.n;
    const Light& l = lights.light(e.light);
    if (is_closed(l)) choose_closed_side(rng.next_float(), &e);
    ++kinds_seen[static_cast<int>(l.kind)];
    INFO("light " << e.light << " kind " << static_cast<int>(l.kind));
    CHECK(emission_pdf_area(lights, e.light) == Approx(e.pdf_area).epsilon(1e-6));
    CHECK(emission_pdf_dir(l, n_light, e.dir) == Approx(e.pdf_sa_dir).epsilon(1e-5));
  }
  for (Light::Kind k : {Light::Kind::Parallelogram, Light::Kind::Sphere, Light::Kind::Point,
                        Light::Kind::Triangle, Light::Kind::Box})
    CHECK(kinds_seen[static_cast<int>(k)] > 50);
  // A one-sided light emits nothing behind: no density there.
  const int rect = 0;
  REQUIRE(lights.light(rect).kind == Light::Kind::Parallelogram);
  CHECK(emission_pdf_dir(lights.light(rect), lights.light(rect).n, -lights.light(rect).n) == 0.0f);
}

TEST_CASE("the furnace gives Le times the truncated series at K 0 1 3 32 and under roulette",
          "[analytic][exercise][ch13][ex_mis_weight]") {
  // docs/analytic-oracles.md § A.5: albedo r = 0.5 and Le everywhere, camera inside: Le (1 + r +
  // ... + r^K). Inside the sphere of scenes/furnace.pov (Le 1) and a box of six two-sided emissive
  // polygons (Le 0.5); roulette (throughput, and constant q = 0.7 > r^2) with the cap at 1000.
  const int w = 8, h = 6;
  Family family;
  const std::string box = [] {
    const char* faces[] = {
        "<-2,-2,-2>, <2,-2,-2>, <2,2,-2>, <-2,2,-2>", "<-2,-2,2>, <2,-2,2>, <2,2,2>, <-2,2,2>",
        "<-2,-2,-2>, <-2,2,-2>, <-2,2,2>, <-2,-2,2>", "<2,-2,-2>, <2,2,-2>, <2,2,2>, <2,-2,2>",
        "<-2,-2,-2>, <2,-2,-2>, <2,-2,2>, <-2,-2,2>", "<-2,2,-2>, <2,2,-2>, <2,2,2>, <-2,2,2>"};
    std::string s =
        "camera { location <0.2, -0.1, 0.3> look_at <1, 0.5, 2> angle 90 right x*4/3 }\n";
    for (const char* f : faces) {
      const std::string first = std::string(f).substr(0, std::string(f).find('>') + 1);
      s += std::string("polygon { 5, ") + f + ", " + first +
           " texture { pigment { rgb 1 } finish { ambient 0 diffuse 0.5 emission 0.5 } } }\n";
    }
    return s;
  }();
  struct Case {
    std::string name;
    Scene scene;
    double le;
  };
  std::vector<Case> cases;
  cases.push_back({"sphere", load_scene(scene_path("furnace.pov"), size_options(w, h)), 1.0});
  cases.push_back({"box", load_text(box, w, h), 0.5});
  uint64_t seed = 100;
  for (const Case& c : cases) {
    // next_term: Le r^(K+1), what one more scattering event adds (0: none to tell apart).
    auto check = [&](const std::string& what, const Options& o, double expected, double next_term) {
      const std::vector<Image> batches = bdpt_batches(c.scene, o, 4, seed += kBatches);
      for_regions(w, h, w / 2, h / 2, [&](int x0, int y0, int x1, int y1) {
        family.add(c.name + " " + what + " " + region_name(x0, y0, x1, y1),
                   mean_test(region_stats(batches, x0, y0, x1, y1, 0), expected));
      });
      // It can fail: the image tells K from K + 1 scattering events.
      if (next_term > 0)
        CHECK(std::abs(region_stats(batches, 0, 0, w, h, 0).mean - expected) < 0.5 * next_term);
    };
    for (int k : {0, 1, 3, 32}) {
      const double next = k < 32 ? c.le * std::pow(0.5, k + 1) : 0.0;
      check("K " + std::to_string(k), no_roulette(k), c.le * (2 - std::pow(0.5, k)), next);
    }
    Options rr;
    rr.max_depth = 1000;
    check("throughput roulette", rr, 2 * c.le, 0);
    rr.roulette = {RouletteMode::Constant, 0.3f, 0.01f, 1};
    check("constant roulette", rr, 2 * c.le, 0);
    for (const MisParams& mis : kHeuristics)
      check(std::string(heuristic_name(mis.heuristic)) + " K 3", no_roulette(3, mis), c.le * 1.875,
            c.le / 16);
  }
  family.check();
}

TEST_CASE("the floor under a square emitter matches Lambert's closed form per block",
          "[analytic][ch13]") {
  // A Lambertian floor (albedo 0.5) under a 1 x 2 RectLight of Le 10 at height 1, facing down; a
  // pinhole at height 0.5 looks straight down, so every pixel sees a rectangle of the floor
  // uniformly and its value is rho Le F averaged over that rectangle (F: the rectangle's form
  // factor, docs/analytic-oracles.md § A.3, by 4 x 4 Gauss points per pixel). The light reflects
  // nothing, so K = 1 and K = 3 give the same. Every heuristic, and each complete strategy of paths
  // of 3 vertices alone, unweighted: (0, 3) path tracing, (1, 2) next-event estimation, (2, 1)
  // light tracing.
  const int w = 16, h = 12;
  Scene scene = load_text(
      "#include \"ris.inc\"\nRectLight(<0, 1, 0>, x, 2*z, 10)\n"
      "plane { y, 0 texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } } }\n",
      w, h);
  scene.camera =
      make_look_at_camera(Vec3(0.0f, 0.5f, 0.0f), Vec3(0.0f), Vec3(0, 0, 1), 130.0f, 4.0f / 3.0f);
  // The floor point of film position (u, v): the ray location + s (D + fu R + fv U) at y = 0.
  const CameraDesc& cam = scene.camera;
  auto floor_point = [&](double u, double v) {
    const DVec3 d =
        DVec3(cam.direction) + (u / w - 0.5) * DVec3(cam.right) + (0.5 - v / h) * DVec3(cam.up);
    return DVec3(cam.location) + d * (-static_cast<double>(cam.location.y) / d.y);
  };
  const double gauss[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                           0.8611363115940526};
  const double gauss_w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                             0.3478548451374538};
  Image expected(w, h);
  for (int py = 0; py < h; ++py)
    for (int px = 0; px < w; ++px) {
      double sum = 0;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          const DVec3 p = floor_point(px + 0.5 + 0.5 * gauss[i], py + 0.5 + 0.5 * gauss[j]);
          sum += 0.25 * gauss_w[i] * gauss_w[j] * 0.5 * 10 * f_rectangle(p.x, p.z, 1, 2, 1);
        }
      expected.at(px, py) = Rgb(static_cast<float>(sum));
    }
  Family family;
  uint64_t seed = 500;
  // It can fail: `off` more light (2 % for MIS, 10 % for a strategy alone) is far outside.
  auto check = [&](const std::string& what, const Options& o, uint32_t spp, double off) {
    const std::vector<Image> batches = bdpt_batches(scene, o, spp, seed += kBatches);
    for_regions(w, h, 4, 4, [&](int x0, int y0, int x1, int y1) {
      family.add(what + " " + region_name(x0, y0, x1, y1),
                 mean_test(region_stats(batches, x0, y0, x1, y1, 0),
                           region_mean(expected, x0, y0, x1, y1, 0)));
    });
    const BatchStats all = region_stats(batches, 0, 0, w, h, 0);
    INFO(what);
    CHECK(ris::test::t_test(all, (1 + off) * region_mean(expected, 0, 0, w, h, 0)).p < 1e-6);
  };
  for (const MisParams& mis : kHeuristics)
    for (int k : {1, 3})
      check(std::string(heuristic_name(mis.heuristic)) + " K " + std::to_string(k),
            no_roulette(k, mis), 16, 0.02);
  for (const auto& [s, t] : {std::pair{0, 3}, std::pair{1, 2}, std::pair{2, 1}}) {
    Options o = no_roulette(1);
    o.only_s = s;
    o.only_t = t;
    check("strategy (" + std::to_string(s) + ", " + std::to_string(t) + ") alone", o,
          s == 0 ? 64 : 8, 0.1);
  }
  family.check();
}

TEST_CASE("every complete strategy alone agrees with its row of weighted strategies",
          "[analytic][ch13]") {
  // Paths of n = 2 .. 5 vertices (K = 3) in the Cornell box and in a box whose floor has smooth
  // triangles (diffuse, one area light): every strategy (s, t) can make every path of its length,
  // so unweighted it estimates the same image as the sum of the n weighted strategies of that
  // length (Veach 1997, Fig. 10.3). Per batch the difference of the two images from the same
  // render, per 8 x 8 block. Where a light subpath bounces off the smooth floor, the strategies
  // that use it alone show a wrong shading-normal correction.
  const int w = 32, h = 24;
  Family family;
  const Options o = no_roulette(3);
  for (const bool smooth : {false, true}) {
    const Scene scene = smooth ? load_text(smooth_floor_scene(), w, h)
                               : load_scene(scene_path("cornell_box.pov"), size_options(w, h));
    const World world(scene, 2);
    const Lights lights(scene, LightSamplingMode::SolidAngle);
    struct Strategy {
      int s, t;
      std::vector<std::vector<double>> diff;  // per region, per batch
    };
    std::vector<Strategy> strategies;
    for (int n = 2; n <= 5; ++n)
      for (int s = 0; s < n; ++s) strategies.push_back({s, n - s, {}});
    std::vector<std::array<int, 4>> regions;
    for_regions(w, h, 8, 8, [&](int x0, int y0, int x1, int y1) {
      regions.push_back({x0, y0, x1, y1});
    });
    for (Strategy& st : strategies) st.diff.resize(regions.size());
    for (int b = 0; b < kBatches; ++b) {
      StrategyImages images(w, h, 3);
      uint64_t samples = 0;
      render_bdpt(scene, world, lights, o, 8, 900 + b, &images, &samples);
      for (Strategy& st : strategies) {
        const int n = st.s + st.t;
        Image row(w, h);
        for (int s = 0; s < n; ++s) {
          const Image part = film_image(images.weighted(s, n - s), samples);
          for (size_t i = 0; i < row.pixel_count(); ++i) row.pixels()[i] += part.pixels()[i];
        }
        const Image alone = film_image(images.unweighted(st.s, st.t), samples);
        for (size_t r = 0; r < regions.size(); ++r) {
          const auto& [x0, y0, x1, y1] = regions[r];
          double d = 0;
          for (int c = 0; c < 3; ++c)
            d += region_mean(alone, x0, y0, x1, y1, c) - region_mean(row, x0, y0, x1, y1, c);
          st.diff[r].push_back(d);
        }
      }
    }
    for (const Strategy& st : strategies)
      for (size_t r = 0; r < regions.size(); ++r) {
        const auto& [x0, y0, x1, y1] = regions[r];
        family.add(std::string(smooth ? "smooth floor" : "Cornell box") + " (" +
                       std::to_string(st.s) + ", " + std::to_string(st.t) + ") " +
                       region_name(x0, y0, x1, y1),
                   ris::test::t_test(batch_stats(st.diff[r]), 0.0));
      }
  }
  family.check();
}

TEST_CASE(
    "the light subpath's strategies alone agree with next-event estimation under shading normals",
    "[analytic][ch13]") {
  // On the floor of smooth triangles the light subpath's throughput takes Veach's correction for
  // shading normals (1997, 5.3); without it light tracing (2, 1) and (3, 1) on the floor are off
  // by about 3 % per 8 x 8 block. Next-event estimation alone, (1, 2) and (1, 3), never uses a
  // light subpath: per block, channel 0, the two agree by Welch's t.
  const int w = 32, h = 24;
  const Scene scene = load_text(smooth_floor_scene(), w, h);
  Family family;
  uint64_t seed = 4000;
  for (const auto& [light_side, camera_side] : {std::pair{2, 1}, std::pair{3, 1}}) {
    const int n = light_side + camera_side;
    auto alone = [&](int s, int t) {
      Options o = no_roulette(n - 2);
      o.only_s = s;
      o.only_t = t;
      return bdpt_batches(scene, o, 64, seed += kBatches);
    };
    const std::vector<Image> light = alone(light_side, camera_side), nee = alone(1, n - 1);
    for_regions(w, h, 8, 8, [&](int x0, int y0, int x1, int y1) {
      family.add("(" + std::to_string(light_side) + ", " + std::to_string(camera_side) +
                     ") vs (1, " + std::to_string(n - 1) + ") " + region_name(x0, y0, x1, y1),
                 ris::test::welch_test(region_stats(light, x0, y0, x1, y1, 0),
                                       region_stats(nee, x0, y0, x1, y1, 0)));
    });
  }
  family.check();
}

namespace {

// A scene with the lights no scene of scenes/ has: a POV light_source with a jittered area_light
// (delta lightlets, no emission to shoot from: next-event estimation alone reaches them), an
// infinite emissive plane (no light at all: the camera walk alone finds it), a PointLight and a
// glossy SphereLight-lit floor seen through a thin lens.
std::string every_light_scene() {
  return "#include \"ris.inc\"\n"
         "camera { location <0, 1.5, -4> look_at <0, 0.5, 0> angle 50 right x*4/3 aperture 0.2 "
         "focal_point <0, 0.5, 0> }\n"
         "light_source { <1, 3, -1> color rgb 0.6 area_light x*0.5, z*0.5, 3, 3 jitter }\n"
         "PointLight(<-1.5, 2, 0>, 3)\nSphereLight(<0.5, 1.5, 1>, 0.2, 20)\n"
         "plane { z, 3 texture { pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 0.3 } } "
         "}\n"
         "plane { y, 0 texture { pigment { rgb 0.6 } finish { ambient 0 diffuse 0.8 phong 0.3 "
         "phong_size 60 } } }\n"
         "sphere { <-0.5, 0.5, 0.3>, 0.5 texture { pigment { rgb <0.8, 0.4, 0.3> } finish { "
         "ambient 0 diffuse 1 } } }\n";
}

// Per region and channel, ch10's estimate from the per-pixel variances of one film (its pixels
// are independent), as a BatchStats with as many degrees of freedom as samples.
BatchStats film_region_stats(const Film& film, int x0, int y0, int x1, int y1, int c) {
  double mean = 0, var = 0;
  uint64_t samples = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const auto& st = film.pixel(x, y).stats;
      mean += st.mean[c];
      var += st.variance_of_mean()[c];
      samples += st.count;
    }
  const double n = static_cast<double>(x1 - x0) * (y1 - y0);
  BatchStats b;
  b.mean = mean / n;
  b.se = std::sqrt(var) / n;
  b.batches = static_cast<int>(std::min<uint64_t>(samples, 1u << 30));
  return b;
}

}  // namespace

TEST_CASE(
    "bidirectional path tracing agrees with ch10 on every scene and with ch12 where it applies",
    "[analytic][ch13]") {
  // Every scene of scenes/, and two of this file: every kind of light, smooth triangles.
  // K = 3 everywhere. Per channel, over the image and 4 blocks: ch13's batch means against ch10's
  // film (its pixels are independent) and against ch12's batch means (light tracing: scenes with
  // a perspective camera, emitters to shoot from, no mirror or glass, which light tracing cannot
  // see directly, and no lobe sharper than n = 1000), by Welch's t.
  const int w = 24, h = 18, k = 3;
  std::vector<std::pair<std::string, Scene>> scenes;
  for (const std::string& file : ris::test::scene_files())
    scenes.emplace_back(std::filesystem::path(file).stem().string(),
                        load_scene(file, size_options(w, h)));
  scenes.emplace_back("every_light", load_text(every_light_scene(), w, h));
  scenes.emplace_back("smooth_floor", load_text(smooth_floor_scene(), w, h));
  REQUIRE(scenes.size() >= 13);
  Family family;
  int with_ch12 = 0;
  for (const auto& [name, scene] : scenes) {
    const World world(scene, 2);
    const Lights lights(scene, LightSamplingMode::SolidAngle);
    const std::vector<Image> bdpt = bdpt_batches(scene, no_roulette(k), 2, 2000);
    Film film(w, h);
    const ch10::PathMis pt{world, lights, camera_rays(scene, w, h), k, MisParams{}};
    RenderSettings rs;
    rs.spp = 256;
    rs.threads = 2;
    rs.progress = false;
    rs.seed = 77;
    REQUIRE(render(rs, film, std::cref(pt)).nonfinite == 0);
    // Light tracing lands in the highlight of a sharp lobe rarely and then splats a huge value
    // (ch12's README: veach_mis, n = 79998): its batch means there miss a heavy tail.
    bool sharp_lobe = false;
    for (const Material& m : scene.materials)
      sharp_lobe = sharp_lobe || (m.phong_ks > 0 && m.phong_n > 1000);
    const bool ch12_applies = scene.camera.projection == CameraDesc::Projection::Perspective &&
                              scene.pov_lights.empty() && lights.unsampled_emitters() == 0 &&
                              !lights.empty() && !scene.effects.specular && !sharp_lobe;
    std::vector<Image> lt;
    if (ch12_applies) {
      ++with_ch12;
      const Lights area(scene, LightSamplingMode::Area);
      for (int b = 0; b < kBatches; ++b) {
        Film f(w, h, Film::Splats::Yes);
        const ch12::LightTracer tracer(world, area, camera_rays(scene, w, h), k, &f);
        RenderSettings ls = rs;
        ls.spp = 8;
        ls.seed = 3000 + b;
        const RenderResult r = render(ls, f, std::cref(tracer));
        REQUIRE(r.nonfinite == 0);
        lt.push_back(ch12::light_tracing_image(f, r.samples));
      }
    }
    for (int c = 0; c < 3; ++c)
      for_regions(w, h, w / 2, h / 2, [&](int x0, int y0, int x1, int y1) {
        const std::string where =
            name + " channel " + std::to_string(c) + " " + region_name(x0, y0, x1, y1);
        const BatchStats b = region_stats(bdpt, x0, y0, x1, y1, c);
        family.add(where + " vs ch10",
                   ris::test::welch_test(b, film_region_stats(film, x0, y0, x1, y1, c)));
        if (ch12_applies)
          family.add(where + " vs ch12",
                     ris::test::welch_test(b, region_stats(lt, x0, y0, x1, y1, c)));
      });
  }
  CHECK(with_ch12 >= 5);
  family.check();
}

TEST_CASE("the weighted strategy images sum to the full image", "[unit][ch13]") {
  // --strategies-out writes every strategy's weighted and unweighted image: the weighted ones add
  // up to the --out image (to float rounding of the sums), on scenes with a thin lens and a point
  // light (dof), glass and a mirror (glass), an orthographic camera (orthogonal_plates).
  const std::filesystem::path dir = out_dir();
  for (const char* name : {"cornell_box.pov", "dof.pov", "glass.pov", "orthogonal_plates.pov"}) {
    INFO(name);
    const std::filesystem::path strategies = dir / "strategies", full = dir / "full.pfm";
    std::filesystem::remove_all(strategies);
    REQUIRE(run(bin("ch13_bidirectional") + " --size 20x15 --spp 4 --max-depth 3 --quiet --out " +
                full.string() + " --strategies-out " + strategies.string() + " " +
                scene_path(name)) == 0);
    const Image image = read_image(full.string());
    Image sum(image.width(), image.height());
    int files = 0;
    for (int n = 2; n <= 5; ++n)
      for (int s = 0; s < n; ++s) {
        const std::string stem =
            (strategies / ("s" + std::to_string(s) + "_t" + std::to_string(n - s))).string();
        const Image part = read_image(stem + ".pfm");
        REQUIRE(part.width() == image.width());
        REQUIRE(std::filesystem::exists(stem + "_unweighted.pfm"));
        REQUIRE(std::filesystem::exists(stem + ".png"));
        for (size_t i = 0; i < sum.pixel_count(); ++i) sum.pixels()[i] += part.pixels()[i];
        ++files;
      }
    CHECK(files == 14);
    double worst = 0, total = 0;
    for (size_t i = 0; i < sum.pixel_count(); ++i)
      for (int c = 0; c < 3; ++c) {
        worst = std::max(worst,
                         static_cast<double>(std::abs(sum.pixels()[i][c] - image.pixels()[i][c])) /
                             (1e-3 + std::abs(image.pixels()[i][c])));
        total += image.pixels()[i][c];
      }
    INFO("largest relative difference " << worst);
    CHECK(worst < 1e-4);
    CHECK(total > 0);
  }
  // Too deep for two films per strategy, or together with --strategy: exit 2, nothing written.
  const std::filesystem::path strategies = dir / "strategies_bad";
  std::filesystem::remove_all(strategies);
  CHECK(run(bin("ch13_bidirectional") + " --size 8x6 --spp 1 --max-depth 5 --strategies-out " +
            strategies.string() + " " + scene_path("cornell_box.pov")) == 2);
  CHECK(run(bin("ch13_bidirectional") +
            " --size 8x6 --spp 1 --max-depth 3 --strategy 1,2 --strategies-out " +
            strategies.string() + " " + scene_path("cornell_box.pov")) == 2);
  CHECK(!std::filesystem::exists(strategies));
}

TEST_CASE("ch13 images are bit-identical for 1 and 2 threads", "[unit][ch13]") {
  const std::filesystem::path dir = out_dir();
  for (const char* name : {"cornell_box.pov", "dof.pov", "motion_blur.pov", "glass.pov"}) {
    std::string bytes[2];
    for (int t = 1; t <= 2; ++t) {
      const std::filesystem::path out = dir / ("threads" + std::to_string(t) + ".pfm");
      REQUIRE(run(bin("ch13_bidirectional") +
                  " --size 24x18 --spp 2 --max-depth 6 --quiet --threads " + std::to_string(t) +
                  " --out " + out.string() + " " + scene_path(name)) == 0);
      bytes[t - 1] = slurp(out.string());
    }
    INFO(name);
    REQUIRE(!bytes[0].empty());
    CHECK(bytes[0] == bytes[1]);
  }
}

TEST_CASE("the ch13 binary renders every scene finitely and rejects bad input with exit 2",
          "[stability][ch13]") {
  const std::filesystem::path dir = out_dir();
  const std::vector<std::string> scenes = ris::test::scene_files();
  for (const std::string& scene : scenes) {
    const std::filesystem::path stats =
        dir / (std::filesystem::path(scene).stem().string() + ".json");
    std::filesystem::remove(stats);
    INFO(scene);
    REQUIRE(run(bin("ch13_bidirectional") +
                " --spp 2 --size 16x12 --threads 2 --quiet --heuristic balance --stats " +
                stats.string() + " " + scene) == 0);
    const std::string json = slurp(stats.string());
    CHECK(json.find("\"program\": \"ch13_bidirectional\"") != std::string::npos);
    CHECK(json.find("\"nonfinite_samples\": 0") != std::string::npos);
    CHECK(json.find("\"heuristic\": \"balance\"") != std::string::npos);
    CHECK(json.find("\"strategies\": \"all\"") != std::string::npos);
  }
  CHECK(scenes.size() >= 11);
  const ris::test::BadInputRuns bad = ris::test::run_bad_inputs(
      "ch13_bidirectional", dir.string(),
      "camera { location <0,0,-2> look_at <0,0,0> \nsphere { 0, 1 }\n",
      scene_path("cornell_box.pov"),
      {"--max-depth -1", "--max-depth 2000", "--heuristic median", "--rr efficiency",
       "--strategy 1", "--strategy 1,0", "--strategy -1,2", "--strategy 1,2,3",
       "--strategy 3,3 --max-depth 3", "--beta 0", "--size 0x8", "--bogus"});
  for (int status : bad.exit_statuses) CHECK(status == 2);
  CHECK(bad.files_written == 0);
}
