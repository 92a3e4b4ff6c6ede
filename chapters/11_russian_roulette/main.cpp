// ch11_russian_roulette: the NEE + MIS path tracer whose paths end by a fixed depth or by Russian
// roulette (constant, albedo, throughput, efficiency-optimised). The idea is in
// common/roulette/roulette.hpp, efficiency_roulette.hpp and path_rr.hpp; README.md says what to
// look at.
#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "chapters/11_russian_roulette/efficiency_roulette.hpp"
#include "chapters/11_russian_roulette/path_rr.hpp"
#include "common/image/film.hpp"
#include "common/image/image_io.hpp"
#include "common/mis/mis.hpp"
#include "common/roulette/roulette.hpp"
#include "common/run/chapter_run.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"
#include "common/run/render.hpp"

int main(int argc, char** argv) {
  const std::string program = "ch11_russian_roulette";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    std::string rr_name = "throughput";
    float rr_p = 0.3f, rr_threshold = ris::ch11::kPilotThreshold;
    std::string light_sampling = "solid-angle", variance_out;
    int rr_start = 1, max_depth = 1000, pilot_spp = 4;
    bool mis_survival = false;
    std::string heuristic_name = "power";
    ris::Cli cli(
        program,
        "Path tracing (NEE + MIS) whose paths end by a fixed depth or by Russian roulette: "
        "constant, albedo, throughput or efficiency-optimised (Veach 1997, 10.4.1).");
    cli.add_choice("rr", {"none", "constant", "albedo", "albedo-max", "throughput", "efficiency"},
                   &rr_name,
                   "how paths end (default throughput; none: only --max-depth; albedo: q = the "
                   "channel mean of the albedo, albedo-max: its largest channel)");
    cli.add_float("rr-p", &rr_p,
                  "constant: the kill probability p, survivors weigh 1/(1-p) (default 0.3)", 0.0f,
                  0.99f);
    cli.add_float("rr-threshold", &rr_threshold,
                  "throughput: survive with min(1, throughput / threshold) (default 0.01)", 1e-6f,
                  1e6f);
    cli.add_int("rr-start", &rr_start,
                "roulette from this path vertex on (1: the first hit; default 1)", 1, 1 << 20);
    cli.add_int("max-depth", &max_depth,
                "at most this many scattering events (default 1000: a safety cap with roulette)", 0,
                1 << 20);
    cli.add_int("pilot-spp", &pilot_spp, "efficiency: pilot samples per pixel (default 4)", 2, 64);
    cli.add_choice("light-sampling", {"area", "solid-angle"}, &light_sampling,
                   "how next-event estimation picks a point on a light (default solid-angle)");
    cli.add_choice("heuristic", {"balance", "power", "cutoff", "maximum"}, &heuristic_name,
                   "how light and BSDF sampling are weighted (default power)");
    cli.add_flag("mis-survival", &mis_survival,
                 "the BSDF strategy's MIS pdf includes the survival probability q (q p_bsdf, the "
                 "density the path continues with); with --rr none, constant, albedo or albedo-max");
    cli.add_check([&] {
      const auto mode = ris::parse_roulette_mode(rr_name);
      return mis_survival && !ris::survival_known_before_sampling(*mode)
                 ? "--mis-survival needs a survival probability known before the BSDF sample (--rr "
                   "none, constant, albedo or albedo-max), not --rr " + rr_name
                 : std::string();
    });
    cli.add_string("variance-out", &variance_out,
                   "also write each pixel's estimated variance of its mean, s^2/n per channel "
                   "(linear .pfm or .exr): the image's own noise, for standard errors");
    cli.add_render_options(&opt);
    cli.add_light_selection(&opt);
    cli.add_check([&]() -> std::string {
      if (variance_out.empty()) return "";
      if (std::string e = ris::check_output_path("--variance-out", variance_out); !e.empty()) return e;
      const std::string ext = ris::lower_extension(variance_out);
      if (ext != ".pfm" && ext != ".exr") return "--variance-out " + variance_out + ": must be .pfm or .exr";
      for (const std::string& o : opt.outputs)
        if (o == variance_out) return "--variance-out " + variance_out + ": is also an --out";
      return "";
    });
    cli.parse(argc, argv);

    ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(11));
    if (!run.load_scene()) return 2;
    if (!run.load_lights(ris::parse_light_sampling_mode(light_sampling), "are found by BSDF rays alone"))
      return 2;
    run.build_world();

    ris::RouletteParams rp;
    rp.mode = *ris::parse_roulette_mode(rr_name);
    rp.kill_p = rr_p;
    rp.threshold = rr_threshold;
    rp.start_vertex = rr_start;
    rp.survival_in_mis = mis_survival;
    ris::ch11::PathTracerRR tracer{run.world(), run.lights(), run.camera_rays(), max_depth, rp};
    tracer.mis.heuristic = *ris::parse_heuristic(heuristic_name);

    ris::RenderSettings rs = run.render_settings();

    // The efficiency mode's pilot pass (efficiency_roulette.hpp): throughput roulette, other seeds;
    // its time and rays count as the mode's cost.
    ris::ch11::EfficiencyMap map;
    ris::RenderResult pilot_result;
    if (rp.mode == ris::RouletteMode::Efficiency) {
      map = ris::ch11::run_efficiency_pilot(tracer, rs, pilot_spp, &pilot_result);
      tracer.efficiency = &map;
      if (rs.time_budget > 0)
        rs.time_budget = std::max(1e-3, rs.time_budget - pilot_result.seconds);
    }

    ris::Film film(opt.width, opt.height);
    ris::RenderResult r = ris::render(rs, film, std::cref(tracer));
    r.seconds += pilot_result.seconds;
    r.rays += pilot_result.rays;
    r.nonfinite += pilot_result.nonfinite;
    for (ris::ConvergencePoint& c : r.convergence) c.seconds += pilot_result.seconds;
    r.interrupted = r.interrupted || pilot_result.interrupted;

    ris::ChapterOutput out = run.output();
    ris::Effects simulated = run.effects();  // point lights only when there are lights to sample
    if (run.lights().empty()) simulated.point_lights = false;
    out.effects = simulated.names();
    std::vector<float> deltas;
    for (const ris::ch11::BlockEstimate& b : map.blocks()) deltas.push_back(b.delta);
    std::sort(deltas.begin(), deltas.end());
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("rr").value(rr_name);
      j.key("rr_p").value(rr_p);
      j.key("rr_threshold").value(rr_threshold);
      j.key("rr_start").value(rr_start);
      j.key("max_depth").value(max_depth);
      j.key("heuristic").value(heuristic_name);
      j.key("mis_survival").value(mis_survival);
      j.key("light_sampling").value(light_sampling);
      if (rp.mode == ris::RouletteMode::Efficiency) {
        j.key("pilot_spp").value(pilot_spp);
        j.key("pilot_seconds").value(pilot_result.seconds);
        j.key("pilot_rays").value(pilot_result.rays);
        j.key("pilot_block").value(ris::ch11::kPilotBlock);
        if (!deltas.empty()) {
          j.key("delta_min").value(deltas.front());
          j.key("delta_median").value(deltas[deltas.size() / 2]);
          j.key("delta_max").value(deltas.back());
        }
      }
    };
    if (!variance_out.empty())
      out.more_files = [&](ris::OutputFiles& files) {
        files.add_image(variance_out, film.variance_of_mean_image());
      };
    return run.write(out, film.mean_image(), r);
  });
}
