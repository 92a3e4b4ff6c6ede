#include "common/run/chapter_run.hpp"

#include <iostream>
#include <utility>

#include "common/image/film.hpp"
#include "common/run/chapter_scene.hpp"
#include "common/run/memory.hpp"

namespace ris {

double render_memory_bytes(const RenderOptions& o, const FilmUse& f) {
  const double images = 2.0 + (o.reference.empty() ? 0.0 : 1.0);
  return f.films * Film::bytes(o.width, o.height, f.splats) +
         images * sizeof(Rgb) * static_cast<double>(o.width) * o.height;
}

ChapterRun::ChapterRun(std::string program, const RenderOptions& options, CameraEffects camera,
                       FilmUse films)
    : program_(std::move(program)), options_(options), camera_(camera), films_(films) {}

bool ChapterRun::load_scene(bool environment) {
  const double needed = render_memory_bytes(options_, films_), limit = memory_limit_bytes();
  if (needed > limit) {
    const double per_pixel = needed / (static_cast<double>(options_.width) * options_.height);
    std::cerr << program_ << ": error: --size " << options_.width << "x" << options_.height << " needs about "
              << bytes_text(needed) << " for its film" << (films_.films > 1 ? "s" : "") << " and images ("
              << static_cast<long>(per_pixel) << " bytes per pixel), more than the " << bytes_text(limit)
              << " this process may use\n";
    return false;
  }
  scene_ = load_chapter_scene(options_, &load_seconds_);
  if (scene_ && scene_->effects.environment && !environment) {
    std::cerr << format_scene_error(SceneError(scene_->environment_pos,
                                               "an environment (background, sky_sphere) is simulated by "
                                               "ch10_path_mis; " + program_ + " does not simulate it"));
    scene_.reset();
  }
  return scene_.has_value();
}

bool ChapterRun::load_lights(LightSamplingMode mode, const std::string& unsampled_fate) {
  lights_ = load_chapter_lights(program_, options_, scene(), mode,
                                parse_light_selection(options_.light_selection), unsampled_fate);
  return lights_.has_value();
}

void ChapterRun::build_world() {
  reference_ = load_reference_or_exit(program_, options_);
  world_.emplace(scene(), options_.threads);
  for (const std::string& w : world_->warnings()) std::cerr << w << "\n";
}

CameraRays ChapterRun::camera_rays() const {
  std::vector<std::string> left_out;
  const CameraRays rays =
      ris::camera_rays(scene(), options_.width, options_.height, camera_, &left_out);
  for (const std::string& w : left_out) std::cerr << program_ << ": warning: " << w << "\n";
  return rays;
}

Effects ChapterRun::effects() const {
  Effects e = scene().effects;
  e.depth_of_field = e.depth_of_field && camera_.lens;
  e.motion_blur = e.motion_blur && camera_.shutter;
  return e;
}

ChapterOutput ChapterRun::output() const {
  ChapterOutput out(program_, options_);
  out.load_seconds = load_seconds_;
  out.build_seconds = world().build_seconds();
  if (lights_) out.light_selection = light_selection_name(lights_->selection());
  return out;
}

RenderSettings ChapterRun::render_settings(SamplerKind sampler) const {
  install_interrupt_handler();
  RenderSettings rs = ris::render_settings(options_, sampler);
  rs.reference = reference();
  return rs;
}

int ChapterRun::write(const ChapterOutput& out, const Image& image, const RenderResult& result) const {
  return write_outputs(out, image, result, reference());
}

int ChapterRun::render_and_write(const ChapterOutput& out, const SampleFunction& sample,
                                 SamplerKind sampler) const {
  Film film(options_.width, options_.height);
  const RenderResult result = render(render_settings(sampler), film, sample);
  return write(out, film.mean_image(), result);
}

}  // namespace ris
