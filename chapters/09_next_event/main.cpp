// ch09_next_event: path tracing with next-event estimation: a light chosen (by power or uniformly)
// and a shadow ray at every vertex; BSDF-sampled rays do not count the emitters again. The idea is
// in next_event.hpp; README.md says what to look at.
#include <functional>
#include <string>

#include "chapters/09_next_event/next_event.hpp"
#include "common/lights/lights.hpp"
#include "common/run/chapter_run.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"

int main(int argc, char** argv) {
  const std::string program = "ch09_next_event";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    int max_depth = ris::ch09::kDefaultMaxDepth;
    std::string mode_name = "solid-angle";
    ris::Cli cli(program,
                 "Path tracing with next-event estimation: a light sample and a shadow ray at "
                 "every vertex, emitters hit by BSDF rays not counted twice.");
    cli.add_int("max-depth", &max_depth,
                "at most this many scattering events per path (0: emitters seen directly, 1: "
                "direct light; default 32)",
                0, 1024);
    cli.add_choice("light-sampling", {"area", "solid-angle"}, &mode_name,
                   "how a point on the chosen light is drawn (default solid-angle)");
    cli.add_render_options(&opt);
    cli.add_light_selection(&opt);
    cli.parse(argc, argv);

    ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(9));
    if (!run.load_scene()) return 2;
    if (!run.load_lights(ris::parse_light_sampling_mode(mode_name), "are found by BSDF sampling only"))
      return 2;
    run.build_world();

    const ris::ch09::NextEventTracer tracer{run.world(), run.lights(), run.camera_rays(),
                                            max_depth};

    ris::ChapterOutput out = run.output();
    out.effects = run.effects().names();  // every effect: its camera, lights and materials
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("sampling").value("nee");
      j.key("max_depth").value(max_depth);
      j.key("light_sampling").value(mode_name);
    };
    return run.render_and_write(out, std::cref(tracer));
  });
}
