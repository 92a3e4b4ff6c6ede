// Chapter 11, Russian roulette: the survival probabilities and the decision, every mode unbiased in
// the furnace (scenes/furnace.pov: albedo r = 0.5, Le = 1, L = Le / (1 - r) = 2) by a z-test with
// the film's standard error, `none` at depth K giving the truncated sum Le (1 + r + ... + r^K), the
// variance of constant roulette measured against its exact distribution (finite in the limit only
// when q > r^2, docs/analytic-oracles.md § A.6), the efficiency threshold's formula,
// --variance-out against the spread of two seeds, 1/2-thread bit-identity, bad input, and every
// scene rendered with no nonfinite sample.
//
// The furnace runs in both light-sampling modes: a receiver lies on the emitting sphere, where
// sampling the light from hit.p instead of the shadow ray's offset origin let rounding judge it
// outside the sphere (1.504 instead of 1.5 at K = 1 by solid angle).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "chapters/11_russian_roulette/efficiency_roulette.hpp"
#include "chapters/11_russian_roulette/path_rr.hpp"
#include "common/image/film.hpp"
#include "common/image/image_io.hpp"
#include "common/roulette/roulette.hpp"
#include "common/scene/loader.hpp"
#include "tests/support/chapter_binary.hpp"

using namespace ris;
using namespace ris::ch11;

namespace {

using ris::test::bin;
using ris::test::run;
using ris::test::slurp;

constexpr double kRho = 0.5;  // the furnace's albedo (Le = 1)

struct Furnace {
  Scene scene;
  Lights lights;
  World world;
  explicit Furnace(int w = 32, int h = 24, LightSamplingMode mode = LightSamplingMode::Area)
      : scene(load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/furnace.pov", {w, h, {}})),
        lights(scene, mode),
        world(scene, 2) {}
  PathTracerRR tracer(const RouletteParams& rp, int max_depth, int w = 32, int h = 24) const {
    return PathTracerRR{world, lights, fixed_camera_rays(scene.camera, w, h), max_depth, rp};
  }
};

RouletteParams params(RouletteMode mode, float kill_p = 0.3f) {
  RouletteParams rp;
  rp.mode = mode;
  rp.kill_p = kill_p;
  return rp;
}

// Renders `tracer` (with the efficiency pilot when its mode asks for one) into film.
RenderResult render_furnace(PathTracerRR tracer, Film& film, uint32_t spp, int threads = 2) {
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = threads;
  rs.progress = false;
  rs.seed = 5;
  EfficiencyMap map;
  if (tracer.roulette.mode == RouletteMode::Efficiency) {
    RenderResult pilot;
    map = run_efficiency_pilot(tracer, rs, 4, &pilot);
    REQUIRE(pilot.nonfinite == 0);
    tracer.efficiency = &map;
  }
  return render(rs, film, std::cref(tracer));
}

// The image mean and its standard error from the film's per-pixel variance of the mean.
struct MeanSe {
  double mean = 0, se = 0;
};
MeanSe film_mean(const Film& film) {
  double sum = 0, var = 0;
  const double n = static_cast<double>(film.width()) * film.height();
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      sum += film.pixel(x, y).stats.mean.x;
      var += film.pixel(x, y).stats.variance_of_mean().x;
    }
  return {sum / n, std::sqrt(var) / n};
}

// The exact distribution of one furnace sample under constant roulette q with the cap K when
// the path tracer has no lights to sample (BSDF sampling only: docs/analytic-oracles.md § A.6's
// model). Every bounce multiplies the throughput by exactly rho (cosine sampling of a Lambertian
// surface), a survivor's by w = rho / q, and every vertex shows Le = 1: M survivals (M = m < K with
// probability q^m (1 - q), M = K with q^K) give L(m) = 1 + w + ... + w^m.
struct Moments {
  double mean = 0, var = 0, m4 = 0;
};
Moments constant_roulette_moments(double q, int K) {
  const double w = kRho / q;
  std::vector<double> p, L;
  double sum = 0;
  for (int m = 0; m <= K; ++m) {
    sum += std::pow(w, m);
    p.push_back(m < K ? std::pow(q, m) * (1 - q) : std::pow(q, K));
    L.push_back(sum);
  }
  Moments mo;
  for (size_t i = 0; i < p.size(); ++i) mo.mean += p[i] * L[i];
  for (size_t i = 0; i < p.size(); ++i) {
    mo.var += p[i] * std::pow(L[i] - mo.mean, 2);
    mo.m4 += p[i] * std::pow(L[i] - mo.mean, 4);
  }
  return mo;
}

double truncated_sum(int K) {
  double s = 0;
  for (int k = 0; k <= K; ++k) s += std::pow(kRho, k);
  return s;
}

// n furnace samples of `tracer` in this process (the red channel): their sample variance.
double sample_variance(const PathTracerRR& tracer, int n) {
  ThreadContext ctx(SamplerKind::Random, 1, 17, 0);
  Welford<double> variance;
  const int w = tracer.camera.width, h = tracer.camera.height;
  for (int i = 0; i < n; ++i) {
    const int px = i % w, py = (i / w) % h;
    ctx.sampler.start_pixel_sample(px, py, static_cast<uint32_t>(i / (w * h)));
    variance.add(tracer(px, py, ctx).r);
  }
  return variance.variance();
}

}  // namespace

