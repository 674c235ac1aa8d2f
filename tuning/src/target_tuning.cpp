#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "afc/tuning/target.hpp"

namespace afc::tuning {

TargetEvaluation evaluate_target(const TuningTarget& target, const TargetTuning& settings,
                                 const std::vector<double>& values, bool nominal_only,
                                 bool record_trace) {
  TargetEvaluation out;
  const std::size_t cases = nominal_only ? 1 : target.case_names().size();
  out.runs.resize(cases);
  out.case_costs.assign(cases, 0.0);
  // One failure slot per case: a candidate the target refuses fails in every case the same way,
  // and the first case's message is reported (case order, so independent of the thread count).
  std::vector<std::string> failures(cases);
  auto run_case = [&](std::size_t k) {
    try {
      out.runs[k] = target.run_case(values, k, record_trace && k == 0);
      design::Scenario priced;
      priced.duration = out.runs[k].duration;
      priced.sample_time = out.runs[k].sample_time;
      CostWeights weights = settings.weights;
      if (k < settings.case_max_abs_u.size())
        weights.max_abs_u = settings.case_max_abs_u[k];
      out.case_costs[k] = price(out.runs[k].metrics, priced, weights);
    } catch (const std::invalid_argument& e) {
      failures[k] = e.what();
    }
  };
  const int workers = std::max(1, std::min<int>(settings.threads, static_cast<int>(cases)));
  if (workers == 1) {
    for (std::size_t k = 0; k < cases; ++k)
      run_case(k);
  } else {
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w) {
      pool.emplace_back([&, w] {
        for (std::size_t k = static_cast<std::size_t>(w); k < cases;
             k += static_cast<std::size_t>(workers))
          run_case(k);
      });
    }
    for (auto& t : pool)
      t.join();
  }
  for (const std::string& f : failures) {
    if (!f.empty()) {
      out.failure = f;
      out.cost = 2.0 * settings.weights.divergence_penalty;
      return out;
    }
  }
  out.valid = true;
  out.cost = aggregate_costs(out.case_costs, settings.aggregation, settings.cvar_alpha);
  return out;
}

TargetOutcome tune_target(const TuningTarget& target, const TargetTuning& settings) {
  const std::vector<TunableParameter> parameters = target.parameters();
  TargetOutcome outcome;
  outcome.initial_values = target.initial_values();
  if (outcome.initial_values.size() != parameters.size())
    throw std::invalid_argument("tuning.parameters: the target's start has the wrong size");
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const TunableParameter& p = parameters[i];
    const std::string why = p.validate();
    if (!why.empty())
      throw std::invalid_argument("tuning.parameters." + p.name + ": " + why);
    const double v = outcome.initial_values[i];
    if (!(v >= p.lower && v <= p.upper)) {
      throw std::invalid_argument("tuning.parameters." + p.name +
                                  ": the starting value lies outside [min, max]");
    }
  }
  if (target.case_names().empty())
    throw std::invalid_argument("tuning.scenarios: the target has no case");
  if (!(settings.cvar_alpha > 0.0 && settings.cvar_alpha <= 1.0))
    throw std::invalid_argument("tuning.scenarios.cvar_alpha: must lie in (0, 1]");
  if (settings.stages.empty())
    throw std::invalid_argument("tuning.optimiser: no search stage");
  if (!settings.case_max_abs_u.empty() &&
      settings.case_max_abs_u.size() != target.case_names().size())
    throw std::invalid_argument("tuning.constraints.max_abs_u: needs one limit per case");

  const auto start = std::chrono::steady_clock::now();
  outcome.initial = evaluate_target(target, settings, outcome.initial_values, false);
  if (!outcome.initial.valid) {
    throw std::invalid_argument("controller: the starting configuration is invalid: " +
                                outcome.initial.failure);
  }
  // The starting point is priced the way the search prices candidates, so that "better than the
  // start" compares like with like.
  double best_cost = settings.nominal_only
                         ? evaluate_target(target, settings, outcome.initial_values, true).cost
                         : outcome.initial.cost;
  std::vector<double> best = outcome.initial_values;
  for (const SearchOptions& stage : settings.stages) {
    SearchResult r = minimize_bounded(
        parameters, best,
        [&](const std::vector<double>& values) {
          return evaluate_target(target, settings, values, settings.nominal_only).cost;
        },
        stage, 2.0 * settings.weights.divergence_penalty);
    outcome.evaluations += r.evaluations;
    if (r.best_cost < best_cost) {
      best_cost = r.best_cost;
      best = r.best_values;
    }
    const bool interrupted = r.interrupted;
    outcome.stages.push_back(std::move(r));
    if (interrupted)  // the later stages would start from a point the user stopped short of
      break;
  }
  outcome.best_values = best;
  outcome.best = evaluate_target(target, settings, best, false, /*record_trace=*/true);
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace afc::tuning
