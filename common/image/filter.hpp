// filter: pixel reconstruction filters as warps (sample / pdf / invert), for filter importance
// sampling (FIS; Ernst et al. 2006, "Filter Importance Sampling"; pbrt-v4, 5.4.3 and 8.8).
//
// The measuring equation (the lecture's slide 16) with a filter W centred on pixel j:
//     I_j = integral W(x - c_j) L(x) dx,    c_j = the pixel centre, integral W = 1.
// FIS draws the film position x = c_j + d with the offset d distributed by W itself, so the
// estimator of I_j is W(d) L(x) / pdf_area(d) = L(x): every sample has weight exactly 1 and the
// pixel value stays a plain mean of its samples (the Film's Welford variance stays the variance of
// that mean). This holds because every filter here is positive and normalised over its support;
// a filter with negative lobes (Mitchell, Lanczos) would need weights W/p = +-const.
//
// The filters are separable, W(dx, dy) = w(dx) w(dy), with offsets in pixels:
//  - Box:      w(x) = 1 on [-1/2, 1/2]: one pixel, the uniform pixel sample of chapter 01.
//  - Tent:     w(x) = 1 - |x| on [-1, 1]: radius one pixel, so neighbouring footprints overlap.
//  - Gaussian: w(x) = exp(-x^2 / (2 s^2)) / Z, s = kGaussianSigma = 1/2 pixel, truncated at
//              |x| <= kGaussianRadius = 3 s = 1.5 pixels and normalised over that support:
//              Z = s sqrt(2 pi) erf(r / (s sqrt 2)). Not shifted to 0 at the radius (unlike pbrt):
//              the truncated density keeps a 1.1% step at the edge, which FIS samples exactly.
// Sampling is by the inverse CDF per axis; invert_filter(sample_filter(u)) == u.
#pragma once

#include <optional>
#include <string_view>

#include "common/math.hpp"

namespace ris {

enum class FilterKind { Box, Tent, Gaussian };

inline constexpr float kBoxRadius = 0.5f;
inline constexpr float kTentRadius = 1.0f;
inline constexpr float kGaussianSigma = 0.5f;
inline constexpr float kGaussianRadius = 3.0f * kGaussianSigma;

// The half-width of the filter's support per axis, in pixels.
float filter_radius(FilterKind kind);

// One axis: the normalised 1D filter w (its integral over [-radius, radius] is 1), the inverse-CDF
// warp of u in [0, 1) to an offset in [-radius, radius], and its inverse (u in [0, 1), clamped).
double filter_value_1d(FilterKind kind, double x);
float sample_filter_1d(FilterKind kind, float u);
float invert_filter_1d(FilterKind kind, float x);

// The 2D filter W(d) = w(d.x) w(d.y) (0 outside the support); for these positive filters it is
// also the pdf per unit film area of sample_filter's offsets.
double filter_value(FilterKind kind, Vec2 offset);
inline double pdf_area_filter(FilterKind kind, Vec2 offset) { return filter_value(kind, offset); }
Vec2 sample_filter(FilterKind kind, Vec2 u);
Vec2 invert_filter(FilterKind kind, Vec2 offset);

// The FIS film position of a pixel sample of pixel (px, py): the pixel centre plus an offset
// distributed by the filter (pixel (0,0) covers [0,1)^2; centres at +0.5). Its weight is 1.
inline Vec2 filter_film_position(FilterKind kind, int px, int py, Vec2 u) {
  return Vec2(static_cast<float>(px) + 0.5f, static_cast<float>(py) + 0.5f) +
         sample_filter(kind, u);
}

// "box" | "tent" | "gaussian" (the ch02 --filter names); nullopt otherwise.
std::optional<FilterKind> parse_filter_kind(std::string_view name);
const char* filter_kind_name(FilterKind kind);

}  // namespace ris
