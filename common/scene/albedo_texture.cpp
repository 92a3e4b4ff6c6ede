#include "common/scene/albedo_texture.hpp"

#include <cmath>

namespace ris {

namespace {
constexpr float kPatternTolerance = 1e-3f;  // POV-Ray's checker and brick offset (a pattern constant)

int checker(const Vec3& p) {
  const double s = std::floor(double(p.x) + kPatternTolerance) + std::floor(double(p.y) + kPatternTolerance) +
                   std::floor(double(p.z) + kPatternTolerance);
  return std::fmod(std::abs(s), 2.0) == 1.0 ? 1 : 0;
}

// Flat-topped hexagons of side 1 in x-z: axial coordinates, rounded to the nearest centre in cube
// coordinates; (q - r) mod 3 differs between any two neighbours.
int hexagon(const Vec3& p) {
  const double x = p.x, z = p.z;
  const double q = 2.0 / 3.0 * x, r = -x / 3.0 + std::sqrt(3.0) / 3.0 * z;
  const double s = -q - r;
  double rq = std::round(q), rr = std::round(r), rs = std::round(s);
  const double dq = std::abs(rq - q), dr = std::abs(rr - r), ds = std::abs(rs - s);
  if (dq > dr && dq > ds) rq = -rr - rs;
  else if (dr > ds) rr = -rq - rs;
  const long k = static_cast<long>(rq - rr) % 3;
  return static_cast<int>(k < 0 ? k + 3 : k);
}

double frac(double v) { return v - std::floor(v); }  // brick's position within its cell

// 0: mortar, 1: brick.
int brick(const Vec3& p, const Vec3& size, float mortar) {
  const double m = mortar, off = m + kPatternTolerance;
  const double x = p.x + off, y = p.y + off, z = p.z + off;
  if (frac(y / size.y) <= m / size.y) return 0;                 // the mortar between rows
  const double shift = frac(y / size.y * 0.5) > 0.5 ? 0.5 : 0.0;  // every other row by half a brick
  if (frac(x / size.x + shift) <= m / size.x) return 0;         // between bricks along x
  if (frac(z / size.z + shift) <= m / size.z) return 0;         // and along z
  return 1;
}

// What a layer shows at p: its own (opaque) albedo, and what it lets through of the layers under it.
struct Shown {
  Rgb albedo, through;
};

Shown shown_at(const std::vector<AlbedoTexture>& textures, int index, const Vec3& world_p) {
  const AlbedoTexture* t = &textures[static_cast<size_t>(index)];
  Vec3 p = world_p;
  for (;;) {
    if (t->kind == AlbedoTexture::Kind::Solid) return {t->albedo, t->through};
    p = Vec3(t->to_pattern * Vec4(p, 1.0f));
    // Continuous patterns are evaluated in double (POV-Ray's noise lattice needs it); the
    // turbulence warp of a cell pattern moves the point before the cells are found.
    const DVec3 pd(p);
    if (t->kind == AlbedoTexture::Kind::Mapped) {
      const patterns::MapLookup m = patterns::search_map(t->keys, patterns::pattern_value(t->scalar, pd));
      if (m.prev == m.cur) {
        t = &textures[static_cast<size_t>(t->children[m.cur])];
        continue;
      }
      // Linear between two entries: each may be a pattern itself, evaluated at p.
      const Shown a = shown_at(textures, t->children[m.prev], p);
      const Shown b = shown_at(textures, t->children[m.cur], p);
      const float w = static_cast<float>(m.w);
      return {a.albedo + (b.albedo - a.albedo) * w, a.through + (b.through - a.through) * w};
    }
    if (t->kind == AlbedoTexture::Kind::Average) {
      Shown sum{Rgb(0.0f), Rgb(0.0f)};
      for (size_t i = 0; i < t->children.size(); ++i) {
        const Shown c = shown_at(textures, t->children[i], p);
        sum.albedo += t->keys[i] * c.albedo, sum.through += t->keys[i] * c.through;
      }
      return sum;
    }
    if (t->kind == AlbedoTexture::Kind::Layered) {
      // Bottom first: each layer shows its albedo and passes `through` of what lies under it.
      Shown under = shown_at(textures, t->children[0], p);
      for (size_t i = 1; i < t->children.size(); ++i) {
        const Shown top = shown_at(textures, t->children[i], p);
        under = {top.albedo + top.through * under.albedo, top.through * under.through};
      }
      return under;
    }
    if (t->scalar.turbulence != DVec3(0.0)) p = Vec3(patterns::turbulence_warp(t->scalar, pd));
    if (t->kind == AlbedoTexture::Kind::ImageMap) {
      const Rgbft c = image_map_at(*t->image, DVec3(p));
      const Rgb rgb(c[0], c[1], c[2]);
      return {glm::min(rgb * t->diffuse * std::max(0.0f, 1.0f - c[3] - c[4]), Rgb(1.0f)), c[3] * rgb + Rgb(c[4])};
    }
    int child = 0;
    switch (t->kind) {
      case AlbedoTexture::Kind::Checker: child = checker(p); break;
      case AlbedoTexture::Kind::Hexagon: child = hexagon(p); break;
      case AlbedoTexture::Kind::Brick: child = brick(p, t->brick_size, t->mortar); break;
      default: break;
    }
    t = &textures[static_cast<size_t>(t->children[static_cast<size_t>(child)])];
  }
}
}  // namespace

Rgb albedo_at(const std::vector<AlbedoTexture>& textures, int index, const Vec3& world_p) {
  return shown_at(textures, index, world_p).albedo;
}

}  // namespace ris
