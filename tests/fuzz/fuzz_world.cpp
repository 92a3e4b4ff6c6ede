// fuzz_world: libFuzzer entry point for the scene-to-world path. An input that loads (else it
// must throw SceneError, as in fuzz_parser) is checked (scene_checks.hpp), compiled into a World
// (BVH) and a Lights set (which may refuse it with std::invalid_argument, as the chapters report),
// and then: camera rays through a 4 x 3 grid of the film, at their hits the lights sampled by area
// and by solid angle, and a 4 x 3 path-traced image (ch10, 2 samples per pixel, depth 4). Every
// light sample, pdf and pixel must be finite and non-negative; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "chapters/10_path_mis/path_mis.hpp"
#include "common/image/film.hpp"
#include "common/scene/loader.hpp"
#include "tests/fuzz/scene_checks.hpp"

namespace {

using namespace ris;

constexpr int kW = 4, kH = 3;

void check_lights(const World& world, const Scene& scene, LightSamplingMode mode) {
  std::optional<Lights> lights;
  try {
    lights.emplace(scene, mode);
  } catch (const std::invalid_argument&) {
    return;  // refused, as load_chapter_lights reports it (exit 2)
  }
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) {
      const Ray ray = generate_ray(scene.camera, kW, kH, Vec2(i + 0.5f, j + 0.5f), Vec2(0.5f), 0.0f);
      SurfaceHit h;
      if (!world.intersect(ray, &h)) continue;
      fuzz::require(fuzz::finite3(h.hit.p) && std::isfinite(h.hit.t));
      for (float u : {0.1f, 0.5f, 0.9f}) {
        LightSample ls;
        if (!lights->sample(h.hit.p, h.hit.ng, u, Vec2(u, 1.0f - u), &ls)) continue;
        fuzz::require(fuzz::colour(ls.L) && std::isfinite(ls.pdf_sa) && ls.pdf_sa >= 0.0f && fuzz::finite3(ls.wi));
        if (!ls.delta && ls.light >= 0) {
          const float pdf = lights->pdf_sa(ls.light, h.hit.p, ls.p, ls.n, ls.wi);
          fuzz::require(std::isfinite(pdf) && pdf >= 0.0f);
        }
      }
    }
  if (lights->empty()) return;
  const ch10::PathMis path{world, *lights, camera_rays(scene, kW, kH), 4, MisParams{}};
  Film film(kW, kH);
  RenderSettings rs;
  rs.spp = 2;
  rs.threads = 1;
  rs.progress = false;
  const RenderResult r = render(rs, film, std::cref(path));
  fuzz::require(r.nonfinite == 0);
  const Image image = film.mean_image();
  for (size_t k = 0; k < image.pixel_count(); ++k) fuzz::require(fuzz::colour(image.pixels()[k]));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  LoadOptions options;
  options.image_width = kW;
  options.image_height = kH;
  std::optional<Scene> scene;
  try {
    scene = load_scene_from_string(text, "fuzz.pov", options);
  } catch (const SceneError& e) {
    if (format_scene_error(e).empty()) __builtin_trap();
    return 0;
  }
  fuzz::check_scene(*scene);
  const World world(*scene, 1);
  check_lights(world, *scene, LightSamplingMode::Area);
  check_lights(world, *scene, LightSamplingMode::SolidAngle);
  return 0;
}
