// ch02_antialiasing: the pixel integral, estimated with random, stratified or Sobol film positions
// and a box, tent or Gaussian filter (filter importance sampling). The idea is in antialiasing.hpp;
// README.md says what to look at.
#include <functional>
#include <string>

#include "chapters/02_antialiasing/antialiasing.hpp"
#include "common/run/chapter_run.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"

int main(int argc, char** argv) {
  const std::string program = "ch02_antialiasing";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    std::string sampler_name = "random", filter_name = "box";
    ris::Cli cli(program,
                 "Anti-aliasing: the pixel integral with random, stratified or Sobol samples and a "
                 "pixel filter.");
    cli.add_choice("sampler", {"random", "stratified", "sobol"}, &sampler_name,
                   "where the film positions go (default random)");
    cli.add_choice("filter", {"box", "tent", "gaussian"}, &filter_name,
                   "pixel filter, by filter importance sampling (default box)");
    cli.add_render_options(&opt);
    cli.parse(argc, argv);

    ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(2));
    if (!run.load_scene()) return 2;
    run.build_world();

    const ris::FilterKind filter = *ris::parse_filter_kind(filter_name);
    const ris::SamplerKind sampler = *ris::parse_sampler_kind(sampler_name);
    const ris::ch02::SceneAntialiaser antialiaser{
        // Only the pixel integral: the lens is chapter 05, the shutter chapter 06.
        ris::ch02::SceneRadiance{run.world(), run.camera_rays()},
        filter};

    ris::ChapterOutput out = run.output();
    out.effects = {};  // only the pixel integral: pinhole at time 0, no lights
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("sampler").value(sampler_name);
      j.key("filter").value(filter_name);
      j.key("filter_radius").value(static_cast<double>(ris::filter_radius(filter)));
      j.key("shading").value("albedo |cos| + emission");
    };
    return run.render_and_write(out, std::cref(antialiaser), sampler);
  });
}
