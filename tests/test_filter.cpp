// Pixel filters (common/image/filter): each integrates to 1 with the closed-form second moment, each FIS
// warp passes chi-square against its own density and round-trips, and the tent (the ch02 exercise)
// hits its inverse CDF's closed-form values.
#include <catch2/catch.hpp>
#include <cmath>

#include "common/image/filter.hpp"
#include "tests/support/chi2.hpp"

using namespace ris;

namespace {

constexpr FilterKind kAllFilters[] = {FilterKind::Box, FilterKind::Tent, FilterKind::Gaussian};

// Composite Simpson's rule for integral of g(x) x^power w(x) over [-r, r] with n (even) panels. The
// tent's kink at 0 is a node, so the rule is exact for it up to rounding; for the Gaussian the
// error term r^5 max|f''''| / (180 (n/2)^4) is below 1e-12 at n = 2000.
double simpson_moment(FilterKind kind, int power, int n = 2000) {
  const double r = filter_radius(kind), h = 2 * r / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = -r + i * h;
    const double weight = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sum += weight * std::pow(x, power) * filter_value_1d(kind, x);
  }
  return sum * h / 3;
}

// The truncated normal's variance: s^2 (1 - 2 k phi(k) / (2 Phi(k) - 1)) with k = r/s = 3.
double gaussian_variance_closed_form() {
  const double k = kGaussianRadius / kGaussianSigma;
  const double phi = std::exp(-0.5 * k * k) / std::sqrt(2 * kPi);
  return kGaussianSigma * kGaussianSigma * (1 - 2 * k * phi / std::erf(k / std::sqrt(2.0)));
}

test::Chi2Result filter_chi2(FilterKind kind, int num_tests) {
  test::Chi2Options o;
  o.name = std::string("filter_") + filter_kind_name(kind);
  o.nx = o.ny = 40;
  o.samples = 1000000;
  o.seed = 11;
  o.num_tests = num_tests;
  const double r = filter_radius(kind);
  return test::chi2_test(
      o, test::Chi2Rect{-r, r, -r, r},
      [&](Vec2 u) -> std::optional<Vec2> { return sample_filter(kind, u); },
      [&](double x, double y) { return filter_value_1d(kind, x) * filter_value_1d(kind, y); });
}

// Round trip on a grid of u including 0 and the largest float below 1. A float offset carries an
// absolute rounding of at most 2^-24 r (r <= 1.5) and u = F(x) moves by at most max w (< 1) times
// that, plus the float rounding of u itself: 1e-6 leaves a margin of ~5 over both.
void check_round_trip(FilterKind kind) {
  const float r = filter_radius(kind);
  constexpr int kN = 257;
  for (int i = 0; i < kN; ++i) {
    const float u = i == kN - 1 ? kOneMinusEpsilon : static_cast<float>(i) / (kN - 1);
    const float x = sample_filter_1d(kind, u);
    INFO(filter_kind_name(kind) << " u " << u << " x " << x);
    REQUIRE(std::isfinite(x));
    REQUIRE(std::abs(x) <= r);
    const float back = invert_filter_1d(kind, x);
    REQUIRE(back >= 0.0f);
    REQUIRE(back < 1.0f);
    REQUIRE(std::abs(back - u) <= 1e-6f);
  }
  const Vec2 u2(0.3f, 0.8f);
  const Vec2 back2 = invert_filter(kind, sample_filter(kind, u2));
  REQUIRE(std::abs(back2.x - u2.x) <= 1e-6f);
  REQUIRE(std::abs(back2.y - u2.y) <= 1e-6f);
}

}  // namespace

TEST_CASE("filters integrate to one with the closed-form second moment", "[unit][ch02]") {
  for (FilterKind kind : kAllFilters) {
    INFO(filter_kind_name(kind));
    CHECK(simpson_moment(kind, 0) == Approx(1.0).margin(1e-10));
    CHECK(std::abs(simpson_moment(kind, 1)) < 1e-12);
  }
  CHECK(simpson_moment(FilterKind::Box, 2) == Approx(1.0 / 12).margin(1e-10));
  CHECK(simpson_moment(FilterKind::Tent, 2) == Approx(1.0 / 6).margin(1e-10));
  CHECK(simpson_moment(FilterKind::Gaussian, 2) ==
        Approx(gaussian_variance_closed_form()).margin(1e-10));
  CHECK(gaussian_variance_closed_form() == Approx(0.243334).margin(1e-6));
}

