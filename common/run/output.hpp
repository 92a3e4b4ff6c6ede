// output: the end of a chapter's main(): every --out image, the stats JSON, the error metrics
// against --ref, and a one-line summary on stdout. Chapters reach it through ChapterRun
// (common/run/chapter_run.hpp: run.output(), run.write(), run.render_and_write()); a ChapterOutput
// names what goes into the stats besides the render result:
//
//   ris::ChapterOutput out = run.output();  // program, options, load and build seconds
//   out.effects = run.scene().effects.names();
//   out.strategy = [&](ris::JsonWriter& j) { j.key("light_sampling").value(mode); };
//   return run.render_and_write(out, std::cref(integrator));  // write_outputs: 0, 1 or 130
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/image/image.hpp"
#include "common/image/image_io.hpp"
#include "common/image/metrics.hpp"
#include "common/run/cli.hpp"
#include "common/run/json.hpp"
#include "common/run/render.hpp"

namespace ris {

struct ChapterOutput {
  ChapterOutput(std::string program_name, const RenderOptions& render_options)
      : program(std::move(program_name)), options(render_options) {}
  std::string program;
  const RenderOptions& options;
  double load_seconds = 0, build_seconds = 0;
  std::vector<std::string> effects;
  std::function<void(JsonWriter&)> strategy;  // the members of the stats' "strategy" object
  std::string light_selection;  // "power" or "uniform": added to "strategy" when not empty
  // Files a chapter writes besides --out and --stats (ch08's per-bounce images, ch07's
  // --stderr-csv): added to the same all-or-none set (OutputFiles::add_image, add_bytes).
  std::function<void(OutputFiles&)> more_files;
};

// Reads --ref (if given) and checks its size against --size. On a bad reference: the message
// "PROGRAM: error: --ref FILE: ..." on stderr and exit 2, before anything is rendered.
std::optional<Image> load_reference_or_exit(const std::string& program, const RenderOptions& options);

// Writes every --out (by extension), --stats and out.more_files as one OutputFiles set: each to a
// temporary file, all renamed into place only when every one was written, so a run whose output
// fails leaves none (not the stats of an image that could not be written). Prints the summary line
// on stdout (and a warning on stderr when samples were not finite). Returns the exit status: 1 when
// a file could not be written (reported as "PROGRAM: error: ..."), else 130 for an interrupted
// render, else 0.
int write_outputs(const ChapterOutput& out, const Image& image, const RenderResult& result,
                  const Image* reference);

// The one-line summary: "ch03_area_lights: 320x240, 16 spp, 1.23 s, 12.3 Mrays/s, mean (r, g, b)"
// with ", rmse .. relmse .. mae .." when `error` is given and " (interrupted)" when it was.
std::string summary_line(const std::string& program, const Image& image, const RenderResult& result,
                         const ErrorMetrics* error);

// Runs body() and returns its exit status; an exception escaping it is reported as
// "PROGRAM: error: what" on stderr with exit status 1 (never a crash).
int guarded_main(const std::string& program, const std::function<int()>& body);

}  // namespace ris
