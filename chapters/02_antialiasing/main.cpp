// ch02_antialiasing: the pixel integral, estimated with random, stratified or Sobol film positions
// and a box, tent or Gaussian filter (filter importance sampling). The idea is in antialiasing.hpp;
// README.md says what to look at.
#include <iostream>
#include <optional>
#include <string>

#include "chapters/02_antialiasing/antialiasing.hpp"
#include "common/chapter_scene.hpp"
#include "common/cli.hpp"
#include "common/film.hpp"
#include "common/output.hpp"
#include "common/render.hpp"
#include "common/world.hpp"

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

    double load_seconds = 0;
    std::optional<ris::Scene> loaded = ris::load_chapter_scene(opt, &load_seconds);
    if (!loaded) return 2;
    ris::Scene& scene = *loaded;

    std::optional<ris::Image> ref = ris::load_reference_or_exit(program, opt);
    const ris::World world(scene, opt.threads);
    for (const std::string& w : world.warnings()) std::cerr << w << "\n";

    const ris::FilterKind filter = *ris::parse_filter_kind(filter_name);
    const ris::SamplerKind sampler = *ris::parse_sampler_kind(sampler_name);
    const ris::ch02::SceneAntialiaser antialiaser{
        ris::ch02::SceneRadiance{world, ris::ch02::pinhole(scene.camera), opt.width, opt.height},
        filter};
    ris::install_interrupt_handler();
    ris::RenderSettings rs = ris::render_settings(opt, sampler);
    rs.reference = ref ? &*ref : nullptr;
    ris::Film film(opt.width, opt.height);
    ris::RenderResult r = ris::render(rs, film, std::cref(antialiaser));

    ris::ChapterOutput out(program, opt);
    out.load_seconds = load_seconds;
    out.build_seconds = world.build_seconds();
    out.effects = {};  // only the pixel integral: pinhole at time 0, no lights
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("sampler").value(sampler_name);
      j.key("filter").value(filter_name);
      j.key("filter_radius").value(static_cast<double>(ris::filter_radius(filter)));
      j.key("shading").value("albedo |cos| + emission");
    };
    return ris::write_outputs(out, film.mean_image(), r, ref ? &*ref : nullptr);
  });
}
