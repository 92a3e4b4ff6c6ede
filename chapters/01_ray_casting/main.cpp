// ch01_ray_casting: one camera ray per pixel sample and its closest hit, shown as an AOV.
// The idea is in ray_casting.hpp; README.md says what to look at.
#include <iostream>
#include <optional>
#include <string>

#include "chapters/01_ray_casting/ray_casting.hpp"
#include "common/chapter_scene.hpp"
#include "common/cli.hpp"
#include "common/film.hpp"
#include "common/output.hpp"
#include "common/render.hpp"
#include "common/world.hpp"

int main(int argc, char** argv) {
  const std::string program = "ch01_ray_casting";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    std::string aov_name = "shaded", pixel_name = "area";
    ris::Cli cli(
        program,
        "Ray casting: the POV-Ray camera, the closest hit, and AOVs (one sample per pixel).");
    cli.add_choice("aov", {"shaded", "normal", "albedo", "depth"}, &aov_name,
                   "what a hit shows (default shaded: an eye light)");
    cli.add_choice(
        "pixel", {"area", "centre"}, &pixel_name,
        "film position: uniform over the pixel (default, the measuring equation) or its centre");
    cli.add_render_options(&opt);
    cli.parse(argc, argv);
    if (!opt.spp_given) opt.spp = 1;  // ray casting: one sample per pixel by default

    double load_seconds = 0;
    std::optional<ris::Scene> loaded = ris::load_chapter_scene(opt, &load_seconds);
    if (!loaded) return 2;
    ris::Scene& scene = *loaded;

    std::optional<ris::Image> ref = ris::load_reference_or_exit(program, opt);
    const ris::World world(scene, opt.threads);
    for (const std::string& w : world.warnings()) std::cerr << w << "\n";

    ris::ch01::RayCaster caster{
        world,
        scene.camera,
        opt.width,
        opt.height,
        *ris::ch01::parse_aov(aov_name),
        pixel_name == "centre" ? ris::ch01::PixelSampling::Centre : ris::ch01::PixelSampling::Area};
    ris::install_interrupt_handler();
    ris::RenderSettings rs = ris::render_settings(opt);
    rs.reference = ref ? &*ref : nullptr;
    ris::Film film(opt.width, opt.height);
    ris::RenderResult r = ris::render(rs, film, std::cref(caster));

    ris::ChapterOutput out(program, opt);
    out.load_seconds = load_seconds;
    out.build_seconds = world.build_seconds();
    out.effects = {};  // ch01 samples none of the effects: pinhole at time 0, no lights
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("aov").value(aov_name);
      j.key("pixel").value(pixel_name);
      j.key("scene_effects").begin_array();
      for (const std::string& e : scene.effects.names()) j.value(e);
      j.end_array();
    };
    return ris::write_outputs(out, film.mean_image(), r, ref ? &*ref : nullptr);
  });
}
