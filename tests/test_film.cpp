// Tests of common/image/film: Welford against closed forms and a two-pass reference
// (docs/analytic-oracles.md § D.11), merging, double accumulation without drift, non-finite counting
// and deterministic splats.
#include <catch2/catch.hpp>

#include <cmath>
#include <thread>
#include <vector>

#include "common/image/film.hpp"
#include "common/rng.hpp"

namespace {

// The two-pass sample variance: the mean first, then the squared deviations from it.
double two_pass_variance(const std::vector<double>& xs) {
  double mean = 0, ss = 0;
  for (double x : xs) mean += x;
  mean /= xs.size();
  for (double x : xs) ss += (x - mean) * (x - mean);
  return ss / (xs.size() - 1);
}

}  // namespace

TEST_CASE("Welford gives the exact variance where the naive formula fails", "[unit]") {
  std::vector<double> xs = {1e9 + 4, 1e9 + 7, 1e9 + 13, 1e9 + 16};
  ris::Welford<double> w;
  double sum = 0, sum_sq = 0;
  for (double x : xs) {
    w.add(x);
    sum += x;
    sum_sq += x * x;
  }
  CHECK(w.mean == 1e9 + 10);
  CHECK(w.variance() == 30.0);
  CHECK(two_pass_variance(xs) == 30.0);
  // The naive E[x^2] - E[x]^2 in double is far off (docs/analytic-oracles.md § D.11: -170.67).
  double naive = (sum_sq - sum * sum / 4) / 3;
  CHECK(std::abs(naive - 30.0) > 100.0);

  ris::Welford<double> a, b;
  a.add(xs[0]);
  a.add(xs[1]);
  b.add(xs[2]);
  b.add(xs[3]);
  a.merge(b);
  CHECK(a.count == 4);
  CHECK(a.mean == 1e9 + 10);
  CHECK(a.variance() == 30.0);
}

TEST_CASE("Welford and merge agree with a two-pass reference", "[unit]") {
  ris::Pcg32 rng(3, 5);
  std::vector<double> xs;
  for (int i = 0; i < 10007; ++i) xs.push_back(100.0 + std::exp(8 * rng.next_double()));
  ris::Welford<double> whole, parts[3];
  for (size_t i = 0; i < xs.size(); ++i) {
    whole.add(xs[i]);
    parts[i < 17 ? 0 : (i < 5000 ? 1 : 2)].add(xs[i]);
  }
  double ref = two_pass_variance(xs);
  CHECK(whole.variance() == Approx(ref).epsilon(1e-12));
  ris::Welford<double> merged;
  for (const auto& p : parts) merged.merge(p);
  merged.merge(ris::Welford<double>{});
  CHECK(merged.count == xs.size());
  CHECK(merged.mean == Approx(whole.mean).epsilon(1e-14));
  CHECK(merged.variance() == Approx(ref).epsilon(1e-12));
  CHECK(merged.variance_of_mean() == Approx(ref / xs.size()).epsilon(1e-12));
}

TEST_CASE("2 to the 25 constant samples accumulate exactly", "[unit]") {
  const uint64_t n = uint64_t(1) << 25;
  const ris::Rgb value(0.1f, 3.7f, 1e-3f);
  ris::Film film(1, 1);
  float float_sum = 0;
  for (uint64_t i = 0; i < n; ++i) {
    film.add_sample(0, 0, value);
    float_sum += 1.0f;
  }
  CHECK(float_sum == 16777216.0f);  // a float sum of ones stalls at 2^24
  CHECK(film.pixel(0, 0).stats.count == n);
  CHECK(film.samples() == n);
  CHECK(film.mean_image().at(0, 0) == value);
  CHECK(film.pixel(0, 0).stats.m2 == ris::DVec3(0.0));
}

TEST_CASE("1e7 varying samples into one pixel do not drift", "[unit][stability]") {
  // Values v_k = float(0.1 (k + 1)) for k = i mod 10: the exact mean over full cycles is the mean of
  // the ten floats (summed in double, exact to 1e-16), the exact variance follows from them.
  const uint64_t n = 10'000'000;
  float v[10];
  double exact_mean = 0, exact_m2 = 0;
  for (int k = 0; k < 10; ++k) exact_mean += (v[k] = static_cast<float>(0.1 * (k + 1))) / 10.0;
  for (int k = 0; k < 10; ++k) exact_m2 += (v[k] - exact_mean) * (v[k] - exact_mean) * (n / 10);
  ris::Film film(2, 1);
  for (uint64_t i = 0; i < n; ++i) film.add_sample(1, 0, ris::Rgb(v[i % 10], 1000 * v[i % 10], 0.0f));
  const ris::FilmPixel& p = film.pixel(1, 0);
  CHECK(std::abs(p.stats.mean.x - exact_mean) < 1e-12 * exact_mean);
  CHECK(p.stats.variance().x == Approx(exact_m2 / (n - 1)).epsilon(1e-9));
  CHECK(p.stats.mean.z == 0.0);
  CHECK(film.mean_image().at(0, 0) == ris::Rgb(0.0f));  // no samples: black
  CHECK(film.min_pixel_samples() == 0);
}

