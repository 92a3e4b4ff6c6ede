#include "common/run/output.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "common/image/image_io.hpp"
#include "common/run/stats.hpp"

namespace ris {

std::optional<Image> load_reference_or_exit(const std::string& program, const RenderOptions& options) {
  if (options.reference.empty()) return std::nullopt;
  std::string error;
  try {
    Image ref = read_image(options.reference);
    if (ref.width() == options.width && ref.height() == options.height) return ref;
    error = "--ref " + options.reference + ": the reference is " + std::to_string(ref.width()) + "x" +
            std::to_string(ref.height()) + " but --size is " + std::to_string(options.width) + "x" +
            std::to_string(options.height);
  } catch (const ImageIoError& e) {
    error = std::string("--ref: ") + e.what();
  }
  std::fprintf(stderr, "%s: error: %s\n", program.c_str(), error.c_str());
  std::exit(2);
}

std::string summary_line(const std::string& program, const Image& image, const RenderResult& r,
                         const ErrorMetrics* error) {
  DVec3 mean = image.mean();
  char text[512];
  std::snprintf(text, sizeof text, "%s: %dx%d, %llu spp, %.3f s, %.2f Mrays/s, mean (%.6g, %.6g, %.6g)",
                program.c_str(), image.width(), image.height(), static_cast<unsigned long long>(r.spp),
                r.seconds, r.seconds > 0 ? r.rays / r.seconds * 1e-6 : 0.0, mean.x, mean.y, mean.z);
  std::string line = text;
  if (error != nullptr) {
    std::snprintf(text, sizeof text, ", rmse %.6g, relmse %.6g, mae %.6g", error->rmse, error->relmse,
                  error->mae);
    line += text;
  }
  if (r.interrupted) line += " (interrupted)";
  return line;
}

int write_outputs(const ChapterOutput& out, const Image& image, const RenderResult& result,
                  const Image* reference) {
  const RenderOptions& o = out.options;
  int status = exit_status(result);
  auto report = [&](const std::string& what) {
    std::fprintf(stderr, "%s: error: %s\n", out.program.c_str(), what.c_str());
    status = 1;
  };
  std::optional<ErrorMetrics> error;
  if (reference != nullptr) {
    try {
      error = compute_error(image, *reference);
    } catch (const std::invalid_argument& e) {
      report(std::string("--ref: ") + e.what());
    }
  }
  try {
    OutputFiles files;
    for (const std::string& path : o.outputs) files.add_image(path, image);
    if (!o.stats.empty()) {
      const auto strategy = [&out](JsonWriter& j) {
        if (out.strategy) out.strategy(j);
        if (!out.light_selection.empty()) j.key("light_selection").value(out.light_selection);
      };
      StatsInfo info{out.program, o.scene, image.width(), image.height(), o.seed,
                     out.load_seconds, out.build_seconds, image.mean(), out.effects, strategy, error};
      files.add_bytes(o.stats, stats_json(info, result));
    }
    if (out.more_files) out.more_files(files);
    files.commit();
  } catch (const ImageIoError& e) {
    report(e.what());
  }
  std::printf("%s\n", summary_line(out.program, image, result, error ? &*error : nullptr).c_str());
  std::fflush(stdout);
  if (result.nonfinite > 0)
    std::fprintf(stderr, "%s: warning: %llu samples were NaN or infinite (counted, left out of the mean)\n",
                 out.program.c_str(), static_cast<unsigned long long>(result.nonfinite));
  return status;
}

int guarded_main(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: error: unknown exception\n", program.c_str());
  }
  return 1;
}

}  // namespace ris
