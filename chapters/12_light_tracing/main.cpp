// ch12_light_tracing: the shooting solution. Paths start at the lights and every vertex is
// connected to the camera (pinhole or thin lens) and splatted into the film. The idea is in
// light_tracing.hpp; README.md says what to look at.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "chapters/12_light_tracing/light_tracing.hpp"
#include "chapters/12_light_tracing/patch_flux.hpp"
#include "common/image/film.hpp"
#include "common/image/metrics.hpp"
#include "common/lights/lights.hpp"
#include "common/run/chapter_run.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"
#include "common/run/render.hpp"

namespace {

// Why this scene cannot be light traced (or, with --patch-flux, measured on its camera's patch), at
// what the scene file wrote (the camera, the first POV light_source, the first emissive plane; just
// the file for "no lights"), or nothing. Each is exit 2 before anything is rendered.
std::optional<ris::SceneError> unsupported(const ris::Scene& scene, const ris::Lights& lights,
                                           const std::string& file, bool patch, bool lens_hits) {
  auto at = [&](const std::vector<ris::sdl::SourcePos>& where, size_t i, const std::string& why) {
    if (i < where.size() && where[i].file) return ris::SceneError(where[i], why);
    return ris::SceneError(file, 0, 0, why);
  };
  const bool orthographic = scene.camera.projection == ris::CameraDesc::Projection::Orthographic;
  if (patch && !orthographic)
    return at({scene.camera_pos}, 0,
              "--patch-flux measures the rectangle an orthographic camera covers: this camera is perspective");
  if (!patch && orthographic)
    return at({scene.camera_pos}, 0,
              "light tracing needs a perspective camera (an orthographic camera's importance is a delta "
              "in direction: no point connects to it; --patch-flux measures the flux through its rectangle)");
  if (lens_hits && !scene.camera.has_lens())
    return at({scene.camera_pos}, 0,
              "--camera-connection lens-hit needs a thin lens (aperture > 0): a light path hits a pinhole "
              "with probability 0");
  if (!scene.pov_lights.empty())
    return at(scene.pov_light_pos, 0,
              "POV light_source has no emission distribution to shoot from (its irradiance law is not "
              "an emitter's); use ris.inc RectLight, SphereLight, PointLight or emissive surfaces");
  if (lights.unsampled_emitters() > 0) {
    size_t plane = 0;
    while (plane < scene.planes.size() && !scene.materials[scene.planes[plane].material].is_emitter()) ++plane;
    return at(scene.plane_pos, plane, "an infinite emissive plane has no finite power to shoot");
  }
  if (lights.empty()) return ris::SceneError(file, 0, 0, "the scene has no lights to shoot from");
  return std::nullopt;
}

// Renders a sample function that splats into `film`; the convergence points (with --ref) are the
// splatted image's errors after each pass (the render loop's own would measure the returned
// samples), and the film's non-finite splats join the non-finite samples.
ris::RenderResult render_splats(const ris::ChapterRun& run, ris::Film& film, const ris::SampleFunction& sample) {
  const ris::RenderSettings rs = run.render_settings();
  const ris::Image* ref = run.reference();
  std::vector<ris::ConvergencePoint> convergence;
  auto after_pass = [&](const ris::RenderResult& so_far, const ris::Film& f) {
    if (ref)
      convergence.push_back(
          {so_far.spp, so_far.seconds, ris::rmse(ris::ch12::light_tracing_image(f, so_far.samples), *ref)});
  };
  ris::RenderResult r = ris::render(rs, film, sample, after_pass);
  r.convergence = convergence;
  r.nonfinite += film.nonfinite_splats();
  return r;
}

// --patch-flux: the flux through the orthographic camera's rectangle (patch_flux.hpp), by gathering
// or by shooting; the image is the irradiance over the patch.
int measure_patch(const ris::ChapterRun& run, const std::string& estimator) {
  const ris::RenderOptions& opt = run.options();
  const ris::Scene& scene = run.scene();
  const bool gather = estimator == "gather";
  const ris::ch12::SensorPatch patch = ris::ch12::sensor_patch(scene.camera);
  ris::Film film(opt.width, opt.height, gather ? ris::Film::Splats::No : ris::Film::Splats::Yes);
  ris::RenderResult r;
  ris::Image image;
  if (gather) {
    const ris::ch12::PatchGather sample{run.world(), run.lights(), run.camera_rays()};
    r = ris::render(run.render_settings(), film, std::cref(sample));
    image = film.mean_image();
  } else {
    const ris::ch12::PatchShoot sample(run.world(), run.lights(), run.camera_rays(), &film);
    r = render_splats(run, film, std::cref(sample));
    image = ris::ch12::light_tracing_image(film, r.samples);
  }
  const ris::ch12::PatchFlux flux = ris::ch12::patch_flux_of(film, gather ? patch.area : 1.0);

  ris::ChapterOutput out = run.output();
  ris::Effects simulated = run.effects();  // the lights and the shutter: nothing scatters, no lens
  simulated.depth_of_field = simulated.glossy = simulated.specular = false;
  out.effects = simulated.names();
  out.strategy = [&](ris::JsonWriter& j) {
    auto rgb = [&](const char* key, const ris::Rgb& c) {
      j.key(key).begin_array().value(double(c.r)).value(double(c.g)).value(double(c.b)).end_array();
    };
    j.key("patch_flux").value(estimator);
    j.key("measures").value("the direct flux through the orthographic camera's rectangle, W_e = 1");
    j.key("patch_area").value(double(patch.area));
    rgb("flux", flux.flux);
    rgb("flux_std_error", flux.std_error);
    j.key(gather ? "patch_points" : "light_paths").value(r.samples);
  };
  const int status = run.write(out, image, r);
  if (status == 0)
    std::printf("%s: flux through the patch (area %g), %s: (%g, %g, %g) +- (%g, %g, %g)\n", run.program().c_str(),
                double(patch.area), estimator.c_str(), double(flux.flux.r), double(flux.flux.g), double(flux.flux.b),
                double(flux.std_error.r), double(flux.std_error.g), double(flux.std_error.b));
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string program = "ch12_light_tracing";
  return ris::guarded_main(program, [&] {
    ris::RenderOptions opt;
    int max_depth = 32;
    std::string connection_name = "vertex", patch_name;
    ris::Cli cli(program,
                 "Light tracing: paths from the lights, every vertex connected to the camera and "
                 "splatted (the shooting solution).");
    cli.add_int("max-depth", &max_depth,
                "the most scattering events of a light path (0: emitters seen directly; default 32; "
                "Russian roulette by throughput from 3 on)",
                0, 1 << 20);
    cli.add_choice("camera-connection", {"vertex", "lens-hit"}, &connection_name,
                   "how light paths reach the camera: every vertex connected to a lens point "
                   "(default), or only the segments that hit the thin lens's aperture");
    cli.add_choice("patch-flux", {"gather", "shoot"}, &patch_name,
                   "instead of the camera's image: the direct flux through the rectangle the scene's "
                   "orthographic camera covers (W_e = 1 on it), gathered from the patch or shot from the "
                   "lights; the image is the irradiance over the patch");
    cli.add_render_options(&opt);
    cli.add_light_selection(&opt);
    cli.add_check([&]() -> std::string {
      if (cli.given("patch-flux") && (cli.given("max-depth") || cli.given("camera-connection")))
        return "--patch-flux measures the direct flux on the patch: --max-depth and --camera-connection "
               "do not apply";
      return "";
    });
    cli.parse(argc, argv);
    const ris::ch12::CameraConnectionMode connection = connection_name == "lens-hit"
                                                           ? ris::ch12::CameraConnectionMode::LensHit
                                                           : ris::ch12::CameraConnectionMode::Vertex;

    ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(12), {1, ris::Film::Splats::Yes});
    if (!run.load_scene()) return 2;
    // (Emitters Lights cannot sample are refused by unsupported() below: no warning needed.)
    if (!run.load_lights(ris::LightSamplingMode::Area, "")) return 2;
    const ris::Scene& scene = run.scene();
    if (const std::optional<ris::SceneError> why =
            unsupported(scene, run.lights(), opt.scene, !patch_name.empty(),
                        connection == ris::ch12::CameraConnectionMode::LensHit)) {
      std::cerr << ris::format_scene_error(*why);
      return 2;
    }
    run.build_world();
    if (!patch_name.empty()) return measure_patch(run, patch_name);

    ris::Film film(opt.width, opt.height, ris::Film::Splats::Yes);
    const ris::Effects& fx = scene.effects;
    const ris::ch12::LightTracer tracer(run.world(), run.lights(), run.camera_rays(), max_depth,
                                        &film, connection);
    const ris::RenderResult r = render_splats(run, film, std::cref(tracer));
    const uint64_t light_paths = r.samples;
    const uint64_t nonfinite_paths = r.nonfinite - film.nonfinite_splats();

    ris::ChapterOutput out = run.output();
    // What was simulated: the lights shot from, the camera effects the scene calls for, and the
    // materials that light paths scatter from (mirrors and glass only on the way to a connection).
    ris::Effects simulated = fx;
    simulated.glossy = fx.glossy && max_depth > 0;
    // (A lens hit also sees a mirror or glass directly: its path needs one scattering event.)
    simulated.specular = fx.specular && max_depth > (connection == ris::ch12::CameraConnectionMode::LensHit ? 0 : 1);
    out.effects = simulated.names();
    const double pixels = static_cast<double>(opt.width) * opt.height;
    out.strategy = [&](ris::JsonWriter& j) {
      j.key("max_depth").value(max_depth);
      j.key("russian_roulette").value("throughput, from depth " + std::to_string(ris::ch12::kRouletteDepth));
      j.key("camera").value(scene.camera.has_lens() ? "thin lens" : "pinhole");
      j.key("camera_connection").value(connection_name);
      j.key("light_paths").value(light_paths);
      j.key("spp_equivalent").value(static_cast<double>(light_paths) / pixels);
      j.key("nonfinite_paths").value(nonfinite_paths);
      j.key("nonfinite_splats").value(film.nonfinite_splats());
    };
    return run.write(out, ris::ch12::light_tracing_image(film, light_paths), r);
  });
}
