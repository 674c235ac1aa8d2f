#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>
#include <utility>

#include "afc/tuning/ipopt_search.hpp"
#include "afc/tuning/least_squares_search.hpp"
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

namespace {

using Clock = std::chrono::steady_clock;

// The progress of a gradient back end's stage, reported after each live evaluation as
// minimize_bounded reports its own (the evaluations replayed from a log are not counted here).
class StageProgress {
 public:
  explicit StageProgress(const SearchOptions& stage) : stage_(stage), since_(Clock::now()) {}

  void record(double cost) {
    ++evaluations_;
    best_ = std::min(best_, cost);
    report(false);
  }
  void finish() { report(true); }

 private:
  void report(bool finished) const {
    if (!stage_.on_progress)
      return;
    SearchProgress p;
    p.evaluations = evaluations_;
    p.max_evaluations = stage_.max_evaluations;
    p.best_cost = best_;
    p.best_feasible = evaluations_ > 0 && best_ < stage_.feasible_below;
    p.elapsed_seconds = p.live_seconds =
        std::chrono::duration<double>(Clock::now() - since_).count();
    p.finished = finished;
    stage_.on_progress(p);
  }

  const SearchOptions& stage_;
  Clock::time_point since_;
  int evaluations_ = 0;
  double best_ = std::numeric_limits<double>::infinity();
};

// Refuses a stage no target can run before anything is simulated: "ipopt" needs the exact
// gradient of the cost (only gp_robust_fnn's tuner has one, cost_gradient.hpp), and ceres_lm fits
// one run's error series, so it cannot price several cases.
void check_stage(const TuningTarget& target, const TargetTuning& settings,
                 const SearchOptions& stage) {
  if (stage.algorithm == "ipopt") {
    throw std::invalid_argument(
        "tuning.algorithm: ipopt needs the exact gradient of the simulated cost, which afc "
        "computes for gp_robust_fnn only; use ipopt_fd (Ipopt with central-difference "
        "gradients)");
  }
  if (stage.algorithm == "ceres_lm" && !settings.nominal_only && target.case_names().size() > 1) {
    throw std::invalid_argument(
        "tuning.algorithm: ceres_lm fits the nominal case's error series; it does not price "
        "the further cases (tuning.scenarios; use ipopt_fd or an NLopt algorithm)");
  }
}

// Ipopt on the stage's cost, with its central-difference gradients in unit coordinates.
SearchResult search_with_ipopt_fd(const std::vector<TunableParameter>& parameters,
                                  const std::vector<double>& start, const CostFunction& cost,
                                  const SearchOptions& stage) {
  IpoptOptions options;
  options.max_evaluations = stage.max_evaluations;
  options.checkpoint = stage.checkpoint;
  options.stop_requested = stage.stop_requested;
  StageProgress progress(stage);
  SearchResult result = minimize_ipopt(
      parameters, start,
      [&](const std::vector<double>& values) {
        const double c = cost(values);
        progress.record(c);
        return c;
      },
      GradientFunction{}, options);
  progress.finish();
  return result;
}

// Levenberg-Marquardt (Ceres) on case 0's error series: r = sqrt(2 w_ise dt) e_j at the series'
// samples, then sqrt(2 w_effort dt / T) u_j when effort is weighted, so that (1/2)|r|^2
// approximates the cost's ise and effort terms. A candidate priced by a penalty (invalid,
// diverged, a constraint broken) gets a flat residual with (1/2)|r|^2 equal to its cost, which
// pushes LM back towards feasible ones. As gp_robust_fnn's ceres_lm (gp_robust_fnn_tuning.cpp).
SearchResult search_with_levenberg_marquardt(const TuningTarget& target,
                                             const TargetTuning& settings,
                                             const std::vector<TunableParameter>& parameters,
                                             const std::vector<double>& start,
                                             const SearchOptions& stage) {
  const bool effort = settings.weights.effort > 0.0;
  // The series' sizes, fixed by the first call (at `start`: the best point so far, valid).
  std::size_t errors = 0, inputs = 0;
  bool sized = false;
  // The target's cost of every live evaluation, to rank the result without simulating it again.
  std::vector<std::pair<std::vector<double>, double>> priced;
  StageProgress progress(stage);
  const ResidualFunction residuals = [&](const std::vector<double>& values) {
    const TargetEvaluation e = evaluate_target(target, settings, values, true, true);
    progress.record(e.cost);
    priced.emplace_back(values, e.cost);
    const ErrorSeries* s = e.valid ? &e.runs[0].series : nullptr;
    if (!sized) {
      if (!e.valid)
        throw std::invalid_argument("tuning.algorithm: ceres_lm's start is invalid: " + e.failure);
      if (s->errors.empty()) {
        throw std::invalid_argument(
            "tuning.algorithm: ceres_lm needs the tracking-error series "
            "of a run, which the target " +
            target.name() + " does not record (use ipopt_fd)");
      }
      if (!(s->spacing > 0.0) || s->errors.size() < 2) {
        throw std::invalid_argument(
            "tuning.algorithm: ceres_lm needs a series of at least 2 samples");
      }
      errors = s->errors.size();
      inputs = s->inputs.size();
      sized = true;
    }
    const std::size_t length = errors + (effort ? inputs : 0);
    std::vector<double> r(length, 0.0);
    const bool priced_by_penalty = s == nullptr || e.runs[0].metrics.diverged ||
                                   e.cost >= 0.5 * settings.weights.divergence_penalty ||
                                   s->errors.size() != errors || s->inputs.size() != inputs;
    if (priced_by_penalty) {
      std::fill(r.begin(), r.end(), std::sqrt(2.0 * e.cost / static_cast<double>(length)));
      return r;
    }
    const double we = std::sqrt(2.0 * settings.weights.ise * s->spacing);
    const double wu = std::sqrt(2.0 * settings.weights.effort * s->spacing / e.runs[0].duration);
    std::size_t at = 0;
    for (double v : s->errors)
      r[at++] = we * v;
    if (effort) {
      for (double v : s->inputs)
        r[at++] = wu * v;
    }
    return r;
  };
  LeastSquaresOptions options;
  options.max_evaluations = stage.max_evaluations;
  options.checkpoint = stage.checkpoint;
  options.stop_requested = stage.stop_requested;
  SearchResult result = minimize_least_squares(parameters, start, residuals, options);
  progress.finish();
  // Ranked by the target's own cost, like every other stage (the nominal case's cost, which is
  // the stage's cost: check_stage allows ceres_lm only with one priced case).
  const auto known = std::find_if(priced.begin(), priced.end(),
                                  [&](const auto& p) { return p.first == result.best_values; });
  result.best_cost =
      known != priced.end()
          ? known->second
          : evaluate_target(target, settings, result.best_values, settings.nominal_only).cost;
  return result;
}

}  // namespace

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
  for (const SearchOptions& stage : settings.stages)
    check_stage(target, settings, stage);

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
  const CostFunction cost = [&](const std::vector<double>& values) {
    return evaluate_target(target, settings, values, settings.nominal_only).cost;
  };
  for (const SearchOptions& stage : settings.stages) {
    SearchResult r =
        stage.algorithm == "ipopt_fd" ? search_with_ipopt_fd(parameters, best, cost, stage)
        : stage.algorithm == "ceres_lm"
            ? search_with_levenberg_marquardt(target, settings, parameters, best, stage)
            : minimize_bounded(parameters, best, cost, stage,
                               2.0 * settings.weights.divergence_penalty);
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