TEST_CASE("survival probabilities of every mode and the roulette decision",
          "[unit][ch11][exercise][ex_roulette_decision]") {
  DecisionPoint d;
  d.vertex = 3;
  d.beta = 0.004f;
  d.albedo = 0.6f;
  d.delta = 0.02f;
  CHECK(survival_probability(params(RouletteMode::None), d) == 1.0f);
  CHECK(survival_probability(params(RouletteMode::Constant, 0.3f), d) == Approx(0.7f));
  CHECK(survival_probability(params(RouletteMode::Albedo), d) == Approx(0.6f));
  CHECK(survival_probability(params(RouletteMode::Throughput), d) == Approx(0.4f));
  CHECK(survival_probability(params(RouletteMode::Efficiency), d) == Approx(0.2f));
  d.beta = 1e-9f;  // never below the floor: no continuation is dropped for certain
  CHECK(survival_probability(params(RouletteMode::Throughput), d) == kMinSurvival);
  d.delta = 0.0f;  // the pilot saw no variance: nothing is killed
  CHECK(survival_probability(params(RouletteMode::Efficiency), d) == 1.0f);
  RouletteParams late = params(RouletteMode::Constant);
  late.start_vertex = 4;
  CHECK(survival_probability(late, d) == 1.0f);
  // albedo takes the channel mean of the albedo, albedo-max its largest channel (SmallVCM's
  // continuation probability), at most 1.
  const Rgb tinted(0.2f, 0.7f, 0.3f);
  d.albedo = roulette_albedo(RouletteMode::Albedo, tinted);
  CHECK(survival_probability(params(RouletteMode::Albedo), d) == Approx(0.4f));
  d.albedo = roulette_albedo(RouletteMode::AlbedoMax, tinted);
  CHECK(survival_probability(params(RouletteMode::AlbedoMax), d) == Approx(0.7f));
  d.albedo = roulette_albedo(RouletteMode::AlbedoMax, Rgb(0.9f, 1.3f, 0.1f));
  CHECK(survival_probability(params(RouletteMode::AlbedoMax), d) == 1.0f);
  CHECK(survival_known_before_sampling(RouletteMode::AlbedoMax));
  CHECK_FALSE(survival_known_before_sampling(RouletteMode::Throughput));
  CHECK_FALSE(survival_known_before_sampling(RouletteMode::Efficiency));

  Rgb beta(0.2f, 0.4f, 0.8f);
  CHECK(play_roulette(0.25f, 0.1f, &beta));
  CHECK(beta.r == Approx(0.8f));
  CHECK(beta.b == Approx(3.2f));
  CHECK_FALSE(play_roulette(0.25f, 0.25f, &beta));
  CHECK_FALSE(play_roulette(0.25f, 0.9f, &beta));
  Rgb one(1.0f);
  CHECK(play_roulette(1.0f, 0.999f, &one));
  CHECK(one.g == 1.0f);
  // The survival rate is q: 1e5 decisions at q = 0.3, a binomial z-test.
  Pcg32 rng(3, 4);
  int survived = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    Rgb b(1.0f);
    survived += play_roulette(0.3f, rng.next_float(), &b);
  }
  CHECK(std::abs(survived - 0.3 * n) < 5 * std::sqrt(n * 0.3 * 0.7));
}

