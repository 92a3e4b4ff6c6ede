// albedo_texture: a Lambertian albedo that varies over a surface (POV-Ray's pigment patterns:
// checker, hexagon, brick, image_map, the continuous patterns of patterns/scalar_pattern.hpp, average), in the scene model: nodes of a tree in Scene::textures,
// evaluated at a hit point by World::intersect so that every chapter shades with the same albedo.
#pragma once

#include <vector>

#include "common/math.hpp"
#include "common/scene/image_map.hpp"
#include "common/scene/patterns/scalar_pattern.hpp"

namespace ris {

struct AlbedoTexture {
  enum class Kind { Solid, Checker, Hexagon, Brick, Mapped, Average, Layered, ImageMap };
  Kind kind = Kind::Solid;
  Rgb albedo{0.0f};           // Solid: the albedo (pigment x diffuse x (1 - filter - transmit))
  Rgb through{0.0f};          // Solid in a layer over others: what it lets through (filter x pigment + transmit)
  Mat4 to_pattern{1.0f};      // the parent's space (the world for the root) to this pattern's space
  std::vector<int> children;  // Scene::textures indices: checker 2, hexagon 3, brick mortar then brick,
                              // mapped and average one per map entry, layered one per layer (bottom first)
  std::vector<float> keys;    // Mapped: the map's keys, ascending; Average: the weights, summing to 1
  patterns::ScalarPattern scalar;       // Mapped: the pattern; every kind: the turbulence warp
  Vec3 brick_size{8.0f, 3.0f, 4.5f};    // Brick
  float mortar = 0.5f;
  std::shared_ptr<const ImageMap> image;  // ImageMap
  float diffuse = 1.0f;                   // ImageMap: the finish's diffuse, times each texel's colour
};

// The albedo of texture `index` at world point p:
//   checker   (floor x + floor y + floor z) odd: the second entry (POV-Ray adds 1e-3 before the
//             floors, so that a plane at y = 0 is not split by rounding)
//   hexagon   a tiling of the x-z plane by hexagons of side 1, one centred at the origin with
//             vertices on the x axis, coloured so that no two neighbours share an entry
//   brick     rows of bricks brick_size apart with mortar of width `mortar` between them, every
//             other row offset by half a brick (POV-Ray's brick pattern)
//   mapped    v = patterns::pattern_value(scalar, p) looked up in the map: constant outside its keys,
//             linear between
//   image_map the image's texel colour c at p (image_map.hpp) with its filter f and transmit t:
//             albedo c x diffuse x (1 - f - t), clamped to 1, letting through f c + t
//   average   the weighted sum of the entries' albedos at p
//   layered   POV-Ray's layered textures: each layer's albedo plus what it lets through (filter x
//             colour + transmit) of the albedo of the layers under it
Rgb albedo_at(const std::vector<AlbedoTexture>& textures, int index, const Vec3& p);

}  // namespace ris
