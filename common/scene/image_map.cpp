#include "common/scene/image_map.hpp"

#include <cmath>
#include <numbers>

namespace ris {

namespace {
constexpr double kPovEpsilon = 1e-10;  // POV-Ray's EPSILON, added to both image coordinates

double wrap(double v, double n) {
  const double w = std::fmod(v, n);
  return w < 0.0 ? w + n : w;
}

// The angle about y from +x towards +z, in [0, 1).
double turn_about_y(double x, double z) {
  double theta = z == 0.0 ? (x > 0.0 ? 0.0 : std::numbers::pi) : std::acos(x / std::sqrt(x * x + z * z));
  if (z < 0.0) theta = 2.0 * std::numbers::pi - theta;
  return theta / (2.0 * std::numbers::pi);
}

// p to image coordinates (x right, y down, in texels); false where the image shows nothing.
bool image_coordinates(const ImageMap& m, const DVec3& p, double* xc, double* yc) {
  const double w = m.image->width, h = m.image->height;
  double u = 0.0, v = 0.0;
  switch (m.mapping) {
    case ImageMap::Mapping::Planar:
      if (m.once && (p.x < 0.0 || p.x > 1.0 || p.y < 0.0 || p.y > 1.0)) return false;
      u = std::fmod(p.x * w, w), v = std::fmod(p.y * h, h);
      break;
    case ImageMap::Mapping::Spherical: {
      const double len = glm::length(p);
      if (len == 0.0) return false;
      const DVec3 d = p / len;
      u = (std::hypot(d.x, d.z) == 0.0 ? 0.0 : turn_about_y(d.x, d.z)) * w;
      v = (0.5 + std::asin(d.y) / std::numbers::pi) * h;
      break;
    }
    case ImageMap::Mapping::Cylindrical: {
      if (m.once && (p.y < 0.0 || p.y > 1.0)) return false;
      if (glm::length(p) == 0.0 || std::hypot(p.x, p.z) == 0.0) return false;
      v = std::fmod(p.y * h, h);
      u = turn_about_y(p.x, p.z) * w;
      break;
    }
  }
  u += kPovEpsilon, v += kPovEpsilon;
  if (m.once && (u >= w || v >= h || u < 0.0 || v < 0.0)) return false;
  *xc = wrap(u, w);
  *yc = wrap(-v, h);  // image rows run down, v runs up
  return true;
}

// The texel at integer coordinates: clamped to the edge under `once`, wrapped otherwise.
Rgbft texel(const ImageMap& m, int x, int y) {
  const int w = m.image->width, h = m.image->height;
  if (m.once) x = x < 0 ? 0 : (x >= w ? w - 1 : x), y = y < 0 ? 0 : (y >= h ? h - 1 : y);
  else x = ((x % w) + w) % w, y = ((y % h) + h) % h;
  Rgbft c = m.image->rgbft[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)];
  c[3] += m.filter_all, c[4] += m.transmit_all;
  return c;
}
}  // namespace

Rgbft image_map_at(const ImageMap& m, const DVec3& p) {
  double xc = 0.0, yc = 0.0;
  if (!image_coordinates(m, p, &xc, &yc)) return {1.0f, 1.0f, 1.0f, 0.0f, 1.0f};
  if (m.interpolation == ImageMap::Interpolation::Nearest)
    return texel(m, static_cast<int>(xc), static_cast<int>(yc));
  // Between the four texel centres around (xc, yc): texel i's centre is at i + 1/2.
  const double x = xc + 0.5, y = yc + 0.5;
  const int ix = static_cast<int>(x), iy = static_cast<int>(y);
  const double s = x - ix, t = y - iy;  // towards texel (ix, iy) from (ix - 1, iy - 1)
  double f[4];  // (ix, iy), (ix - 1, iy), (ix, iy - 1), (ix - 1, iy - 1)
  if (m.interpolation == ImageMap::Interpolation::Bilinear) {
    f[0] = s * t, f[1] = (1 - s) * t, f[2] = s * (1 - t), f[3] = (1 - s) * (1 - t);
  } else {
    // Inverse squared distance to each centre, normalised; at a centre its texel alone.
    const double d2[4] = {(1 - s) * (1 - s) + (1 - t) * (1 - t), s * s + (1 - t) * (1 - t),
                          (1 - s) * (1 - s) + t * t, s * s + t * t};
    double sum = 0.0;
    for (int i = 0; i < 4; ++i) sum += (f[i] = d2[i] == 0.0 ? 1e300 : 1.0 / d2[i]);
    for (double& w : f) w /= sum;
  }
  const Rgbft c[4] = {texel(m, ix, iy), texel(m, ix - 1, iy), texel(m, ix, iy - 1), texel(m, ix - 1, iy - 1)};
  Rgbft out{};
  for (int k = 0; k < 5; ++k) {
    double v = 0.0;
    for (int i = 0; i < 4; ++i) v += f[i] * c[i][static_cast<size_t>(k)];
    out[static_cast<size_t>(k)] = static_cast<float>(v);
  }
  return out;
}

bool image_map_transparent(const ImageMap& m) {
  if (m.once || m.filter_all != 0.0f || m.transmit_all != 0.0f) return true;
  for (const Rgbft& c : m.image->rgbft)
    if (c[3] != 0.0f || c[4] != 0.0f) return true;
  return false;
}

Rgbft image_map_mean(const ImageMap& m) {
  double sum[5] = {};
  for (const Rgbft& c : m.image->rgbft)
    for (size_t k = 0; k < 5; ++k) sum[k] += c[k];
  Rgbft mean{};
  const double n = static_cast<double>(m.image->rgbft.size());
  for (size_t k = 0; k < 5; ++k) mean[k] = static_cast<float>(sum[k] / n);
  mean[3] += m.filter_all, mean[4] += m.transmit_all;
  return mean;
}

}  // namespace ris
