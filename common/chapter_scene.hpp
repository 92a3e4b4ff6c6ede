// chapter_scene: how every rendering chapter starts — load the scene named on the command line at
// the render's size (so image_width/image_height in the SDL match --size), with --include
// directories, print the parser's warnings, and on a bad scene print
// "FILE:LINE:COL: error: ..." with the line and a caret; the chapter then exits 2 having written
// nothing.
#pragma once

#include <optional>

#include "common/cli.hpp"
#include "common/scene/scene.hpp"

namespace ris {

// The scene of opt.scene, or nothing after printing the error (the caller returns 2).
// load_seconds (if given) receives the wall time of loading.
std::optional<Scene> load_chapter_scene(const RenderOptions& opt, double* load_seconds = nullptr);

}  // namespace ris
