// parser: recursive descent over POV-Ray 3.7 SDL, the subset of DESIGN.md ("Scenes"), into the
// parse tree of sdl_tree.hpp. Grammar: docs/povray-semantics.md § 8. Bad input throws
// SceneError; nesting depth, include depth and every count are bounded.
#pragma once

#include <string>
#include <vector>

#include "common/scene/sdl_tree.hpp"

namespace ris::sdl {

inline constexpr int kMaxNesting = 128;       // braces, parentheses and vector literals, together
inline constexpr int kMaxIncludeDepth = 16;
inline constexpr long kMaxItems = 1L << 24;  // polygon points, mesh2 vertices and faces
// The most tokens a scene may read again by default (a loop's later rounds, macro and function
// bodies, files included inside them): past it the parse stops with an error at the innermost open
// loop instead of running away (about 4 s). A file's tokens read once are bounded by its size.
inline constexpr std::uint64_t kMaxSteps = 50'000'000;
// The largest scene or include file, by default: a guard against runaway input, far above real
// meshes (a mesh2 of 1M triangles is about 50 MB of text); --max-scene-size lifts it.
inline constexpr size_t kDefaultMaxFileMiB = 1024;

struct ParseOptions {
  int image_width = 320;   // what image_width and image_height evaluate to
  int image_height = 240;
  std::vector<std::string> include_dirs;  // searched after the including file's directory
  bool povray_includes = true;  // then POV-Ray's installed include folder (povray-includes), if any
  std::uint64_t max_steps = kMaxSteps;  // the step budget
  size_t max_file_mib = kDefaultMaxFileMiB;  // no scene or include file, nor decoded image_map, may be larger
};

// "scene file is larger than the limit of 1024 MiB (--max-scene-size MIB lifts it)": the message
// for a file of `what` ("scene file", "include file NAME") over the limit.
std::string file_size_message(const std::string& what, size_t limit_mib);

ParsedScene parse_file(const std::string& path, const ParseOptions& options);
ParsedScene parse_text(const std::string& text, const std::string& name, const ParseOptions& options);

}  // namespace ris::sdl
