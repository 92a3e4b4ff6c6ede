// ch00_monte_carlo: Monte Carlo estimators on integrals with exact values, side by side.
// Prints a table (estimate, standard error, variance, time, efficiency) and, with --stats, the JSON
// of DESIGN.md extended by "experiments". The experiments are in experiments.hpp; README.md says
// what to look at.
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "chapters/00_monte_carlo/runner.hpp"
#include "common/run/cli.hpp"

using namespace ris;
using namespace ris::ch00;

namespace {

// A JSON number; NaN and Inf have no JSON spelling and become null (their count is reported).
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

bool write_stats(const std::string& path, const std::vector<Result>& results, uint64_t seed,
                 int64_t samples, int batches, double seconds) {
  int64_t nonfinite = 0;
  for (const Result& r : results) nonfinite += r.nonfinite;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) return false;
    out << "{ \"program\": \"ch00_monte_carlo\", \"seed\": " << seed << ", \"samples\": " << samples
        << ", \"batches\": " << batches << ", \"seconds\": " << json_number(seconds)
        << ", \"nonfinite_samples\": " << nonfinite << ",\n  \"experiments\": [\n";
    for (size_t i = 0; i < results.size(); ++i) {
      const Result& r = results[i];
      out << "    { \"name\": " << json_string(r.experiment)
          << ", \"estimator\": " << json_string(r.estimator)
          << ", \"note\": " << json_string(r.note) << ", \"exact\": " << json_number(r.exact)
          << ", \"estimate\": " << json_number(r.estimate)
          << ", \"std_error\": " << json_number(r.std_error)
          << ", \"variance\": " << json_number(r.variance)
          << ", \"variance_per_sample\": " << json_number(r.variance_per_sample)
          << ", \"variance_per_sample_exact\": "
          << (r.sigma2 ? json_number(*r.sigma2) : std::string("null"))
          << ", \"samples\": " << r.samples << ", \"units\": " << r.units
          << ", \"seconds\": " << json_number(r.seconds)
          << ", \"efficiency\": " << json_number(r.efficiency) << ", \"nonfinite\": " << r.nonfinite
          << " }" << (i + 1 < results.size() ? "," : "") << "\n";
    }
    out << "  ] }\n";
    if (!out) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

void print_table(const std::vector<Result>& results) {
  std::printf("%-20s %-26s %12s %12s %10s %6s %11s %11s %9s %11s\n", "experiment", "estimator",
              "exact", "estimate", "std_error", "z", "var/sample", "closed form", "seconds",
              "efficiency");
  std::map<std::string, const Result*> best;
  for (const Result& r : results) {
    const double z = (r.estimate - r.exact) / r.std_error;
    char closed[32] = "-";
    if (r.sigma2) std::snprintf(closed, sizeof closed, "%.4g", *r.sigma2);
    std::printf("%-20s %-26s %12.7g %12.7g %10.3g %6.2f %11.4g %11s %9.2e %11.4g\n",
                r.experiment.c_str(), r.estimator.c_str(), r.exact, r.estimate, r.std_error, z,
                r.variance_per_sample, closed, r.seconds, r.efficiency);
    const Result*& b = best[r.experiment];
    if (!b || r.efficiency > b->efficiency) b = &r;
  }
  std::printf("\nmost efficient per experiment (1 / (variance x seconds)):\n");
  for (const auto& [name, r] : best)
    std::printf("  %-20s %-26s %s\n", name.c_str(), r->estimator.c_str(), r->note.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<Experiment> experiments = make_experiments();
  std::vector<std::string> names = {"all"};
  for (const Experiment& ex : experiments) names.push_back(ex.name);

  std::string which = "all", stats;
  int samples = 1 << 18, batches = 64, timing_runs = 3;
  uint64_t seed = 1;
  Cli cli(
      "ch00_monte_carlo",
      "Monte Carlo integration: uniform, importance, stratified and MIS estimators on integrals "
      "with exact values; variance, time and efficiency side by side.");
  cli.add_choice("experiment", names, &which, "which experiment to run (default all)");
  cli.add_int("samples", &samples, "samples per estimator (default 262144)", 1, 1 << 30);
  cli.add_int("batches", &batches,
              "independent batches for stratified estimators, whose samples are not independent "
              "(default 64)",
              2, 1 << 20);
  cli.add_int("timing-runs", &timing_runs,
              "time every estimator this often and keep the fastest (default 3); same result", 1,
              100);
  cli.add_uint64("seed", &seed, "random seed (default 1); the table is a pure function of it");
  cli.add_string("stats", &stats, "write the measurements as JSON to this file");
  cli.parse(argc, argv);
  if (!stats.empty()) {
    if (const std::string problem = check_output_path("--stats", stats); !problem.empty()) {
      std::fprintf(stderr, "ch00_monte_carlo: error: %s\n", problem.c_str());
      return 2;  // before any work, as every chapter does with a bad output path
    }
  }

  std::vector<Result> results;
  const auto start = std::chrono::steady_clock::now();
  for (const Experiment& ex : experiments) {
    if (which != "all" && which != ex.name) continue;
    for (const EstimatorCase& c : ex.estimators)
      results.push_back(run_estimator(ex, c, samples, batches, seed, timing_runs));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  print_table(results);
  if (!stats.empty() && !write_stats(stats, results, seed, samples, batches, seconds)) {
    std::fprintf(stderr, "ch00_monte_carlo: error: cannot write %s\n", stats.c_str());
    return 1;
  }
  return 0;
}
