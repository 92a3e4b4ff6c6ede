// ch10_path_mis: the reference path tracer. Next-event estimation and BSDF sampling at every
// vertex, combined by multiple importance sampling; every effect of every scene. The idea is in
// path_mis.hpp; README.md says what to look at.
#include <functional>
#include <string>

#include "chapters/10_path_mis/path_mis.hpp"
#include "common/lights/lights.hpp"
#include "common/mis/mis.hpp"
#include "common/run/chapter_run.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"

int main(int argc, char** argv) {
  const std::string program = "ch10_path_mis";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    int max_depth = ris::ch10::kDefaultMaxDepth;
    std::string heuristic_name = "power";
    std::string light_sampling = "solid-angle";
    ris::MisParams mis;
    ris::Cli cli(program,
                 "The reference path tracer: next-event estimation and BSDF sampling at every "
                 "vertex, combined by multiple importance sampling (Veach 1997, ch. 9).");
    cli.add_int("max-depth", &max_depth,
                "at most this many scattering events per path (default 32; 0: emitters only)", 0,
                ris::ch10::kMaxDepthLimit);
    cli.add_choice("heuristic", {"balance", "power", "cutoff", "maximum"}, &heuristic_name,
                   "how the two strategies are weighted (default power)");
    cli.add_float("beta", &mis.beta, "the power heuristic's exponent (default 2)", 1e-3f, 64.0f);
    cli.add_float("alpha", &mis.alpha, "the cutoff heuristic's threshold (default 0.1)", 0.0f, 1.0f);
    cli.add_choice("light-sampling", {"area", "solid-angle"}, &light_sampling,
                   "how a point on an area light is chosen (default solid-angle)");
    cli.add_render_options(&opt);
    cli.add_light_selection(&opt);
    cli.parse(argc, argv);
    mis.heuristic = *ris::parse_heuristic(heuristic_name);

    ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(10));
    if (!run.load_scene(true)) return 2;  // true: ch10 simulates an environment (background)
    if (!run.load_lights(ris::parse_light_sampling_mode(light_sampling), "are found by BSDF rays alone"))
      return 2;
    run.build_world();

    const ris::ch10::PathMis path{run.world(), run.lights(), run.camera_rays(), max_depth, mis};

    ris::ChapterOutput out = run.output();
    out.effects = run.effects().names();  // every effect of every scene
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("max_depth").value(max_depth);
      j.key("heuristic").value(heuristic_name);
      j.key("beta").value(static_cast<double>(mis.beta));
      j.key("alpha").value(static_cast<double>(mis.alpha));
      j.key("light_sampling").value(light_sampling);
    };
    return run.render_and_write(out, std::cref(path));
  });
}