// Tagged with the second exercise: the efficiency mode's pilot needs both regions.
TEST_CASE("every roulette mode is unbiased in the furnace: Le over 1 minus r = 2",
          "[analytic][ch11][exercise][ex_efficiency_threshold]") {
  for (LightSamplingMode light_mode : {LightSamplingMode::Area, LightSamplingMode::SolidAngle}) {
  const Furnace f(32, 24, light_mode);
  for (RouletteMode mode : {RouletteMode::Constant, RouletteMode::Albedo, RouletteMode::AlbedoMax,
                            RouletteMode::Throughput, RouletteMode::Efficiency}) {
    for (float kill_p : {0.3f, 0.7f}) {
      if (mode != RouletteMode::Constant && kill_p != 0.3f) continue;
      INFO(roulette_mode_name(mode) << " kill_p " << kill_p
                                    << (light_mode == LightSamplingMode::Area ? " area" : " solid angle"));
      Film film(32, 24);
      const RenderResult r = render_furnace(f.tracer(params(mode, kill_p), 1000), film, 128);
      REQUIRE(r.nonfinite == 0);
      const MeanSe m = film_mean(film);
      INFO("mean " << m.mean << " se " << m.se);
      CHECK(m.se > 0);
      CHECK(std::abs(m.mean - 2.0) < 5 * m.se);
    }
  }
  }
}

TEST_CASE("the survival probability in the MIS pdf keeps the furnace unbiased with every heuristic",
          "[analytic][ch11]") {
  // SmallVCM's estimator: q p_bsdf is the BSDF strategy's pdf both in the light sample's weight and
  // in the weight of the emission its ray finds. In the furnace q = 0.5 and area sampling's pdf is
  // the cosine pdf, so w_light = 2/3 and w_bsdf = 1/3 under the balance heuristic: a q in only one
  // of the two weights (sum 7/6 or 5/6 where both strategies meet) shows as a bias of about 6 %.
  const Furnace f;
  for (RouletteMode mode : {RouletteMode::Constant, RouletteMode::AlbedoMax})
    for (Heuristic h : {Heuristic::Balance, Heuristic::Power}) {
      INFO(roulette_mode_name(mode) << " " << heuristic_name(h));
      RouletteParams rp = params(mode, 0.5f);
      rp.survival_in_mis = true;
      PathTracerRR tracer = f.tracer(rp, 1000);
      tracer.mis.heuristic = h;
      Film film(32, 24);
      const RenderResult r = render_furnace(tracer, film, 128);
      REQUIRE(r.nonfinite == 0);
      const MeanSe m = film_mean(film);
      INFO("mean " << m.mean << " se " << m.se);
      CHECK(m.se > 0);
      CHECK(std::abs(m.mean - 2.0) < 5 * m.se);
    }
}

TEST_CASE("efficiency roulette that kills hard stays unbiased in the furnace",
          "[analytic][ch11][exercise][ex_roulette_decision]") {
  // In the furnace the pilot sees little variance and delta comes out small (few kills), so the
  // test above checks little of the weights: here delta is set so that q = beta / delta kills from
  // the first bounce (beta = 0.5 after it: q = 0.5 / delta).
  const Furnace f;
  for (float delta : {0.6f, 2.0f, 8.0f}) {
    INFO("delta " << delta);
    const EfficiencyMap map = EfficiencyMap::uniform(32, 24, delta);
    PathTracerRR tracer = f.tracer(params(RouletteMode::Efficiency), 1000);
    tracer.efficiency = &map;
    Film film(32, 24);
    RenderSettings rs;
    rs.spp = 128;
    rs.threads = 2;
    rs.progress = false;
    rs.seed = 9;
    const RenderResult r = render(rs, film, std::cref(tracer));
    REQUIRE(r.nonfinite == 0);
    const MeanSe m = film_mean(film);
    INFO("mean " << m.mean << " se " << m.se);
    CHECK(m.se > 1e-3);  // it does kill: the samples vary
    CHECK(std::abs(m.mean - 2.0) < 5 * m.se);
  }
}

