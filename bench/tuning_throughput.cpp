// Evaluations per second of the tuning engine on every registered seed example (all cases of a
// candidate, as the search prices it), on 1 and on 2 threads, and the speed-up. Wall time of the
// same candidates in the same run; the results are identical on both thread counts (checked here
// and in the tests), only the time differs.
//   tuning_throughput [--evaluations N] [--only NAME]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "afc/examples/tuning_targets.hpp"

namespace {

double seconds_for(const afc::tuning::TuningTarget& target, afc::tuning::TargetTuning settings,
                   int threads, int evaluations, std::vector<double>* costs) {
  settings.threads = threads;
  const std::vector<double> start = target.initial_values();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < evaluations; ++i)
    costs->push_back(afc::tuning::evaluate_target(target, settings, start, false).cost);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  int evaluations = 3;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--evaluations") && i + 1 < argc) {
      evaluations = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) {
      only = argv[++i];
    } else {
      std::fprintf(stderr, "usage: tuning_throughput [--evaluations N] [--only NAME]\n");
      return 2;
    }
  }
  std::printf("%-26s %6s %14s %14s %9s\n", "example", "cases", "evals/s (1 t)", "evals/s (2 t)",
              "speed-up");
  for (const afc::examples::TuningExample& e : afc::examples::tuning_examples()) {
    if (!only.empty() && e.name != only)
      continue;
    const auto target = e.make_target();
    const afc::tuning::TargetTuning settings = e.default_settings();
    std::vector<double> one, two;
    const double t1 = seconds_for(*target, settings, 1, evaluations, &one);
    const double t2 = seconds_for(*target, settings, 2, evaluations, &two);
    if (one != two) {
      std::fprintf(stderr, "%s: costs differ between 1 and 2 threads\n", e.name.c_str());
      return 1;
    }
    std::printf("%-26s %6zu %14.3f %14.3f %9.2f\n", e.name.c_str(), target->case_names().size(),
                evaluations / t1, evaluations / t2, t1 / t2);
  }
  return 0;
}
