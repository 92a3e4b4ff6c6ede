// ch04_glossy: light reflected by glossy (modified Phong) and diffuse surfaces, estimated by
// sampling the BSDF lobe, the cosine or the uniform hemisphere; perfect mirrors and glass are
// followed by the camera ray. The idea is in glossy.hpp; README.md says what to look at.
#include <functional>
#include <string>

#include "chapters/04_glossy/glossy.hpp"
#include "common/run/chapter_run.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"

int main(int argc, char** argv) {
  const std::string program = "ch04_glossy";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    std::string sampling_name = "lobe";
    int bsdf_samples = 1, branch = 0, max_depth = 3;
    ris::Cli cli(program,
                 "Glossy reflection: the emission reflected by Phong and Lambert lobes, by BSDF "
                 "sampling of the lobe, the cosine or the uniform hemisphere; mirrors followed.");
    cli.add_choice("bsdf-sampling", {"lobe", "cosine", "uniform"}, &sampling_name,
                   "how reflected directions are drawn (default lobe)");
    cli.add_int("bsdf-samples", &bsdf_samples,
                "BSDF directions per pixel sample and vertex (default 1)", 1, 1 << 16);
    cli.add_int("branch", &branch,
                "Cook's distribution ray tracing: N directions at every non-delta vertex, each "
                "continued, up to --max-depth (1 + N + ... + N^K rays a camera ray)",
                1, 1 << 10);
    cli.add_int("max-depth", &max_depth,
                "the most scattering events of a path of Cook's estimator (default 3; alone: "
                "--branch 1, a path tracer with BSDF sampling)",
                0, 64);
    cli.add_render_options(&opt);
    cli.add_check([&]() -> std::string {
      if ((cli.given("branch") || cli.given("max-depth")) && cli.given("bsdf-samples"))
        return "--branch and --max-depth choose Cook's estimator, which draws N = --branch "
               "directions at every vertex: --bsdf-samples is the one-bounce estimator's";
      return "";
    });
    cli.parse(argc, argv);
    if (cli.given("max-depth") && !cli.given("branch")) branch = 1;

    ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(4));
    if (!run.load_scene()) return 2;
    run.build_world();

    const ris::ch04::BsdfSampling strategy = *ris::ch04::parse_bsdf_sampling(sampling_name);
    const ris::CameraRays camera = run.camera_rays();
    const ris::ch04::GlossyRadiance radiance{run.world(), camera, strategy, bsdf_samples};
    const ris::ch04::BranchingRadiance branching{run.world(), camera, strategy, branch, max_depth};

    ris::ChapterOutput out = run.output();
    // Point lights are delta lights: BSDF rays never hit them (chapter 07 samples them).
    ris::Effects simulated = run.effects();
    simulated.point_lights = false;
    out.effects = simulated.names();
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("bsdf_sampling").value(sampling_name);
      if (branch > 0) {
        j.key("branch").value(branch);
        j.key("max_depth").value(max_depth);
        j.key("rays_per_camera_ray_closed_scene")
            .value(ris::ch04::branching_rays(branch, max_depth));
      } else {
        j.key("bsdf_samples").value(bsdf_samples);
        j.key("max_mirror_bounces").value(ris::ch04::kMaxMirrorBounces);
      }
    };
    if (branch > 0) return run.render_and_write(out, std::cref(branching));
    return run.render_and_write(out, std::cref(radiance));
  });
}
