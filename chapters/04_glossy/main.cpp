// ch04_glossy: light reflected by glossy (modified Phong) and diffuse surfaces, estimated by
// sampling the BSDF lobe, the cosine or the uniform hemisphere; perfect mirrors and glass are
// followed by the camera ray. The idea is in glossy.hpp; README.md says what to look at.
#include <iostream>
#include <optional>
#include <string>

#include "chapters/04_glossy/glossy.hpp"
#include "common/chapter_scene.hpp"
#include "common/cli.hpp"
#include "common/film.hpp"
#include "common/output.hpp"
#include "common/render.hpp"
#include "common/world.hpp"

int main(int argc, char** argv) {
  const std::string program = "ch04_glossy";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    std::string sampling_name = "lobe";
    int bsdf_samples = 1;
    ris::Cli cli(program,
                 "Glossy reflection: the emission reflected by Phong and Lambert lobes, by BSDF "
                 "sampling of the lobe, the cosine or the uniform hemisphere; mirrors followed.");
    cli.add_choice("bsdf-sampling", {"lobe", "cosine", "uniform"}, &sampling_name,
                   "how reflected directions are drawn (default lobe)");
    cli.add_int("bsdf-samples", &bsdf_samples,
                "BSDF directions per pixel sample and vertex (default 1)", 1, 1 << 16);
    cli.add_render_options(&opt);
    cli.parse(argc, argv);

    double load_seconds = 0;
    std::optional<ris::Scene> loaded = ris::load_chapter_scene(opt, &load_seconds);
    if (!loaded) return 2;
    ris::Scene& scene = *loaded;

    std::optional<ris::Image> ref = ris::load_reference_or_exit(program, opt);
    const ris::World world(scene, opt.threads);
    for (const std::string& w : world.warnings()) std::cerr << w << "\n";

    const ris::ch04::GlossyRadiance radiance{world,
                                             scene.camera,
                                             opt.width,
                                             opt.height,
                                             *ris::ch04::parse_bsdf_sampling(sampling_name),
                                             bsdf_samples,
                                             scene.effects.motion_blur};
    ris::install_interrupt_handler();
    ris::RenderSettings rs = ris::render_settings(opt);
    rs.reference = ref ? &*ref : nullptr;
    ris::Film film(opt.width, opt.height);
    ris::RenderResult r = ris::render(rs, film, std::cref(radiance));

    ris::ChapterOutput out(program, opt);
    out.load_seconds = load_seconds;
    out.build_seconds = world.build_seconds();
    // Point lights are delta lights: BSDF rays never hit them (chapter 07 samples them).
    ris::Effects simulated = scene.effects;
    simulated.point_lights = false;
    out.effects = simulated.names();
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("bsdf_sampling").value(sampling_name);
      j.key("bsdf_samples").value(bsdf_samples);
      j.key("max_mirror_bounces").value(ris::ch04::kMaxMirrorBounces);
    };
    return ris::write_outputs(out, film.mean_image(), r, ref ? &*ref : nullptr);
  });
}
