// ch07_mis: direct light by light sampling, BSDF sampling, or both combined by multiple importance
// sampling (balance, power, cutoff, maximum heuristics; multi-sample or one-sample). The idea is in
// mis_direct.hpp (the pixel sample around it: mis_radiance.hpp); README.md says what to look at.
#include <exception>
#include <functional>
#include <iostream>
#include <string>

#include "chapters/07_mis/mis_radiance.hpp"
#include "chapters/07_mis/stderr_csv.hpp"
#include "common/image/film.hpp"
#include "common/image/image_io.hpp"
#include "common/lights/lights.hpp"
#include "common/run/chapter_run.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"
#include "common/run/render.hpp"

int main(int argc, char** argv) {
  const std::string program = "ch07_mis";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    std::string strategy_name = "mis", heuristic_name = "power", sampling_name = "area";
    std::string stderr_csv, film_position = "jittered";
    ris::ch07::MisOptions mis;
    ris::Cli cli(program,
                 "Direct light by light sampling, BSDF sampling, or multiple importance sampling "
                 "of both (Veach 1997, ch. 9).");
    cli.add_choice("strategy", {"light", "bsdf", "mis"}, &strategy_name,
                   "sample the emitters, the BSDF, or both combined by MIS (default mis)");
    cli.add_choice("heuristic", {"balance", "power", "cutoff", "maximum"}, &heuristic_name,
                   "the MIS weighting heuristic (default power)");
    cli.add_float("beta", &mis.params.beta, "power heuristic exponent (default 2)", 0.01f, 100.0f);
    cli.add_float("alpha", &mis.params.alpha, "cutoff heuristic threshold (default 0.1)", 0.0f,
                  1.0f);
    cli.add_int("light-samples", &mis.light_samples,
                "light samples per pixel sample and vertex (default 1)", 1, 1 << 16);
    cli.add_int("bsdf-samples", &mis.bsdf_samples,
                "BSDF samples per pixel sample and vertex (default 1)", 1, 1 << 16);
    cli.add_flag("one-sample", &mis.one_sample,
                 "one-sample MIS: one technique per vertex, the light chosen with probability "
                 "light-samples / (light-samples + bsdf-samples)");
    cli.add_choice("light-sampling", {"area", "solid-angle"}, &sampling_name,
                   "how a point on the chosen light is drawn (default area, as in Veach 1997)");
    cli.add_choice("film-position", {"jittered", "center"}, &film_position,
                   "jittered over the pixel (box filter, default) or always its centre, so that a "
                   "pixel's variance is the direct-light estimator's alone");
    cli.add_string("stderr-csv", &stderr_csv,
                   "write px,py,distance,mean,std_dev,std_error per pixel (experiment 2d)");
    cli.add_render_options(&opt);
    cli.add_light_selection(&opt);
    cli.add_check([&] {
      return mis.one_sample && strategy_name != "mis"
                 ? std::string("--one-sample needs --strategy mis")
                 : std::string();
    });
    cli.parse(argc, argv);
    mis.strategy = strategy_name == "light"  ? ris::ch07::Strategy::Light
                   : strategy_name == "bsdf" ? ris::ch07::Strategy::Bsdf
                                             : ris::ch07::Strategy::Mis;
    mis.params.heuristic = *ris::parse_heuristic(heuristic_name);

    ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(7));
    if (!run.load_scene()) return 2;
    if (!run.load_lights(ris::parse_light_sampling_mode(sampling_name),
                         mis.strategy != ris::ch07::Strategy::Bsdf ? "are seen by BSDF samples only" : ""))
      return 2;
    run.build_world();
    const ris::Scene& scene = run.scene();
    const ris::Lights& lights = run.lights();

    const ris::ch07::MisRadiance radiance{run.world(), lights, run.camera_rays(), mis,
                                          film_position == "center"};
    ris::Film film(opt.width, opt.height);
    const ris::RenderResult r = ris::render(run.render_settings(), film, std::cref(radiance));

    ris::ChapterOutput out = run.output();
    // Delta lights are reached only by light samples: BSDF sampling alone does not simulate them.
    ris::Effects simulated = run.effects();
    if (mis.n_light() == 0 || lights.empty()) simulated.point_lights = false;
    out.effects = simulated.names();
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("strategy").value(strategy_name);
      j.key("heuristic").value(heuristic_name);
      j.key("beta").value(mis.params.beta);
      j.key("alpha").value(mis.params.alpha);
      j.key("light_samples").value(mis.n_light());
      j.key("bsdf_samples").value(mis.n_bsdf());
      j.key("one_sample").value(mis.one_sample);
      j.key("light_sampling").value(sampling_name);
      j.key("film_position").value(film_position);
      j.key("max_delta_bounces").value(ris::ch07::kMaxDeltaBounces);
    };
    if (!stderr_csv.empty())
      out.more_files = [&](ris::OutputFiles& files) {
        files.add_bytes(stderr_csv, ris::ch07::stderr_csv(film, run.world(), lights, scene.camera));
      };
    return run.write(out, film.mean_image(), r);
  });
}
