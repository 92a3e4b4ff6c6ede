#include "common/scene/material_build.hpp"

#include <algorithm>

namespace ris::sdl {

Material build_material(const Texture& t, const Interior* interior, const Finish& default_finish,
                        const std::optional<Color5>& default_pigment) {
  Color5 pig = t.pigment ? *t.pigment : default_pigment.value_or(Color5{});
  const Finish& f = t.finish ? *t.finish : default_finish;
  Rgb rgb(static_cast<float>(pig[0]), static_cast<float>(pig[1]), static_cast<float>(pig[2]));
  float filter = static_cast<float>(pig[3]), transmit = static_cast<float>(pig[4]);
  Material m;
  float opaque = std::max(0.0f, 1.0f - filter - transmit);
  m.albedo = rgb * static_cast<float>(f.diffuse) * opaque;
  m.phong_ks = static_cast<float>(f.phong);
  m.phong_n = static_cast<float>(f.phong_size);
  m.mirror = Rgb(static_cast<float>(f.reflection_max[0]), static_cast<float>(f.reflection_max[1]),
                 static_cast<float>(f.reflection_max[2]));
  m.mirror_fresnel = f.fresnel;
  m.dielectric = filter > 0.0f || transmit > 0.0f;
  if (m.dielectric) m.transmission = filter * rgb + Rgb(transmit);
  m.ior = interior ? static_cast<float>(interior->ior) : 1.0f;
  m.emission = rgb * Rgb(static_cast<float>(f.emission[0]), static_cast<float>(f.emission[1]),
                         static_cast<float>(f.emission[2]));
  return m;
}

std::vector<float> material_key(const Material& m) {
  return {m.albedo.r,   m.albedo.g,   m.albedo.b,   m.phong_ks, m.phong_n,     m.mirror.r,
          m.mirror.g,   m.mirror.b,   float(m.mirror_fresnel), float(m.dielectric), m.transmission.r,
          m.transmission.g, m.transmission.b, m.ior, m.emission.r, m.emission.g, m.emission.b,
          float(m.one_sided)};
}

}  // namespace ris::sdl
