// stats: the machine-readable stats JSON of a render (DESIGN.md § Command line, "Stats JSON").
// Keys always present: program scene width height spp seed threads seconds load_seconds
// build_seconds rays mrays_per_second samples_per_second mean nonfinite_samples noise_rmse (null
// when unknown: RenderResult::noise_mse) effects strategy,
// plus samples, max_pixel_samples, passes, interrupted (the true counts of a cut render);
// "error" and "convergence" only when a reference was given.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/image/metrics.hpp"
#include "common/math.hpp"
#include "common/run/json.hpp"
#include "common/run/render.hpp"

namespace ris {

struct StatsInfo {
  std::string program;  // "ch10_path_mis"
  std::string scene;    // the scene path as given
  int width = 0, height = 0;
  uint64_t seed = 1;
  double load_seconds = 0, build_seconds = 0;  // scene load and BVH build, before the render
  DVec3 mean{0.0};                             // mean linear radiance of the final image
  std::vector<std::string> effects;            // the simulated effects ("area_lights", ...)
  // Writes the members of the "strategy" object (the chapter's options), e.g.
  //   [&](JsonWriter& j) { j.key("heuristic").value("power"); j.key("beta").value(2.0); }
  std::function<void(JsonWriter&)> strategy;
  std::optional<ErrorMetrics> error;           // against --ref
};

// The stats JSON text; `convergence` is written when info.error is set.
std::string stats_json(const StatsInfo& info, const RenderResult& result);

}  // namespace ris
