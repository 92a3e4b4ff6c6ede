// ch05_depth_of_field: the thin lens. Film positions from a pixel filter (chapter 02), lens points
// on the disc of radius aperture/4, rays towards the plane of focus. The idea is in thin_lens.hpp;
// README.md says what to look at.
#include <functional>
#include <string>

#include "chapters/05_depth_of_field/thin_lens.hpp"
#include "common/run/chapter_run.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"

int main(int argc, char** argv) {
  const std::string program = "ch05_depth_of_field";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    std::string sampler_name = "sobol", filter_name = "box";
    ris::Cli cli(program,
                 "Depth of field: a thin lens focused on the plane at the scene's focal distance.");
    cli.add_choice("sampler", {"random", "stratified", "sobol"}, &sampler_name,
                   "how the pixel and lens dimensions are sampled (default sobol)");
    cli.add_choice("filter", {"box", "tent", "gaussian"}, &filter_name,
                   "pixel filter, by filter importance sampling (default box)");
    cli.add_render_options(&opt);
    cli.parse(argc, argv);

    ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(5));
    if (!run.load_scene()) return 2;
    run.build_world();

    // The lens; the camera at shutter time 0: motion blur is chapter 06.
    const ris::ch05::DepthOfField dof{
        ris::ch05::LensRadiance{run.world(), run.camera_rays()},
        *ris::parse_filter_kind(filter_name)};

    const ris::CameraDesc& cam = dof.radiance.camera.camera;
    ris::ChapterOutput out = run.output();
    if (cam.has_lens()) out.effects = {"depth_of_field"};
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("sampler").value(sampler_name);
      j.key("filter").value(filter_name);
      j.key("lens_radius").value(cam.has_lens() ? static_cast<double>(cam.lens_radius()) : 0.0);
      j.key("focal_distance").value(static_cast<double>(cam.focal_distance));
      j.key("shading").value("albedo |cos| + emission");
    };
    return run.render_and_write(out, std::cref(dof), *ris::parse_sampler_kind(sampler_name));
  });
}
