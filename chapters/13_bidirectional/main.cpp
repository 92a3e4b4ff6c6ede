// ch13_bidirectional: bidirectional path tracing. A camera subpath and a light subpath per pixel
// sample, every connection strategy (s, t) of the paths they make, combined by multiple
// importance sampling. The idea is in bidirectional.hpp; README.md says what to look at.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "chapters/13_bidirectional/bidirectional.hpp"
#include "chapters/13_bidirectional/strategy_images.hpp"
#include "common/image/film.hpp"
#include "common/image/image_io.hpp"
#include "common/image/metrics.hpp"
#include "common/lights/lights.hpp"
#include "common/mis/mis.hpp"
#include "common/roulette/roulette.hpp"
#include "common/run/chapter_run.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"
#include "common/run/render.hpp"

namespace {

// --strategies-out keeps two films per strategy: at most this depth (20 strategies, 40 films).
constexpr int kMaxStrategyImageDepth = 4;

// "S,T" with S >= 0 and T >= 1 (t = 0 would need a light path to hit the lens).
std::string parse_strategy(const std::string& text, int* s, int* t) {
  int a = -1, b = -1;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d,%d%c", &a, &b, &tail) != 2 || a < 0 || b < 1 || a > 1024 ||
      b > 1024)
    return "--strategy: expected S,T with S >= 0 and T >= 1 (e.g. 1,2), got '" + text + "'";
  *s = a;
  *t = b;
  return "";
}

