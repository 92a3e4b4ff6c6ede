#include "common/run/chapter_scene.hpp"

#include <chrono>
#include <iostream>
#include <stdexcept>

#include "common/scene/loader.hpp"

namespace ris {

std::optional<Scene> load_chapter_scene(const RenderOptions& opt, double* load_seconds) {
  const auto start = std::chrono::steady_clock::now();
  LoadOptions lo;
  lo.image_width = opt.width;
  lo.image_height = opt.height;
  lo.include_dirs = opt.include_dirs;
  lo.max_file_mib = opt.max_scene_mib;
  std::optional<Scene> scene;
  try {
    scene = load_scene(opt.scene, lo);
  } catch (const SceneError& e) {
    std::cerr << format_scene_error(e);
    return std::nullopt;
  }
  if (load_seconds)
    *load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const std::string& w : scene->warnings) std::cerr << w << "\n";
  return scene;
}

std::optional<Lights> load_chapter_lights(const std::string& program, const RenderOptions& opt,
                                          const Scene& scene, LightSamplingMode mode,
                                          LightSelection selection, const std::string& unsampled_fate) {
  std::optional<Lights> lights;
  try {
    lights.emplace(scene, mode, selection);
  } catch (const std::invalid_argument& e) {
    std::cerr << program << ": error: " << opt.scene << ": " << e.what() << "\n";
    return std::nullopt;
  }
  if (lights->unsampled_emitters() > 0 && !unsampled_fate.empty())
    std::cerr << program << ": warning: " << lights->unsampled_emitters()
              << " emitter(s) that cannot be sampled (infinite planes) " << unsampled_fate << "\n";
  return lights;
}

}  // namespace ris
