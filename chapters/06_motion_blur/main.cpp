// ch06_motion_blur: the shutter. One time per camera ray over [0, 1], the camera and the moving
// shapes where they are at that time, plus the pixel filter and the thin lens when the scene has
// one. The idea is in shutter.hpp; README.md says what to look at.
#include <functional>
#include <string>

#include "chapters/06_motion_blur/shutter.hpp"
#include "common/run/chapter_run.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"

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

    ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(6));
    if (!run.load_scene()) return 2;
    run.build_world();
    const ris::Scene& scene = run.scene();

    const ris::ch06::MotionBlur blur{ris::ch06::ShutterRadiance{run.world(), run.camera_rays()},
                                     *ris::parse_filter_kind(filter_name)};

    const ris::CameraDesc& cam = scene.camera;
    ris::ChapterOutput out = run.output();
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
    return run.render_and_write(out, std::cref(blur), *ris::parse_sampler_kind(sampler_name));
  });
}
