// ch03_area_lights: direct light only, soft shadows; lights chosen by power or uniformly, points on
// them by area or by solid angle. The idea is in direct_light.hpp; README.md says what to look at.
#include <functional>
#include <string>

#include "chapters/03_area_lights/direct_light.hpp"
#include "common/lights/lights.hpp"
#include "common/run/chapter_run.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"

int main(int argc, char** argv) {
  const std::string program = "ch03_area_lights";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    std::string mode_name = "solid-angle";
    int light_samples = 1;
    ris::Cli cli(program,
                 "Area lights: direct light only, soft shadows; the light sampled by area or by "
                 "solid angle.");
    cli.add_choice("light-sampling", {"area", "solid-angle"}, &mode_name,
                   "how a point on the chosen light is drawn (default solid-angle)");
    cli.add_int("light-samples", &light_samples,
                "light samples (shadow rays) per pixel sample (default 1)", 1, 1 << 16);
    cli.add_render_options(&opt);
    cli.add_light_selection(&opt);
    cli.parse(argc, argv);

    ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(3));
    if (!run.load_scene()) return 2;
    if (!run.load_lights(ris::parse_light_sampling_mode(mode_name), "light nothing in direct light"))
      return 2;
    run.build_world();

    const ris::ch03::DirectLighting integrator{run.world(), run.lights(), run.camera_rays(),
                                               light_samples};

    ris::ChapterOutput out = run.output();
    // What was simulated: the scene's lights (only when there is something to sample); of the
    // camera, the pinhole at time 0. Glossy shows as Phong direct light; mirrors and glass do not.
    ris::Effects simulated = run.effects();
    simulated.specular = false;
    if (run.lights().empty())
      simulated.area_lights = simulated.point_lights = simulated.emissive_surfaces = simulated.glossy = false;
    out.effects = simulated.names();
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("light_sampling").value(mode_name);
      j.key("light_samples").value(light_samples);
    };
    return run.render_and_write(out, std::cref(integrator));
  });
}