TEST_CASE("the 2D filter is the product of its axes and zero outside its support", "[unit][ch02]") {
  for (FilterKind kind : kAllFilters) {
    INFO(filter_kind_name(kind));
    const float r = filter_radius(kind);
    CHECK(filter_value(kind, Vec2(0.2f, -0.3f)) ==
          Approx(filter_value_1d(kind, 0.2f) * filter_value_1d(kind, -0.3f)).epsilon(1e-12));
    CHECK(pdf_area_filter(kind, Vec2(0.1f, 0.1f)) == filter_value(kind, Vec2(0.1f, 0.1f)));
    CHECK(filter_value(kind, Vec2(r * 1.001f, 0.0f)) == 0.0);
    CHECK(filter_value(kind, Vec2(0.0f, -r * 1.001f)) == 0.0);
    CHECK(filter_value_1d(kind, std::nan("")) == 0.0);
    CHECK(filter_value(kind, Vec2(0.0f)) > 0.0);
  }
  // The Gaussian's closed-form value at the centre: 1 / (s sqrt(2 pi) erf(3 / sqrt 2)).
  CHECK(filter_value_1d(FilterKind::Gaussian, 0.0) == Approx(0.8000445).epsilon(1e-6));
}

TEST_CASE("the FIS warps pass chi-square against their filters", "[unit][ch02]") {
  for (FilterKind kind : {FilterKind::Box, FilterKind::Gaussian}) {
    const test::Chi2Result r = filter_chi2(kind, 3);
    INFO(filter_kind_name(kind) << ": " << r.message << " p " << r.p_value << " level " << r.level);
    CHECK(r.passed);
    CHECK(r.outside == 0);
    CHECK(r.density_integral == Approx(1.0).margin(1e-9));
  }
}

TEST_CASE("the FIS warps round-trip", "[unit][ch02]") {
  check_round_trip(FilterKind::Box);
  check_round_trip(FilterKind::Gaussian);
  // The Gaussian CDF at one sigma: (1 + erf(1/sqrt 2) / erf(3/sqrt 2)) / 2.
  CHECK(invert_filter_1d(FilterKind::Gaussian, kGaussianSigma) == Approx(0.8422688).margin(1e-6));
  CHECK(sample_filter_1d(FilterKind::Gaussian, 0.5f) == Approx(0.0).margin(1e-6));
}

TEST_CASE("the tent filter warp inverts its CDF", "[unit][exercise][ch02][ex_tent_filter_sample]") {
  // F(x) = (1 + x)^2 / 2 below 0: u = 1/8 gives x = -1/2; by symmetry u = 7/8 gives 1/2.
  CHECK(sample_filter_1d(FilterKind::Tent, 0.125f) == Approx(-0.5).margin(1e-6));
  CHECK(sample_filter_1d(FilterKind::Tent, 0.875f) == Approx(0.5).margin(1e-6));
  CHECK(sample_filter_1d(FilterKind::Tent, 0.5f) == Approx(0.0).margin(1e-6));
  CHECK(sample_filter_1d(FilterKind::Tent, 0.0f) == Approx(-1.0).margin(1e-6));
  check_round_trip(FilterKind::Tent);
  const test::Chi2Result r = filter_chi2(FilterKind::Tent, 3);
  INFO(r.message << " p " << r.p_value << " level " << r.level);
  CHECK(r.passed);
  CHECK(r.outside == 0);
}

TEST_CASE("filter names parse and print", "[unit][ch02]") {
  for (FilterKind kind : kAllFilters) CHECK(parse_filter_kind(filter_kind_name(kind)) == kind);
  CHECK_FALSE(parse_filter_kind("mitchell"));
  CHECK_FALSE(parse_filter_kind(""));
  CHECK(filter_film_position(FilterKind::Box, 3, 7, Vec2(0.25f, 0.75f)).x == Approx(3.25f));
  CHECK(filter_film_position(FilterKind::Box, 3, 7, Vec2(0.25f, 0.75f)).y == Approx(7.75f));
}