TEST_CASE("none at depth K gives the truncated sum exactly in every sample", "[analytic][ch11]") {
  // With the default power heuristic and with the maximum heuristic: area sampling's pdf equals
  // the cosine pdf in the furnace, so every vertex is a tie that the light sample and the BSDF hit
  // must both split (mis.hpp, "Ties"), or a sample gets both contributions or neither.
  const Furnace f;
  for (const MisParams& mis : {MisParams{}, MisParams{Heuristic::Maximum}})
  for (int K : {0, 1, 2, 3, 5, 10}) {
    INFO("K " << K << " heuristic " << heuristic_name(mis.heuristic));
    Film film(32, 24);
    PathTracerRR tracer = f.tracer(params(RouletteMode::None), K);
    tracer.mis = mis;
    const RenderResult r = render_furnace(tracer, film, 4);
    REQUIRE(r.nonfinite == 0);
    double worst = 0;
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 32; ++x)
        worst = std::max(worst, std::abs(film.pixel(x, y).stats.mean.x - truncated_sum(K)) +
                                    std::sqrt(film.pixel(x, y).stats.variance().x));
    CHECK(worst < 1e-5 * truncated_sum(K));  // float rounding only: no sample deviates
  }
}

TEST_CASE("constant roulette with the depth cap is unbiased for the truncated sum",
          "[unit][ch11]") {
  // The closed form of the estimator's distribution (used below) reproduces the truncated sum.
  for (double q : {0.15, 0.3, 0.5, 0.9})
    for (int K : {1, 2, 5, 12})
      CHECK(constant_roulette_moments(q, K).mean == Approx(truncated_sum(K)));
  // and, uncapped, the variances of docs/analytic-oracles.md § A.6's table.
  CHECK(constant_roulette_moments(0.5, 400).var == Approx(2.0));
  CHECK(constant_roulette_moments(0.3, 400).var == Approx(14.0));
}

TEST_CASE("constant roulette's variance grows without bound below q = r^2 and converges above",
          "[analytic][ch11]") {
  // Below r^2 = 0.25 (q = 0.15; r = rho the albedo): survivors weigh (r/q)^d, and the variance at
  // cap K grows by a factor approaching r^2/q = 1.67 per K; above (q = 0.5) it converges to A.6's 2
  // as K grows. Measured sample variances of 2e5 samples against the exact ones, with the standard
  // error of a sample variance sqrt((mu4 - sigma^4) / n) from the exact fourth central moment; the
  // caps are chosen so that the top depth is reached by >= 100 samples (beyond it a sample variance
  // is too skewed to test).
  const Furnace f;
  const Lights none;  // BSDF sampling only: every sample is a function of its survivals alone
  const int n = 200000;
  auto check = [&](double q, int K) {
    const Moments exact = constant_roulette_moments(q, K);
    PathTracerRR tracer = f.tracer(params(RouletteMode::Constant, static_cast<float>(1 - q)), K);
    const PathTracerRR bsdf_only{f.world, none, tracer.camera, K, tracer.roulette};
    const double measured = sample_variance(bsdf_only, n);
    const double se = std::sqrt((exact.m4 - exact.var * exact.var) / n);
    INFO("q " << q << " K " << K << " measured " << measured << " exact " << exact.var << " se "
              << se);
    CHECK(std::abs(measured - exact.var) < 5 * se);
    return measured;
  };
  std::vector<double> below, above;
  for (int K : {1, 2, 3, 4}) below.push_back(check(0.15, K));
  for (int K : {4, 8, 12}) above.push_back(check(0.5, K));
  for (size_t i = 1; i < below.size(); ++i) CHECK(below[i] > 1.6 * below[i - 1]);
  CHECK(below.back() > 15 * below.front());
  CHECK(above[2] < 1.1 * above[1]);
  CHECK(above[2] < 2.0 + 5 * 0.0109);  // the uncapped variance is 2 (A.6)
  // The exact series: below r^2 the growth factor tends to r^2 / q; above, Var_K converges.
  CHECK(constant_roulette_moments(0.15, 40).var / constant_roulette_moments(0.15, 39).var ==
        Approx(0.25 / 0.15).epsilon(0.01));
  CHECK(constant_roulette_moments(0.5, 80).var ==
        Approx(constant_roulette_moments(0.5, 40).var).epsilon(1e-6));
}

