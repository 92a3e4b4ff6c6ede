#include "common/run/stats.hpp"

#include <cmath>

namespace ris {

std::string stats_json(const StatsInfo& info, const RenderResult& r) {
  JsonWriter j;
  double per_second = r.seconds > 0 ? 1.0 / r.seconds : 0.0;
  j.begin_object();
  j.key("program").value(info.program);
  j.key("scene").value(info.scene);
  j.key("width").value(info.width);
  j.key("height").value(info.height);
  j.key("spp").value(r.spp);
  j.key("seed").value(info.seed);
  j.key("threads").value(r.threads);
  j.key("seconds").value(r.seconds);
  j.key("load_seconds").value(info.load_seconds);
  j.key("build_seconds").value(info.build_seconds);
  j.key("rays").value(r.rays);
  j.key("mrays_per_second").value(static_cast<double>(r.rays) * per_second * 1e-6);
  j.key("samples_per_second").value(static_cast<double>(r.samples) * per_second);
  j.key("mean").begin_array().value(info.mean.x).value(info.mean.y).value(info.mean.z).end_array();
  j.key("nonfinite_samples").value(r.nonfinite);
  if (r.noise_mse)
    j.key("noise_rmse").value(std::sqrt(*r.noise_mse));
  else
    j.key("noise_rmse").null();
  j.key("effects").begin_array();
  for (const std::string& e : info.effects) j.value(e);
  j.end_array();
  j.key("strategy").begin_object();
  if (info.strategy) info.strategy(j);
  j.end_object();
  j.key("samples").value(r.samples);
  j.key("max_pixel_samples").value(r.max_pixel_samples);
  j.key("passes").value(r.passes);
  j.key("interrupted").value(r.interrupted);
  if (info.error) {
    j.key("error").begin_object();
    j.key("rmse").value(info.error->rmse);
    j.key("relmse").value(info.error->relmse);
    j.key("mae").value(info.error->mae);
    j.end_object();
    j.key("convergence").begin_array();
    for (const ConvergencePoint& p : r.convergence) {
      j.begin_object();
      j.key("spp").value(p.spp).key("seconds").value(p.seconds).key("rmse").value(p.rmse);
      j.end_object();
    }
    j.end_array();
  }
  j.end_object();
  return j.str();
}

}  // namespace ris