TEST_CASE("non-finite samples are counted and kept out of the mean", "[unit]") {
  ris::Film film(2, 2);
  film.add_sample(1, 1, ris::Rgb(1.0f));
  film.add_sample(1, 1, ris::Rgb(NAN, 0.0f, 0.0f));
  film.add_sample(1, 1, ris::Rgb(0.0f, INFINITY, 0.0f));
  film.add_sample(1, 1, ris::Rgb(3.0f));
  CHECK(film.nonfinite_samples() == 2);
  CHECK(film.samples() == 2);
  CHECK(film.pixel(1, 1).nonfinite == 2);
  CHECK(film.mean_image().at(1, 1) == ris::Rgb(2.0f));
  CHECK(film.variance_of_mean_image().at(1, 1) == ris::Rgb(1.0f));  // s^2 = 2, n = 2
  CHECK(film.min_pixel_samples() == 0);
  film.clear();
  CHECK(film.nonfinite_samples() == 0);
  CHECK(film.samples() == 0);
  CHECK_THROWS_AS(ris::Film(0, 3), std::invalid_argument);
}

TEST_CASE("noise_mse is the mean over pixels and channels of the variance of the mean", "[unit]") {
  ris::Film film(2, 1);
  film.add_sample(0, 0, ris::Rgb(1.0f));  // s^2 = 2, n = 2: 1 in every channel
  film.add_sample(0, 0, ris::Rgb(3.0f));
  for (float r : {0.0f, 2.0f, 4.0f}) film.add_sample(1, 0, ris::Rgb(r, 5.0f, 0.0f));  // r: s^2 = 4, n = 3
  REQUIRE(film.noise_mse().has_value());
  CHECK(*film.noise_mse() == Approx((3 * 1.0 + 4.0 / 3.0) / 6.0).epsilon(1e-12));
  ris::Film one_sample(2, 1);  // a pixel with one sample has no variance estimate: unknown, not 0
  one_sample.add_sample(0, 0, ris::Rgb(1.0f));
  one_sample.add_sample(0, 0, ris::Rgb(2.0f));
  one_sample.add_sample(1, 0, ris::Rgb(1.0f));
  CHECK_FALSE(one_sample.noise_mse().has_value());
  // Light tracing's image is the splat sums, not the sample means: unknown, with or without a splat.
  ris::Film splatted(2, 1, ris::Film::Splats::Yes);
  for (int i = 0; i < 2; ++i)
    for (int x = 0; x < 2; ++x) splatted.add_sample(x, 0, ris::Rgb(float(i)));
  CHECK_FALSE(splatted.noise_mse().has_value());
  splatted.splat(ris::Vec2(0.5f, 0.5f), ris::Rgb(1.0f));
  CHECK_FALSE(splatted.noise_mse().has_value());
}

TEST_CASE("splats are the same bits for any thread order", "[unit]") {
  const int w = 8, h = 4, count = 40000;
  auto splat_range = [&](ris::Film& film, int begin, int end, int step) {
    for (int i = begin; i != end; i += step) {
      ris::Pcg32 rng(i, 1);
      ris::Vec2 pos(rng.next_float() * w, rng.next_float() * h);
      film.splat(pos, ris::Rgb(rng.next_float(), 1e-3f * rng.next_float(), 100.0f * rng.next_float()));
    }
  };
  const auto splats = ris::Film::Splats::Yes;
  ris::Film forward(w, h, splats), backward(w, h, splats), threaded(w, h, splats);
  splat_range(forward, 0, count, 1);
  splat_range(backward, count - 1, -1, -1);
  {
    std::thread t1([&] { splat_range(threaded, 0, count / 2, 1); });
    std::thread t2([&] { splat_range(threaded, count - 1, count / 2 - 1, -1); });
    t1.join();
    t2.join();
  }
  // An independent double-precision sum of the same splats.
  std::vector<ris::DVec3> ref(w * h, ris::DVec3(0.0));
  for (int i = 0; i < count; ++i) {
    ris::Pcg32 rng(i, 1);
    ris::Vec2 pos(rng.next_float() * w, rng.next_float() * h);
    ref[int(pos.y) * w + int(pos.x)] +=
        ris::DVec3(ris::Rgb(rng.next_float(), 1e-3f * rng.next_float(), 100.0f * rng.next_float()));
  }
  ris::Image a = forward.splat_image(0.5), b = backward.splat_image(0.5), c = threaded.splat_image(0.5);
  for (size_t i = 0; i < a.pixel_count(); ++i) {
    REQUIRE(a.pixels()[i] == b.pixels()[i]);
    REQUIRE(a.pixels()[i] == c.pixels()[i]);
    for (int ch = 0; ch < 3; ++ch)  // the exact sum rounded to float; the double reference is
      REQUIRE(std::abs(a.pixels()[i][ch] - 0.5 * ref[i][ch]) <= 0.5 * ref[i][ch] * 0x1p-24 * 1.001);  // off by < 1e-11
  }
  forward.splat(ris::Vec2(-0.5f, 1.0f), ris::Rgb(1.0f));  // off the film: ignored
  forward.splat(ris::Vec2(1.0f, 1.0f), ris::Rgb(NAN));
  forward.splat(ris::Vec2(1.0f, 1.0f), ris::Rgb(INFINITY, 0.0f, 0.0f));
  CHECK(forward.nonfinite_splats() == 2);
  CHECK(forward.splat_image(0.5).pixels() == a.pixels());
  CHECK(forward.has_splats());
  CHECK_FALSE(ris::Film(w, h, splats).has_splats());
  ris::Film no_buffer(w, h);
  CHECK_THROWS_AS(no_buffer.splat(ris::Vec2(1.0f), ris::Rgb(1.0f)), std::logic_error);
}