TEST_CASE("the efficiency threshold is sqrt of pixel variance per ray times rest rays per moment",
          "[unit][ch11][exercise][ex_efficiency_threshold]") {
  // One 8x8 block of pixels with two samples each: F = 1 and 3 (within-pixel variance 2), 4 rays
  // per sample, one decision per sample at throughput 1 after 2 rays, with F - collected =
  // sqrt(0.5) (so X^2 = 0.5) and 2 rays after it: delta = sqrt((2 / 4) (2 / 0.5)).
  PilotStats st(8, 8);
  PilotPath path;
  path.record(Rgb(0.0f), Rgb(1.0f), 2);
  for (PilotPixel& p : st.pixels) {
    PilotPath a = path, b = path;
    a.collected[0] = 1.0f - std::sqrt(0.5f);
    b.collected[0] = 3.0f - std::sqrt(0.5f);
    p.add(Rgb(1.0f), 4, a);
    p.add(Rgb(3.0f), 4, b);
  }
  const BlockEstimate e = block_estimate(st, 0, 0);
  CHECK(e.variance == Approx(2.0));
  CHECK(e.rays_per_sample == Approx(4.0));
  CHECK(e.second_moment_rest == Approx(0.5));
  CHECK(e.rays_rest == Approx(2.0));
  CHECK(e.delta == Approx(std::sqrt(2.0 / 4.0 * 2.0 / 0.5)));
  // Degenerate blocks: no contribution after any decision, or no variance.
  PilotStats dark(8, 8);
  for (PilotPixel& p : dark.pixels) {
    PilotPath z = path;
    z.collected[0] = 1.0f;
    p.add(Rgb(1.0f), 4, z);
    p.add(Rgb(1.0f), 4, z);
  }
  CHECK(std::isinf(block_estimate(dark, 0, 0).delta));
}

TEST_CASE("ch11 images are bit-identical for 1 and 2 threads", "[analytic][ch11]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "ch11";
  std::filesystem::create_directories(dir);
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/ize_corner.pov";
  for (const std::string mode : {"efficiency", "constant", "albedo"}) {
    INFO(mode);
    std::string images[2];
    for (int threads : {1, 2}) {
      const std::filesystem::path pfm = dir / (mode + std::to_string(threads) + ".pfm");
      std::filesystem::remove(pfm);
      REQUIRE(run(bin("ch11_russian_roulette") + " --rr " + mode + " --size 24x18 --spp 4 --quiet" +
                  " --threads " + std::to_string(threads) + " --out " + pfm.string() + " " +
                  scene) == 0);
      images[threads - 1] = slurp(pfm.string());
    }
    CHECK(images[0].size() > 24 * 18 * 12);
    CHECK(images[0] == images[1]);
  }
}