// Writes strategy (s, t)'s weighted and unweighted images into dir as sS_tT.{pfm,png} and
// sS_tT_unweighted.{pfm,png}; false (after printing the error) when a file cannot be written.
bool write_strategy_images(const std::string& program, const std::string& dir,
                           const ris::ch13::StrategyImages& images, uint64_t samples) {
  for (int n = 2; n <= images.max_depth() + 2; ++n)
    for (int s = 0; s < n; ++s) {
      const int t = n - s;
      const std::string stem = dir + "/s" + std::to_string(s) + "_t" + std::to_string(t);
      try {
        for (const char* ext : {".pfm", ".png"}) {
          ris::write_image(stem + ext, ris::ch13::film_image(images.weighted(s, t), samples));
          ris::write_image(stem + "_unweighted" + ext,
                           ris::ch13::film_image(images.unweighted(s, t), samples));
        }
      } catch (const std::exception& e) {
        std::cerr << program << ": error: " << e.what() << "\n";
        return false;
      }
    }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string program = "ch13_bidirectional";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    ris::ch13::Options o;
    std::string heuristic_name = "power", light_sampling = "solid-angle", rr_name = "albedo";
    std::string strategies_out;
    ris::Cli cli(
        program,
        "Bidirectional path tracing: a camera and a light subpath per pixel sample, every "
        "connection strategy (s, t), combined by multiple importance sampling (Veach 1997, "
        "ch. 10).");
    cli.add_int("max-depth", &o.max_depth,
                "at most this many scattering events per path (default 32; 0: emitters only)", 0,
                ris::ch13::kMaxDepthLimit);
    cli.add_choice("heuristic", {"balance", "power", "cutoff", "maximum"}, &heuristic_name,
                   "how the strategies of a path are weighted (default power)");
    cli.add_float("beta", &o.mis.beta, "the power heuristic's exponent (default 2)", 1e-3f, 64.0f);
    cli.add_float("alpha", &o.mis.alpha, "the cutoff heuristic's threshold (default 0.1)", 0.0f,
                  1.0f);
    cli.add_choice(
        "light-sampling", {"area", "solid-angle"}, &light_sampling,
        "how next-event estimation (s = 1) picks a point on a light (default solid-angle)");
    cli.add_choice(
        "rr", {"none", "constant", "albedo", "throughput"}, &rr_name,
        "how both subpaths end besides --max-depth (default albedo: joins cost the product of "
        "the subpaths' lengths)");
    cli.add_float("rr-p", &o.roulette.kill_p, "constant: the kill probability (default 0.3)", 0.0f,
                  0.99f);
    cli.add_float(
        "rr-threshold", &o.roulette.threshold,
        "throughput: survive with min(1, throughput / threshold), the throughput relative "
        "to the subpath's start (default 0.01)",
        1e-6f, 1e6f);
    cli.add_int("rr-start", &o.roulette.start_vertex,
                "roulette from this subpath vertex on (1: the first hit; default 1)", 1, 1 << 20);
    cli.add_custom(
        "strategy", "S,T",
        "render only strategy (S, T), unweighted: S light and T camera subpath vertices",
        [&](const std::string& text) { return parse_strategy(text, &o.only_s, &o.only_t); });
    cli.add_string("strategies-out", &strategies_out,
                   "also write every strategy's weighted and unweighted image into this directory "
                   "(sS_tT.pfm/.png, sS_tT_unweighted.pfm/.png; --max-depth <= 4)");
    cli.add_render_options(&opt);
    cli.add_light_selection(&opt);
    cli.add_check([&]() -> std::string {
      if (!strategies_out.empty() && o.max_depth > kMaxStrategyImageDepth)
        return "--strategies-out keeps two images per strategy: it takes --max-depth <= " +
               std::to_string(kMaxStrategyImageDepth);
      if (!strategies_out.empty() && o.single())
        return "--strategies-out and --strategy exclude each other";
      if (o.single() && o.only_s + o.only_t - 2 > o.max_depth)
        return "--strategy " + std::to_string(o.only_s) + "," + std::to_string(o.only_t) +
               " makes paths of " + std::to_string(o.only_s + o.only_t - 2) +
               " scattering events: more than --max-depth " + std::to_string(o.max_depth);
      if (!strategies_out.empty() && std::filesystem::exists(strategies_out) &&
          !std::filesystem::is_directory(strategies_out))
        return "--strategies-out " + strategies_out + ": is not a directory";
      return "";
    });
    cli.parse(argc, argv);
    o.mis.heuristic = *ris::parse_heuristic(heuristic_name);
    o.roulette.mode = *ris::parse_roulette_mode(rr_name);

    // The render's film holds splats (t = 1); --strategies-out two more per strategy (counted here
    // as if all held splats: an upper bound).
    const int strategy_films =
        strategies_out.empty() ? 0 : 2 * ris::ch13::StrategyImages::count(o.max_depth);
    ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(13), {1 + strategy_films, ris::Film::Splats::Yes});
    if (!run.load_scene()) return 2;
    if (!run.load_lights(ris::parse_light_sampling_mode(light_sampling),
                         "are found by the camera subpaths alone"))
      return 2;
    run.build_world();
    const ris::Scene& scene = run.scene();
    if (!strategies_out.empty()) {
      std::error_code error;
      std::filesystem::create_directories(strategies_out, error);
      if (error) {
        std::cerr << program << ": error: --strategies-out " << strategies_out << ": "
                  << error.message() << "\n";
        return 2;
      }
    }

    const ris::RenderSettings rs = run.render_settings();
    ris::Film film(opt.width, opt.height, ris::Film::Splats::Yes);
    std::unique_ptr<ris::ch13::StrategyImages> images;
    if (!strategies_out.empty())
      images = std::make_unique<ris::ch13::StrategyImages>(opt.width, opt.height, o.max_depth);
    const ris::ch13::Bidirectional tracer(run.world(), run.lights(), run.camera_rays(), o, &film,
                                          images.get(), ris::resolve_thread_count(rs.threads));
    // The error after each pass is that of the image with its splats (the render loop's own would
    // miss the t = 1 strategies).
    const ris::Image* ref = run.reference();
    std::vector<ris::ConvergencePoint> convergence;
    auto after_pass = [&](const ris::RenderResult& so_far, const ris::Film& f) {
      if (ref)
        convergence.push_back({so_far.spp, so_far.seconds,
                               ris::rmse(ris::ch13::film_image(f, so_far.samples), *ref)});
    };
    ris::RenderResult r = ris::render(rs, film, std::cref(tracer), after_pass);
    r.convergence = convergence;
    const uint64_t nonfinite_paths = r.nonfinite;
    r.nonfinite += film.nonfinite_splats();
    if (images && !write_strategy_images(program, strategies_out, *images, r.samples)) return 1;

    ris::ChapterOutput out = run.output();
    ris::Effects simulated = run.effects();  // point lights only when there are lights to sample
    if (run.lights().empty()) simulated.point_lights = false;
    out.effects = simulated.names();
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("max_depth").value(o.max_depth);
      j.key("strategies")
          .value(o.single() ? std::to_string(o.only_s) + "," + std::to_string(o.only_t) : "all");
      j.key("heuristic").value(o.single() ? "none (one strategy, unweighted)" : heuristic_name);
      j.key("beta").value(static_cast<double>(o.mis.beta));
      j.key("alpha").value(static_cast<double>(o.mis.alpha));
      j.key("light_sampling").value(light_sampling);
      j.key("rr").value(rr_name);
      j.key("rr_p").value(static_cast<double>(o.roulette.kill_p));
      j.key("rr_threshold").value(static_cast<double>(o.roulette.threshold));
      j.key("rr_start").value(o.roulette.start_vertex);
      j.key("camera").value(scene.camera.projection != ris::CameraDesc::Projection::Perspective
                                ? "orthographic (no t = 1 strategy)"
                            : scene.camera.has_lens() ? "thin lens"
                                                      : "pinhole");
      j.key("nonfinite_paths").value(nonfinite_paths);
      j.key("nonfinite_splats").value(film.nonfinite_splats());
      if (images) j.key("strategies_out").value(strategies_out);
    };
    return run.write(out, ris::ch13::film_image(film, r.samples), r);
  });
}
