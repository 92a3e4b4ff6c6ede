// chapter_run: the steps every rendering chapter's main() takes after its command line, each one
// named in main.cpp in the order it happens (DESIGN.md: "a chapter's main.cpp is short glue"):
//
//   ris::ChapterRun run(program, opt, ris::CameraEffects::of_chapter(9));  // what it simulates
//   if (!run.load_scene()) return 2;                          // FILE:LINE:COL: error: ...
//   if (!run.load_lights(mode, "are found by BSDF rays alone")) return 2;  // if it samples lights
//   run.build_world();                                        // --ref (exit 2 if bad), the World
//   const ris::ch09::NextEventTracer tracer{run.world(), run.lights(), run.scene().camera, ...};
//   ris::ChapterOutput out = run.output();                    // load and build seconds filled in
//   out.effects = run.effects().names();                      // what was simulated
//   out.strategy = [&](ris::JsonWriter& j) { j.key("max_depth").value(max_depth); };
//   return run.render_and_write(out, std::cref(tracer));      // 0, 1 (unwritable) or 130 (SIGINT)
//
// A chapter that needs the film or the result between rendering and writing (one film per bounce,
// a pilot pass, splats) calls the two halves of render_and_write itself: render_settings(), then
// ris::render() into its own Film, then write(). Every refusal before that exits 2 having written
// nothing; the three loading steps print their errors (common/run/chapter_scene.hpp, output.hpp).
#pragma once

#include <optional>
#include <string>

#include "common/camera/camera_sample.hpp"
#include "common/image/image.hpp"
#include "common/lights/lights.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/scene/scene.hpp"
#include "common/world.hpp"

namespace ris {

// The films a chapter renders into at once, for the memory estimate of load_scene().
struct FilmUse {
  int films = 1;                           // ch08 --per-bounce: one more per Neumann term
  Film::Splats splats = Film::Splats::No;  // ch12: the splat buffer
};

// The bytes a render of --size needs besides its scene: the films, the image, the reference (with
// --ref) and one output's encoding.
double render_memory_bytes(const RenderOptions& options, const FilmUse& films);

class ChapterRun {
 public:
  // `camera`: what the chapter simulates of the camera (CameraEffects::of_chapter(N) for chapter N:
  // only the effects of chapters up to N).
  ChapterRun(std::string program, const RenderOptions& options, CameraEffects camera,
             FilmUse films = {});
  // The World refers to the Scene held here: the run stays where it was made.
  ChapterRun(const ChapterRun&) = delete;
  ChapterRun& operator=(const ChapterRun&) = delete;

  // 1. The memory check: render_memory_bytes() above memory_limit_bytes() (common/run/memory.hpp)
  //    is "PROGRAM: error: --size WxH needs about ..." before anything is allocated. Then the
  //    scene of --size/--include/SCENE (load_chapter_scene); its warnings on stderr. false: the
  //    error was printed, main returns 2.
  //    A scene with an environment (background / sky_sphere) is refused at the background, exit 2,
  //    unless the chapter simulates it (`environment` true: ch10).
  [[nodiscard]] bool load_scene(bool environment = false);
  // 2. Its lights, for a chapter that samples them, chosen by --light-selection (load_chapter_lights:
  //    the warning about unsampled emitters ends with `unsampled_fate`, "" for none). false:
  //    printed, main returns 2.
  [[nodiscard]] bool load_lights(LightSamplingMode mode, const std::string& unsampled_fate);
  // 3. --ref (load_reference_or_exit: a bad one exits 2 here), then the World (the BVH), whose
  //    warnings go to stderr.
  void build_world();

  // 4. The camera rays of --size (common/camera/camera_sample.hpp), simulating what the chapter
  //    simulates of what the scene calls for; each effect left out is a warning on stderr,
  //    "PROGRAM: warning: the camera has an aperture ...". After load_scene().
  CameraRays camera_rays() const;
  // The scene's effects without the camera effects the chapter leaves out: where a chapter's
  // stats "effects" start from. After load_scene().
  Effects effects() const;

  const std::string& program() const { return program_; }
  const RenderOptions& options() const { return options_; }
  // Each after its step; before it they throw std::bad_optional_access (guarded_main: exit 1).
  const Scene& scene() const { return scene_.value(); }
  const Lights& lights() const { return lights_.value(); }
  const World& world() const { return world_.value(); }
  const Image* reference() const { return reference_ ? &*reference_ : nullptr; }

  // The stats' program, options, load and build seconds, and the lights' selection when they were
  // loaded; the chapter adds effects and strategy.
  ChapterOutput output() const;

  // The settings of --spp --time --seed --threads --quiet with the reference for the convergence
  // points. Installs the SIGINT handler (render.hpp), so it is called just before rendering.
  RenderSettings render_settings(SamplerKind sampler = SamplerKind::Random) const;
  // Every --out and --stats, the summary line, errors against --ref (write_outputs): 0, 1 or 130.
  int write(const ChapterOutput& out, const Image& image, const RenderResult& result) const;
  // render_settings(sampler), a Film of --size, render(), then write() of the film's mean image.
  int render_and_write(const ChapterOutput& out, const SampleFunction& sample,
                       SamplerKind sampler = SamplerKind::Random) const;

 private:
  std::string program_;
  const RenderOptions& options_;
  CameraEffects camera_;
  FilmUse films_;
  double load_seconds_ = 0;
  std::optional<Scene> scene_;
  std::optional<Lights> lights_;
  std::optional<Image> reference_;
  std::optional<World> world_;
};

}  // namespace ris