TEST_CASE("on ize_corner the efficiency threshold kills and traces fewer rays than throughput",
          "[analytic][ch11]") {
  // The pilot's delta is finite and positive in the median block and the image pass traces fewer
  // rays per sample than throughput / 0.01, which hardly kills here (mirrors keep the throughput,
  // the white walls 0.73 of it): 39,859 against 82,235 rays at 32x24, 8 spp; the stats report the
  // pilot.
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "ch11";
  std::filesystem::create_directories(dir);
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/ize_corner.pov";
  auto number = [](const std::string& json, const std::string& key) {
    const size_t at = json.find("\"" + key + "\": ");
    return at == std::string::npos ? -1.0 : std::stod(json.substr(at + key.size() + 4));
  };
  double rays[2] = {0, 0};
  int i = 0;
  for (const std::string mode : {"throughput", "efficiency"}) {
    const std::filesystem::path stats = dir / ("kills_" + mode + ".json");
    std::filesystem::remove(stats);
    REQUIRE(run(bin("ch11_russian_roulette") + " --rr " + mode + " --size 32x24 --spp 8 --quiet" +
                " --threads 2 --stats " + stats.string() + " " + scene) == 0);
    const std::string json = slurp(stats.string());
    rays[i++] = number(json, "rays") - std::max(0.0, number(json, "pilot_rays"));
    if (mode == "efficiency") {
      const double median = number(json, "delta_median");
      INFO("delta_median " << median);
      CHECK(median > 0.01);
      CHECK(median < 100);
      CHECK(number(json, "pilot_rays") > 0);
      CHECK(number(json, "pilot_seconds") > 0);
    }
  }
  INFO("rays throughput " << rays[0] << " efficiency " << rays[1]);
  CHECK(rays[1] < 0.9 * rays[0]);
}

TEST_CASE("the --variance-out image is each pixel's variance of its mean: two seeds differ by that",
          "[analytic][ch11]") {
  // Two independent renders A, B of the furnace (constant roulette, so every pixel has variance;
  // finite, q = 0.7 > r^2) with their variance images vA, vB: E[(A - B)^2] = Var A + Var B per
  // pixel, so D = (A - B)^2 - (vA + vB) has mean 0 over the pixels (independent of each other); a
  // z-test with D's own standard error. Mutation: writing the sample variance s^2 instead of s^2 / n
  // fails it (z = -144); without roulette every sample is the same and the variance is 0.
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "ch11";
  std::filesystem::create_directories(dir);
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/furnace.pov";
  auto render_pair = [&](const std::string& mode, int seed) {
    const std::string stem = (dir / ("variance_" + mode + std::to_string(seed))).string();
    std::filesystem::remove(stem + ".pfm");
    std::filesystem::remove(stem + "_var.pfm");
    REQUIRE(run(bin("ch11_russian_roulette") + " --rr " + mode + " --max-depth 6 --size 32x24 --spp 16" +
                " --quiet --threads 2 --seed " + std::to_string(seed) + " --out " + stem + ".pfm" +
                " --variance-out " + stem + "_var.pfm " + scene) == 0);
    return std::pair{read_image(stem + ".pfm"), read_image(stem + "_var.pfm")};
  };
  const auto [a, va] = render_pair("constant", 1);
  const auto [b, vb] = render_pair("constant", 2);
  REQUIRE(va.width() == 32);
  REQUIRE(vb.height() == 24);
  Welford<double> d;
  double mean_variance = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) {
      const double diff = a.at(x, y).r - b.at(x, y).r;
      d.add(diff * diff - va.at(x, y).r - vb.at(x, y).r);
      mean_variance += va.at(x, y).r / (32.0 * 24.0);
    }
  const double z = d.mean / std::sqrt(d.variance_of_mean());
  INFO("mean of (A - B)^2 - vA - vB: " << d.mean << ", z " << z << "; mean vA " << mean_variance);
  CHECK(mean_variance > 1e-3);
  CHECK(std::abs(z) < 5.0);
  const auto [c, vc] = render_pair("none", 1);
  float largest = 0.0f;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) largest = std::max(largest, max_component(vc.at(x, y)));
  CHECK(largest < 1e-10f);
  // It belongs to the run's outputs, all or none: written to /dev/full (ENOSPC), it fails the run
  // (exit 1) and the image and the stats are not left behind.
  const std::filesystem::path full = dir / "variance_full.pfm", png = dir / "variance_ok.png",
                              json = dir / "variance_ok.json";
  std::filesystem::remove(full);
  std::filesystem::remove(png);
  std::filesystem::remove(json);
  std::filesystem::create_symlink("/dev/full", full);
  CHECK(run(bin("ch11_russian_roulette") + " --rr constant --size 8x6 --spp 2 --quiet --out " + png.string() +
            " --stats " + json.string() + " --variance-out " + full.string() + " " + scene) == 1);
  CHECK(!std::filesystem::exists(png));
  CHECK(!std::filesystem::exists(json));
  CHECK(std::filesystem::is_symlink(full));
}

