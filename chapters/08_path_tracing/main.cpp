// ch08_path_tracing: Kajiya's path tracer with BSDF sampling only; --per-bounce writes one image
// per term of the Neumann series beside the full image. The idea is in path_tracing.hpp; README.md
// says what to look at.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "chapters/08_path_tracing/path_tracing.hpp"
#include "common/image/film.hpp"
#include "common/image/image_io.hpp"
#include "common/lights/lights.hpp"
#include "common/run/chapter_run.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"
#include "common/run/render.hpp"

namespace {

constexpr int kMaxPerBounceDepth = 64;

// The file of Neumann term j beside an --out file: "out/img.png" -> "out/img_bounce2.png".
std::string bounce_path(const std::string& out, int j) {
  const std::filesystem::path p(out);
  std::filesystem::path name = p.stem();
  name += "_bounce" + std::to_string(j);
  name += p.extension();
  return (p.parent_path() / name).string();
}

// Does the scene have light that a BSDF-sampled ray can hit? (emitters or ris.inc area lights; not
// delta lights). A Lights set that cannot be built (moving emitters...) has emitters, so: yes.
bool has_hittable_light(const ris::Scene& scene, bool* area_lights) {
  *area_lights = false;
  try {
    const ris::Lights lights(scene, ris::LightSamplingMode::Area);
    bool any = lights.unsampled_emitters() > 0;
    for (size_t i = 0; i < lights.size(); ++i) {
      const ris::Light& l = lights.light(static_cast<int>(i));
      if (l.is_delta()) continue;
      any = true;
      if (l.area_light >= 0) *area_lights = true;
    }
    return any;
  } catch (const std::invalid_argument&) {
    *area_lights = scene.effects.area_lights;
    return true;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string program = "ch08_path_tracing";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    int max_depth = ris::ch08::kDefaultMaxDepth;
    bool per_bounce = false;
    ris::Cli cli(program,
                 "Path tracing (Kajiya 1986) with BSDF sampling only: the emission of every "
                 "vertex a random walk hits, up to --max-depth scattering events.");
    cli.add_int("max-depth", &max_depth,
                "at most this many scattering events per path (0: emitters seen directly, 1: "
                "direct light; default 32)",
                0, 1024);
    cli.add_flag("per-bounce", &per_bounce,
                 "also write each Neumann term T^j Le, j = 0..max-depth, as OUT_bounceJ.EXT "
                 "beside every --out OUT.EXT");
    cli.add_render_options(&opt);
    // Each term is a film of its own (about 60 bytes per pixel): keep their number sensible.
    cli.add_check([&]() -> std::string {
      if (per_bounce && max_depth > kMaxPerBounceDepth)
        return "--per-bounce writes one image per term: it takes --max-depth <= " +
               std::to_string(kMaxPerBounceDepth);
      return "";
    });
    cli.parse(argc, argv);

    ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(8), {per_bounce ? max_depth + 2 : 1});
    if (!run.load_scene()) return 2;
    const ris::Scene& scene = run.scene();
    bool area_lights = false;
    if (!has_hittable_light(scene, &area_lights) &&
        (scene.effects.point_lights || scene.effects.area_lights))
      std::cerr << program
                << ": warning: the scene has only delta lights (point lights, light_source), "
                   "which BSDF-sampled paths never hit: the image is black (ch09 samples them)\n";
    run.build_world();

    const ris::ch08::PathTracer tracer{run.world(), run.camera_rays(), max_depth};
    const ris::RenderSettings rs = run.render_settings();
    ris::Film film(opt.width, opt.height);
    ris::RenderResult r;
    std::vector<std::unique_ptr<ris::Film>> bounce_films;
    if (per_bounce) {
      // One film per Neumann term, fed with the terms of the same samples. Film::add_sample is safe
      // here: the render loop hands a pixel to one thread at a time, in sample order.
      const size_t terms = static_cast<size_t>(max_depth) + 1;
      bounce_films.reserve(terms);
      for (size_t j = 0; j < terms; ++j)
        bounce_films.push_back(std::make_unique<ris::Film>(opt.width, opt.height));
      std::vector<std::vector<ris::Rgb>> scratch(
          static_cast<size_t>(ris::resolve_thread_count(opt.threads)),
          std::vector<ris::Rgb>(terms));
      r = ris::render(rs, film, [&](int px, int py, ris::ThreadContext& ctx) {
        std::vector<ris::Rgb>& t = scratch[static_cast<size_t>(ctx.thread_index)];
        std::fill(t.begin(), t.end(), ris::Rgb(0.0f));
        const ris::Rgb L = tracer.sample(px, py, ctx, t.data());
        for (size_t j = 0; j < terms; ++j) bounce_films[j]->add_sample(px, py, t[j]);
        return L;
      });
    } else {
      r = ris::render(rs, film, std::cref(tracer));
    }

    ris::ChapterOutput out = run.output();
    out.more_files = [&](ris::OutputFiles& files) {
      for (size_t j = 0; j < bounce_films.size(); ++j)
        for (const std::string& o : opt.outputs)
          files.add_image(bounce_path(o, static_cast<int>(j)), bounce_films[j]->mean_image());
    };
    // What was simulated: everything a BSDF-sampled path can reach; never the delta lights.
    ris::Effects simulated = run.effects();
    simulated.area_lights = area_lights;
    simulated.point_lights = false;
    out.effects = simulated.names();
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("sampling").value("bsdf");
      j.key("max_depth").value(max_depth);
      j.key("per_bounce").value(per_bounce);
    };
    return run.write(out, film.mean_image(), r);
  });
}
