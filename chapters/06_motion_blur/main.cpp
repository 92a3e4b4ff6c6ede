// ch06_motion_blur: the shutter. One time per camera ray over [0, 1], the camera and the moving
// shapes where they are at that time, plus the pixel filter and the thin lens when the scene has
// one. The idea is in shutter.hpp; README.md says what to look at.
#include <iostream>
#include <optional>
#include <string>

#include "chapters/06_motion_blur/shutter.hpp"
#include "common/chapter_scene.hpp"
#include "common/cli.hpp"
#include "common/film.hpp"
#include "common/output.hpp"
#include "common/render.hpp"
#include "common/world.hpp"

int main(int argc, char** argv) {
  const std::string program = "ch06_motion_blur";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    std::string sampler_name = "sobol", filter_name = "box";
    ris::Cli cli(
        program,
        "Motion blur: one shutter time per camera ray; moving shapes and a moving camera.");
    cli.add_choice("sampler", {"random", "stratified", "sobol"}, &sampler_name,
                   "how the pixel, time and lens dimensions are sampled (default sobol)");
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

    const ris::ch06::MotionBlur blur{
        ris::ch06::ShutterRadiance{world, scene, opt.width, opt.height, scene.effects.motion_blur},
        *ris::parse_filter_kind(filter_name)};
    ris::install_interrupt_handler();
    ris::RenderSettings rs = ris::render_settings(opt, *ris::parse_sampler_kind(sampler_name));
    rs.reference = ref ? &*ref : nullptr;
    ris::Film film(opt.width, opt.height);
    ris::RenderResult r = ris::render(rs, film, std::cref(blur));

    const ris::CameraDesc& cam = scene.camera;
    ris::ChapterOutput out(program, opt);
    out.load_seconds = load_seconds;
    out.build_seconds = world.build_seconds();
    if (cam.has_lens()) out.effects.push_back("depth_of_field");
    if (scene.effects.motion_blur) out.effects.push_back("motion_blur");
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("sampler").value(sampler_name);
      j.key("filter").value(filter_name);
      j.key("shutter").value(scene.effects.motion_blur ? "[0, 1], one uniform time per ray"
                                                       : "none");
      j.key("lens_radius").value(cam.has_lens() ? static_cast<double>(cam.lens_radius()) : 0.0);
      j.key("focal_distance").value(static_cast<double>(cam.focal_distance));
      j.key("shading").value("albedo |cos| + emission");
    };
    return ris::write_outputs(out, film.mean_image(), r, ref ? &*ref : nullptr);
  });
}
