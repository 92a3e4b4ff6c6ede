// chapter_scene: how every rendering chapter starts (ChapterRun::load_scene and load_lights in
// common/run/chapter_run.hpp call these) — load the scene named on the command line at the render's
// size (so image_width/image_height in the SDL match --size), with --include directories, print the
// parser's warnings, and on a bad scene print "FILE:LINE:COL: error: ..." with the line and a
// caret; the chapter then exits 2 having written nothing. Then the scene's lights, for the chapters
// that sample them, with the same contract.
#pragma once

#include <optional>
#include <string>

#include "common/lights/lights.hpp"
#include "common/run/cli.hpp"
#include "common/scene/scene.hpp"

namespace ris {

// The scene of opt.scene, or nothing after printing the error (the caller returns 2).
// load_seconds (if given) receives the wall time of loading.
std::optional<Scene> load_chapter_scene(const RenderOptions& opt, double* load_seconds = nullptr);

// The scene's lights (sampled by `mode`, chosen by `selection`), or nothing after printing "PROGRAM: error: SCENE: why" when Lights refuses
// the scene (a moving emitter, a sphere light under a non-uniform scale: lights.hpp); the caller
// returns 2. Emitters that Lights cannot sample (infinite planes) get one warning that ends with
// `unsampled_fate`, what the chapter makes of them ("" for no warning).
std::optional<Lights> load_chapter_lights(const std::string& program, const RenderOptions& opt,
                                          const Scene& scene, LightSamplingMode mode,
                                          LightSelection selection, const std::string& unsampled_fate);

}  // namespace ris
