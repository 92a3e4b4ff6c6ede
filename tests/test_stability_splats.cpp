// Hard cases of the light tracer's film (common/image/film.hpp, exact_sum.hpp): splats from 1e-30 to
// 1e30 sum to what an independent extended-precision sum of the sorted values gives, in any thread
// order; a cancellation of 1e30 against itself keeps the 1e-30s under it; and ch12's image of an
// enclosure whose emission is scaled by 2^24 is its image at unit emission times 2^24, bit for bit
// (every splat scales exactly, so only an exact film keeps it; fixed point wrapped or dropped them).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "chapters/12_light_tracing/light_tracing.hpp"
#include "common/image/film.hpp"
#include "common/scene/loader.hpp"

namespace {

// Pixel k of a 16x1 film gets `per_pixel` values log-uniform in [10^(4k - 30), 10^(4k - 26)]
// (k = 0..14: 1e-30 to 1e30 in all); pixel 15 gets values log-uniform over the whole range.
struct Splat {
  int pixel;
  float value;
};
std::vector<Splat> wide_range_splats(int per_pixel) {
  std::mt19937 rng(19);
  std::vector<Splat> splats;
  for (int k = 0; k < 16; ++k) {
    const double lo = k < 15 ? 4.0 * k - 30.0 : -30.0, hi = k < 15 ? lo + 4.0 : 30.0;
    std::uniform_real_distribution<double> exponent(lo, hi);
    for (int i = 0; i < per_pixel; ++i) splats.push_back({k, static_cast<float>(std::pow(10.0, exponent(rng)))});
  }
  std::shuffle(splats.begin(), splats.end(), rng);
  return splats;
}

void splat_all(ris::Film& film, const std::vector<Splat>& splats, size_t first, size_t step) {
  for (size_t i = first; i < splats.size(); i += step)
    film.splat(ris::Vec2(splats[i].pixel + 0.5f, 0.5f), ris::Rgb(splats[i].value, 0.0f, -splats[i].value));
}

}  // namespace

TEST_CASE("film splats from 1e-30 to 1e30 sum exactly in any thread order", "[stability]") {
  const std::vector<Splat> splats = wide_range_splats(2000);
  ris::Film one(16, 1, ris::Film::Splats::Yes), two(16, 1, ris::Film::Splats::Yes);
  splat_all(one, splats, 0, 1);
  std::thread t1([&] { splat_all(two, splats, 0, 2); });
  std::thread t2([&] { splat_all(two, splats, 1, 2); });
  t1.join();
  t2.join();
  const ris::Image a = one.splat_image(1.0), b = two.splat_image(1.0);
  CHECK(a.pixels() == b.pixels());
  CHECK(one.nonfinite_splats() == 0);

  // The independent sum: each pixel's values sorted by size and added in long double (64-bit
  // significand; 2000 positive terms: relative error below 2000 x 2^-64 = 1.1e-16).
  std::vector<std::vector<float>> per_pixel(16);
  for (const Splat& s : splats) per_pixel[static_cast<size_t>(s.pixel)].push_back(s.value);
  for (int k = 0; k < 16; ++k) {
    std::vector<float>& v = per_pixel[static_cast<size_t>(k)];
    std::sort(v.begin(), v.end());
    long double sum = 0;
    for (float x : v) sum += x;
    const double expected = static_cast<double>(sum);
    const ris::Rgb got = a.at(k, 0);
    INFO("pixel " << k << ": " << got.r << " expected " << expected);
    // The film's sum is exact and rounded once to double, then to float: within half a float ulp.
    CHECK(std::abs(got.r - expected) <= expected * 0x1p-24 * (1 + 1e-6));
    CHECK(got.r > 0.0f);
    CHECK(got.b == -got.r);  // the negated splats sum to exactly the negated sum
    CHECK(got.g == 0.0f);
  }

  // 1e30 added and taken away again leaves the 1000 splats of 1e-30 between them, exactly.
  ris::Film cancel(1, 1, ris::Film::Splats::Yes);
  cancel.splat(ris::Vec2(0.5f), ris::Rgb(1e30f));
  for (int i = 0; i < 1000; ++i) cancel.splat(ris::Vec2(0.5f), ris::Rgb(1e-30f));
  cancel.splat(ris::Vec2(0.5f), ris::Rgb(-1e30f));
  CHECK(cancel.splat_image(1.0).at(0, 0).r == static_cast<float>(1000.0 * static_cast<double>(1e-30f)));
}

TEST_CASE("light tracing an enclosure with its emission scaled by 2^24 scales the image exactly", "[stability][ch12]") {
  // Albedo 0.5 and emission E in a closed sphere: every splat of a light path is proportional to E
  // and a power of two scales floats exactly, so the images differ by exactly 2^24 in every pixel.
  auto image = [](const std::string& emission) {
    const std::string text =
        "camera { location <0.2, -0.1, 0.3> look_at <1, 0.5, 2> angle 90 right x*4/3 }\n"
        "sphere { <0, 0, 0>, 2 texture { pigment { rgb 1 } finish { ambient 0 diffuse 0.5 emission " +
        emission + " } } }\n";
    ris::LoadOptions o;
    o.image_width = 16;
    o.image_height = 12;
    const ris::Scene scene = ris::load_scene_from_string(text, "bright.pov", o);
    const ris::World world(scene, 2);
    const ris::Lights lights(scene, ris::LightSamplingMode::Area);
    ris::Film film(16, 12, ris::Film::Splats::Yes);
    const ris::ch12::LightTracer tracer(world, lights, ris::camera_rays(scene, 16, 12), 8, &film);
    ris::RenderSettings rs;
    rs.spp = 8;
    rs.threads = 2;
    rs.progress = false;
    const ris::RenderResult r = ris::render(rs, film, std::cref(tracer));
    REQUIRE(r.nonfinite == 0);
    REQUIRE(film.nonfinite_splats() == 0);
    return ris::ch12::light_tracing_image(film, r.samples);
  };
  const ris::Image dim = image("0.5"), bright = image("8388608");  // 0.5 x 2^24
  double mean = 0;
  for (size_t i = 0; i < dim.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c) {
      INFO("pixel " << i << " channel " << c);
      REQUIRE(dim.pixels()[i][c] >= 0.0f);
      REQUIRE(bright.pixels()[i][c] == dim.pixels()[i][c] * 0x1p24f);
      mean += dim.pixels()[i][c];
    }
  CHECK(mean > 0.0);
}
