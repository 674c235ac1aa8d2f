#include "afc/tuning/gp_robust_fnn_tuning.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <thread>

#include "afc/design/lmi_gains.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/runtime/math/companion.hpp"
#include "afc/runtime/schemes/gp_robust_fnn.hpp"
#include "afc/tuning/algorithms.hpp"
#include "afc/tuning/cost_gradient.hpp"
#include "afc/tuning/ipopt_search.hpp"
#include "afc/tuning/least_squares_search.hpp"
#include "afc/tuning/warm_start.hpp"

namespace afc::tuning {

const std::vector<std::string>& tunable_names() {
  static const std::vector<std::string> names = {
      "pole_rate", "switching_gain", "learning_rate", "boundary_layer",
      "zeta",      "b_hat_floor",    "lyapunov_q11"};
  return names;
}

namespace {
double* tunable_slot(design::GpRobustFnnSpec& spec, const std::string& name) {
  if (name == "pole_rate")
    return &spec.pole_rate;
  if (name == "switching_gain")
    return &spec.base.switching_gain;
  if (name == "learning_rate")
    return &spec.base.learning_rate;
  if (name == "boundary_layer")
    return &spec.base.boundary_layer;
  if (name == "zeta")
    return &spec.base.zeta;
  if (name == "b_hat_floor")
    return &spec.base.b_hat_floor;
  if (name == "lyapunov_q11") {
    if (spec.q.size() == 0)
      throw std::invalid_argument("lyapunov_q11: Q is not set");
    return &spec.q(0, 0);
  }
  std::string known;
  for (const auto& n : tunable_names())
    known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown tunable '" + name + "' (known: " + known + ")");
}
}  // namespace

bool is_path_tunable(const std::string& name) {
  return name.rfind("controller.", 0) == 0;
}

namespace {
// The candidate's spec: path tunables first (the config reader rebuilds the spec with them), then
// the named ones on top.
design::GpRobustFnnSpec candidate_spec(const TuningProblem& problem,
                                       const std::vector<double>& values) {
  PathValues by_path;
  for (std::size_t i = 0; i < problem.parameters.size(); ++i) {
    if (is_path_tunable(problem.parameters[i].name))
      by_path.emplace_back(problem.parameters[i].name, values[i]);
  }
  if (!by_path.empty() && !problem.spec_with_paths) {
    throw std::invalid_argument(by_path.front().first +
                                ": a path tunable needs the config reader's spec_with_paths");
  }
  design::GpRobustFnnSpec spec = by_path.empty() ? problem.spec : problem.spec_with_paths(by_path);
  for (std::size_t i = 0; i < problem.parameters.size(); ++i) {
    if (!is_path_tunable(problem.parameters[i].name))
      set_tunable(spec, problem.parameters[i].name, values[i]);
  }
  return spec;
}
}  // namespace

double tunable_value(const design::GpRobustFnnSpec& spec, const std::string& name) {
  return *tunable_slot(const_cast<design::GpRobustFnnSpec&>(spec), name);
}

void set_tunable(design::GpRobustFnnSpec& spec, const std::string& name, double value) {
  *tunable_slot(spec, name) = value;
}

double price(const design::Metrics& metrics, const design::Scenario& scenario,
             const CostWeights& weights) {
  if (metrics.diverged) {
    return weights.divergence_penalty * (2.0 - metrics.simulated_time / scenario.duration);
  }
  double violation = 0.0;
  if (metrics.max_abs_u > weights.max_abs_u)
    violation += metrics.max_abs_u / weights.max_abs_u - 1.0;
  const double samples =
      std::max(1.0, std::floor(metrics.simulated_time / scenario.sample_time + 1e-9));
  const double floor_fraction = static_cast<double>(metrics.gain_floor_samples) / samples;
  if (floor_fraction > weights.max_gain_floor_fraction) {
    violation += (floor_fraction - weights.max_gain_floor_fraction) /
                 std::max(weights.max_gain_floor_fraction, 1e-3);
  }
  if (violation > 0.0)
    return 0.5 * weights.divergence_penalty * (1.0 + violation / (1.0 + violation));
  return weights.ise * metrics.ise + weights.effort * metrics.control_energy / scenario.duration;
}

Evaluation evaluate(const TuningProblem& problem, const std::vector<double>& values,
                    bool record_trace) {
  Evaluation out;
  try {
    const design::GpRobustFnnSpec spec = candidate_spec(problem, values);
    out.design = design::design_gp_robust_fnn(spec);
    if (problem.initial_consequents.size() > 0) {
      out.design.params.initial_consequents = problem.initial_consequents;
      runtime::GpRobustFnnController<double>::validate(out.design.params);
    }
  } catch (const std::exception& e) {
    out.failure = e.what();
    out.cost = 2.0 * problem.weights.divergence_penalty;
    return out;
  }
  out.valid = true;
  // Case 0 is the nominal plant and scenario, then the variations. Each case has its own
  // controller and result slot, and the aggregate is formed in case order, so the outcome is the
  // same on any number of threads.
  const std::size_t cases = 1 + problem.variations.size();
  std::vector<design::SimulationResult> results(cases);
  std::vector<double> costs(cases);
  auto run_case = [&](std::size_t k) {
    const design::Plant& plant = k == 0 ? *problem.plant : *problem.variations[k - 1].plant;
    design::Scenario scenario = k == 0 ? problem.scenario : problem.variations[k - 1].scenario;
    scenario.sample_time = out.design.params.sample_time;
    runtime::GpRobustFnnController<double> controller(out.design.params);
    design::SimulationOptions options;
    options.record_trace = record_trace && k == 0;
    results[k] = design::simulate(plant, controller, scenario, options);
    costs[k] = price(results[k].metrics, scenario, problem.weights);
  };
  const int workers = std::max(1, std::min<int>(problem.threads, static_cast<int>(cases)));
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
  out.metrics = std::move(results[0].metrics);
  out.trace = std::move(results[0].trace);
  out.nominal_cost = costs[0];
  out.case_costs = costs;
  out.cost = aggregate_costs(costs, problem.aggregation, problem.cvar_alpha);
  const double margin = out.design.certificate.p_min_eigenvalue,
               wanted = problem.weights.min_p_eigenvalue;
  if (wanted > 0.0 && margin < wanted) {
    const double v = (wanted - margin) / wanted;
    out.cost = std::max(out.cost, 0.5 * problem.weights.divergence_penalty * (1.0 + v / (1.0 + v)));
  }
  const double rate = problem.weights.min_lmi_decay_rate;
  if (rate > 0.0) {
    // The LMI certificate of the error dynamics' decay rate (lmi/ via design/lmi_gains.hpp); a
    // candidate without one is priced like a constraint violation, by how far its slowest pole is
    // from the required rate so that the search has a slope back.
    const Eigen::MatrixXd lambda = runtime::companion_matrix(out.design.params.kappa);
    const design::DecayCertificate c = design::certify_decay_rate(lambda, rate);
    if (!c.feasible) {
      const double abscissa = lambda.eigenvalues().real().maxCoeff();
      const double v = std::max(1e-6, (rate + abscissa) / rate);
      out.cost =
          std::max(out.cost, 0.5 * problem.weights.divergence_penalty * (1.0 + v / (1.0 + v)));
    }
  }
  return out;
}

double aggregate_costs(const std::vector<double>& costs, Aggregation aggregation,
                       double cvar_alpha) {
  if (costs.empty())
    return 0.0;
  switch (aggregation) {
    case Aggregation::kMean: {
      double sum = 0.0;
      for (double c : costs)
        sum += c;
      return sum / static_cast<double>(costs.size());
    }
    case Aggregation::kWorst:
      return *std::max_element(costs.begin(), costs.end());
    case Aggregation::kCvar: {
      std::vector<double> sorted = costs;
      std::sort(sorted.begin(), sorted.end(), std::greater<double>());
      const auto tail = static_cast<std::size_t>(
          std::max(1.0, std::ceil(cvar_alpha * static_cast<double>(sorted.size()) - 1e-12)));
      double sum = 0.0;
      for (std::size_t i = 0; i < tail && i < sorted.size(); ++i)
        sum += sorted[i];
      return sum / static_cast<double>(std::min(tail, sorted.size()));
    }
  }
  return 0.0;
}

bool is_tuning_algorithm(const std::string& name) {
  if (is_derivative_free_algorithm(name))
    return true;
  for (const TuningAlgorithm& a : gradient_tuning_algorithms()) {
    if (a.name == name)
      return true;
  }
  return false;
}

namespace {

// Ipopt on the simulated cost. "ipopt": the exact pathwise gradient (forward-mode AD through the
// runtime controller and the plant, cost_gradient.hpp) wherever the run is smooth; where it is
// priced by a penalty instead (no pathwise derivative), central differences of the cost in
// physical coordinates with a step 1e-6 relative. "ipopt_fd": Ipopt's own finite differences.
SearchResult search_with_ipopt(const TuningProblem& problem, const std::vector<double>& initial,
                               const CostFunction& cost, bool exact_gradient) {
  IpoptOptions options;
  options.max_evaluations = problem.search.max_evaluations;
  options.checkpoint = problem.search.checkpoint;
  options.stop_requested = problem.search.stop_requested;
  GradientFunction gradient;
  if (exact_gradient) {
    gradient = [&](const std::vector<double>& values) {
      const CostGradient g = simulated_cost_gradient(problem, values);
      if (g.smooth)
        return g.gradient;
      std::vector<double> fd(values.size());
      for (std::size_t i = 0; i < values.size(); ++i) {
        const TunableParameter& p = problem.parameters[i];
        const double h = 1e-6 * std::max(std::abs(values[i]), 1e-3 * (p.upper - p.lower));
        std::vector<double> up = values, down = values;
        up[i] = std::min(p.upper, values[i] + h);
        down[i] = std::max(p.lower, values[i] - h);
        fd[i] = (cost(up) - cost(down)) / (up[i] - down[i]);
      }
      return fd;
    };
  }
  return minimize_ipopt(problem.parameters, initial, cost, gradient, options);
}

// Levenberg-Marquardt (Ceres) on the nominal run's residual series: r_k = sqrt(2 w_ise dt) e_k at
// the trace's samples (every 10th controller sample, dt their spacing), plus sqrt(2 w_effort dt /
// T) u_k when effort is weighted, so that (1/2)|r|^2 approximates the cost's ise and effort terms.
// A candidate priced by a penalty (invalid, diverged, constraint broken) gets a flat residual with
// (1/2)|r|^2 equal to its cost, so that LM is pushed back towards feasible ones.
SearchResult search_with_levenberg_marquardt(const TuningProblem& problem,
                                             const std::vector<double>& initial) {
  if (!problem.variations.empty()) {
    throw std::invalid_argument(
        "tuning.algorithm: ceres_lm fits the nominal case's error series; it does not price "
        "tuning.scenarios (use an NLopt algorithm or ipopt)");
  }
  const Evaluation start = evaluate(problem, initial, /*record_trace=*/true);
  const std::size_t rows = start.trace.rows.size();
  const std::size_t outputs = problem.plant->input_dimension();
  const bool effort = problem.weights.effort > 0.0;
  const std::size_t length = rows * (effort ? 2 : 1) * outputs;
  if (rows < 2)
    throw std::invalid_argument("tuning.algorithm: ceres_lm needs a trace of at least 2 samples");
  const ResidualFunction residuals = [&problem, rows, length,
                                      effort](const std::vector<double>& values) {
    const Evaluation e = evaluate(problem, values, /*record_trace=*/true);
    std::vector<double> r(length, 0.0);
    const bool priced_by_penalty = !e.valid || e.metrics.diverged ||
                                   e.cost >= 0.5 * problem.weights.divergence_penalty ||
                                   e.trace.rows.size() != rows;
    if (priced_by_penalty) {
      std::fill(r.begin(), r.end(), std::sqrt(2.0 * e.cost / static_cast<double>(length)));
      return r;
    }
    const auto& columns = e.trace.columns;
    const double dt = e.trace.rows[1][0] - e.trace.rows[0][0];
    std::vector<std::size_t> error_columns, input_columns;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c].rfind("e", 0) == 0)
        error_columns.push_back(c);
      if (columns[c].rfind("u", 0) == 0)
        input_columns.push_back(c);
    }
    const double we = std::sqrt(2.0 * problem.weights.ise * dt);
    const double wu = std::sqrt(2.0 * problem.weights.effort * dt / problem.scenario.duration);
    std::size_t at = 0;
    for (const auto& row : e.trace.rows) {
      for (std::size_t c : error_columns)
        r[at++] = we * row[c];
      if (effort) {
        for (std::size_t c : input_columns)
          r[at++] = wu * row[c];
      }
    }
    return r;
  };
  LeastSquaresOptions options;
  options.max_evaluations = problem.search.max_evaluations;
  options.checkpoint = problem.search.checkpoint;
  options.stop_requested = problem.search.stop_requested;
  SearchResult result = minimize_least_squares(problem.parameters, initial, residuals, options);
  // Rank the result by the tuner's own cost, like every other back end.
  result.best_cost = evaluate(problem, result.best_values).cost;
  return result;
}

}  // namespace

