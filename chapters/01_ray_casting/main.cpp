// ch01_ray_casting: one camera ray per pixel sample and its closest hit, shown as an AOV.
// The idea is in ray_casting.hpp; README.md says what to look at.
#include <functional>
#include <string>

#include "chapters/01_ray_casting/ray_casting.hpp"
#include "common/run/chapter_run.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"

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

    ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(1));
    if (!run.load_scene()) return 2;
    run.build_world();
    const ris::Scene& scene = run.scene();

    const ris::ch01::RayCaster caster{
        run.world(),
        run.camera_rays(),  // a pinhole at time 0: the lens is chapter 05, the shutter chapter 06
        *ris::ch01::parse_aov(aov_name),
        pixel_name == "centre" ? ris::ch01::PixelSampling::Centre : ris::ch01::PixelSampling::Area};

    ris::ChapterOutput out = run.output();
    out.effects = {};  // ch01 samples none of the effects: pinhole at time 0, no lights
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("aov").value(aov_name);
      j.key("pixel").value(pixel_name);
      j.key("scene_effects").begin_array();
      for (const std::string& e : scene.effects.names()) j.value(e);
      j.end_array();
    };
    return run.render_and_write(out, std::cref(caster));
  });
}