TEST_CASE("ch11 exits 2 on a bad option or a bad scene and writes nothing", "[unit][ch11]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "ch11";
  std::filesystem::create_directories(dir);
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/furnace.pov";
  const std::filesystem::path png = dir / "bad.png", json = dir / "bad.json";
  std::filesystem::remove(png);
  std::filesystem::remove(json);
  const std::string b = bin("ch11_russian_roulette") + " --size 8x6 --spp 1 --out " + png.string() +
                        " --stats " + json.string();
  CHECK(run(b + " --rr russian " + scene) == 2);
  CHECK(run(b + " --rr constant --rr-p 1 " + scene) == 2);
  CHECK(run(b + " --rr constant --rr-p -0.1 " + scene) == 2);
  CHECK(run(b + " --rr-threshold 0 " + scene) == 2);
  CHECK(run(b + " --max-depth -1 " + scene) == 2);
  CHECK(run(b + " --rr efficiency --pilot-spp 1 " + scene) == 2);
  CHECK(run(b + " --light-sampling cone " + scene) == 2);
  CHECK(run(b + " --heuristic veach " + scene) == 2);
  // the survival probability can enter MIS only when it is known before the BSDF sample
  CHECK(run(b + " --rr throughput --mis-survival " + scene) == 2);
  CHECK(run(b + " --rr efficiency --mis-survival " + scene) == 2);
  CHECK(run(b + " --variance-out " + (dir / "bad_variance.png").string() + " " + scene) == 2);
  const std::string pfm = (dir / "bad.pfm").string();
  CHECK(run(b + " --out " + pfm + " --variance-out " + pfm + " " + scene) == 2);
  CHECK(run(b + " " + (dir / "missing.pov").string()) == 2);
  const std::filesystem::path bad = dir / "bad.pov";
  std::ofstream(bad) << "sphere { <0, 0, 0>, 1 texture { pigment { rgb 1 } }\n";
  CHECK(run(b + " " + bad.string()) == 2);
  CHECK(!std::filesystem::exists(png));
  CHECK(!std::filesystem::exists(json));
  CHECK(!std::filesystem::exists(dir / "bad_variance.png"));
  CHECK(!std::filesystem::exists(pfm));
}

TEST_CASE("every scene renders in every roulette mode with no nonfinite samples",
          "[stability][ch11]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "ch11";
  std::filesystem::create_directories(dir);
  int scenes = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(RIS_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".pov") continue;
    ++scenes;
    const std::string stem = entry.path().stem().string();
    for (const std::string mode : {"efficiency", "constant", "none", "albedo-max"}) {
      INFO(stem << " " << mode);
      const std::filesystem::path stats = dir / (stem + "_" + mode + ".json");
      std::filesystem::remove(stats);
      REQUIRE(run(bin("ch11_russian_roulette") + " --rr " + mode +
                  " --max-depth 50 --spp 2 --size 16x12 --threads 2 --quiet --stats " +
                  stats.string() + " " + entry.path().string()) == 0);
      const std::string s = slurp(stats.string());
      CHECK(s.find("\"program\": \"ch11_russian_roulette\"") != std::string::npos);
      CHECK(s.find("\"rr\": \"" + mode + "\"") != std::string::npos);
      CHECK(s.find("\"nonfinite_samples\": 0") != std::string::npos);
    }
  }
  CHECK(scenes >= 5);
}