TuningOutcome tune(const TuningProblem& problem) {
  if (!problem.plant)
    throw std::invalid_argument("plant: missing");
  if (problem.warm_start == WarmStart::kIdentification) {
    TuningProblem warmed = problem;
    warmed.warm_start = WarmStart::kNone;
    warmed.initial_consequents = identify_consequent_warm_start(problem).consequents;
    return tune(warmed);
  }
  design::Scenario scenario = problem.scenario;
  scenario.sample_time = problem.spec.base.sample_time;
  const std::string why = scenario.validate(*problem.plant);
  if (!why.empty())
    throw std::invalid_argument("scenario." + why);
  for (const TuningCase& c : problem.variations) {
    if (!c.plant)
      throw std::invalid_argument("tuning.scenarios." + c.name + ": plant missing");
    design::Scenario v = c.scenario;
    v.sample_time = problem.spec.base.sample_time;
    const std::string bad = v.validate(*c.plant);
    if (!bad.empty())
      throw std::invalid_argument("tuning.scenarios." + c.name + "." + bad);
  }
  if (!(problem.cvar_alpha > 0.0 && problem.cvar_alpha <= 1.0)) {
    throw std::invalid_argument("tuning.scenarios.cvar_alpha: must lie in (0, 1]");
  }
  if (problem.spec.base.order != problem.plant->state_dimension()) {
    throw std::invalid_argument("controller.order: must equal the plant's state dimension");
  }

  TuningOutcome outcome;
  for (const auto& p : problem.parameters) {
    if (is_path_tunable(p.name) && !problem.configured_path_value) {
      throw std::invalid_argument("tuning.parameters." + p.name +
                                  ": a path tunable needs the config reader's configured values");
    }
    const double v = is_path_tunable(p.name) ? problem.configured_path_value(p.name)
                                             : tunable_value(problem.spec, p.name);
    if (!(v >= p.lower && v <= p.upper)) {
      throw std::invalid_argument("tuning.parameters." + p.name +
                                  ": the configured starting value lies outside [min, max]");
    }
    outcome.initial_values.push_back(v);
  }
  const auto start = std::chrono::steady_clock::now();
  outcome.initial = evaluate(problem, outcome.initial_values);
  if (!outcome.initial.valid) {
    throw std::invalid_argument("controller: the starting configuration is invalid: " +
                                outcome.initial.failure);
  }
  // Every run that breaks a constraint, diverges or cannot be designed costs at least half the
  // divergence penalty (price above), so a cost below it meets every constraint.
  SearchOptions search = problem.search;
  search.feasible_below = 0.5 * problem.weights.divergence_penalty;
  const CostFunction cost = [&](const std::vector<double>& values) {
    return evaluate(problem, values).cost;
  };
  if (search.algorithm == "ipopt" || search.algorithm == "ipopt_fd") {
    outcome.search =
        search_with_ipopt(problem, outcome.initial_values, cost, search.algorithm == "ipopt");
  } else if (search.algorithm == "ceres_lm") {
    outcome.search = search_with_levenberg_marquardt(problem, outcome.initial_values);
  } else {
    outcome.search = minimize_bounded(problem.parameters, outcome.initial_values, cost, search,
                                      2.0 * problem.weights.divergence_penalty);
  }
  // The starting point competes too: a search that finds nothing better returns it.
  outcome.best_values = outcome.search.best_cost < outcome.initial.cost ? outcome.search.best_values
                                                                        : outcome.initial_values;
  outcome.best = evaluate(problem, outcome.best_values, /*record_trace=*/true);
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace afc::tuning
