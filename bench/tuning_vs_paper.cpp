// The tuned controllers against the papers' own parameter values: for every registered tuning
// example, the paper's values are simulated on the paper's scenario (case 0) and on the scenario
// set, the max |u| constraint is set to the paper's own max |u| on case 0, the example is tuned
// with its default settings, and both are priced with the same weights. Prints, per example, what
// moved and the per-case costs, then one table, then
//   beats paper on N of M examples (median cost ratio R)
// where ratio = tuned / paper cost on case 0 and "beats" = ratio <= 0.7 with max |u| on case 0 no
// larger than the paper's.
//
// Usage: tuning_vs_paper [--only NAME] [--budget-scale X]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/examples/tuning_targets.hpp"

namespace {

struct Row {
  std::string name;
  double paper_cost = 0.0, tuned_cost = 0.0;          // case 0
  double paper_set_cost = 0.0, tuned_set_cost = 0.0;  // the aggregate over every case
  double paper_max_u = 0.0, tuned_max_u = 0.0;        // case 0
  int evaluations = 0;
  double seconds = 0.0, cpu_seconds = 0.0;  // wall, and CPU summed over the threads
  bool valid = false;
  double ratio() const { return tuned_cost / paper_cost; }
  bool beats() const { return valid && ratio() <= 0.7 && tuned_max_u <= paper_max_u; }
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "tuning_vs_paper: %s\nusage: tuning_vs_paper [--only NAME] [--budget-scale X]\n",
               why);
  std::exit(2);
}

void scale_budget(afc::tuning::TargetTuning& settings, double scale) {
  for (afc::tuning::SearchOptions& stage : settings.stages)
    stage.max_evaluations =
        std::max(4, static_cast<int>(std::lround(stage.max_evaluations * scale)));
}

Row compare(const afc::examples::TuningExample& example, double budget_scale) {
  const auto wall_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const std::unique_ptr<afc::tuning::TuningTarget> target = example.make_target();
  afc::tuning::TargetTuning settings = example.default_settings();
  scale_budget(settings, budget_scale);
  const std::vector<double> paper_values = target->initial_values();
  // The constraint: no more input than the paper's controller, case by case (its own max |u| on
  // the paper's scenario, and on each case of the set).
  const afc::tuning::TargetEvaluation unconstrained =
      afc::tuning::evaluate_target(*target, settings, paper_values, /*nominal_only=*/false);
  if (!unconstrained.valid)
    throw std::runtime_error("the paper's values are invalid: " + unconstrained.failure);
  settings.weights.max_abs_u = unconstrained.runs[0].metrics.max_abs_u;
  settings.case_max_abs_u.clear();
  for (const afc::tuning::CaseRun& run : unconstrained.runs)
    settings.case_max_abs_u.push_back(run.metrics.max_abs_u);

  const afc::tuning::TargetOutcome outcome = afc::tuning::tune_target(*target, settings);
  Row row;
  row.name = example.name;
  row.valid = outcome.best.valid;
  row.paper_cost = outcome.initial.case_costs[0];
  row.tuned_cost = outcome.best.case_costs[0];
  row.paper_set_cost = outcome.initial.cost;
  row.tuned_set_cost = outcome.best.cost;
  row.paper_max_u = outcome.initial.runs[0].metrics.max_abs_u;
  row.tuned_max_u = outcome.best.runs[0].metrics.max_abs_u;
  row.evaluations = outcome.evaluations;
  row.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  row.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;

  std::printf("## %s: %s\n", example.name.c_str(), example.paper.c_str());
  std::printf("max |u| limits (the paper's own, per case):");
  for (double limit : settings.case_max_abs_u)
    std::printf(" %.6g", limit);
  std::printf("\n");
  std::printf("stages:");
  for (std::size_t s = 0; s < outcome.stages.size(); ++s) {
    std::printf(" %s %d evaluations, best %.6g (%s);", settings.stages[s].algorithm.c_str(),
                outcome.stages[s].evaluations, outcome.stages[s].best_cost,
                outcome.stages[s].stop_reason.c_str());
  }
  std::printf("\n");
  const std::vector<afc::tuning::TunableParameter> parameters = target->parameters();
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    std::printf("  %-18s paper %-12.6g tuned %-12.6g [%g, %g]\n", parameters[i].name.c_str(),
                outcome.initial_values[i], outcome.best_values[i], parameters[i].lower,
                parameters[i].upper);
  }
  const std::vector<std::string> cases = target->case_names();
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto& p = outcome.initial.runs[k].metrics;
    const auto& t = outcome.best.runs[k].metrics;
    std::printf(
        "  case %zu %-45s paper %-11.5g (ISE %.4g, max|u| %.4g)  tuned %-11.5g (ISE %.4g, "
        "max|u| %.4g)\n",
        k, cases[k].c_str(), outcome.initial.case_costs[k], p.ise, p.max_abs_u,
        outcome.best.case_costs[k], t.ise, t.max_abs_u);
  }
  std::size_t within = 0;
  for (std::size_t k = 0; k < cases.size(); ++k)
    within += outcome.best.runs[k].metrics.max_abs_u <= settings.case_max_abs_u[k] ? 1 : 0;
  std::printf("tuned max |u| within the paper's on %zu of %zu cases\n\n", within, cases.size());
  std::fflush(stdout);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  std::string only;
  double budget_scale = 1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else if (arg == "--budget-scale" && i + 1 < argc) {
      char* end = nullptr;
      budget_scale = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(budget_scale > 0.0) || !std::isfinite(budget_scale))
        usage("--budget-scale: must be a number > 0");
    } else {
      usage(("unknown argument '" + arg + "'").c_str());
    }
  }
  std::vector<afc::examples::TuningExample> examples;
  try {
    if (only.empty())
      examples = afc::examples::tuning_examples();
    else
      examples = {afc::examples::find_tuning_example(only)};
  } catch (const std::exception& e) {
    usage(e.what());
  }

  std::vector<Row> rows;
  for (const auto& example : examples) {
    try {
      rows.push_back(compare(example, budget_scale));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "tuning_vs_paper: %s: %s\n", example.name.c_str(), e.what());
      return 1;
    }
  }

  std::printf(
      "| example | paper cost (case 0) | tuned cost (case 0) | ratio | paper / tuned set cost | "
      "max abs u paper / tuned | evaluations | wall s | CPU s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  std::vector<double> ratios;
  int beats = 0;
  for (const Row& r : rows) {
    std::printf("| %s | %.5g | %.5g | %.3f | %.5g / %.5g | %.5g / %.5g | %d | %.1f | %.1f |\n",
                r.name.c_str(), r.paper_cost, r.tuned_cost, r.ratio(), r.paper_set_cost,
                r.tuned_set_cost, r.paper_max_u, r.tuned_max_u, r.evaluations, r.seconds,
                r.cpu_seconds);
    ratios.push_back(r.ratio());
    beats += r.beats() ? 1 : 0;
  }
  double median = 0.0;
  if (!ratios.empty()) {
    std::sort(ratios.begin(), ratios.end());
    const std::size_t m = ratios.size();
    median = m % 2 ? ratios[m / 2] : 0.5 * (ratios[m / 2 - 1] + ratios[m / 2]);
  }
  std::printf("beats paper on %d of %zu examples (median cost ratio %.3f)\n", beats, rows.size(),
              median);
  return 0;
}
