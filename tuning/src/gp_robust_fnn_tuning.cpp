#include "afc/tuning/gp_robust_fnn_tuning.hpp"

#include <chrono>
#include <stdexcept>

#include "afc/design/sim/simulator.hpp"
#include "afc/runtime/schemes/gp_robust_fnn.hpp"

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
  return weights.ise * metrics.ise + weights.effort * metrics.control_energy / scenario.duration;
}

Evaluation evaluate(const TuningProblem& problem, const std::vector<double>& values,
                    bool record_trace) {
  Evaluation out;
  design::GpRobustFnnSpec spec = problem.spec;
  for (std::size_t i = 0; i < problem.parameters.size(); ++i) {
    set_tunable(spec, problem.parameters[i].name, values[i]);
  }
  try {
    out.design = design::design_gp_robust_fnn(spec);
  } catch (const std::exception& e) {
    out.failure = e.what();
    out.cost = 2.0 * problem.weights.divergence_penalty;
    return out;
  }
  out.valid = true;
  design::Scenario scenario = problem.scenario;
  scenario.sample_time = out.design.params.sample_time;
  runtime::GpRobustFnnController<double> controller(out.design.params);
  design::SimulationOptions options;
  options.record_trace = record_trace;
  design::SimulationResult sim = design::simulate(*problem.plant, controller, scenario, options);
  out.metrics = std::move(sim.metrics);
  out.trace = std::move(sim.trace);
  out.cost = price(out.metrics, scenario, problem.weights);
  return out;
}

TuningOutcome tune(const TuningProblem& problem) {
  if (!problem.plant)
    throw std::invalid_argument("plant: missing");
  design::Scenario scenario = problem.scenario;
  scenario.sample_time = problem.spec.base.sample_time;
  const std::string why = scenario.validate(*problem.plant);
  if (!why.empty())
    throw std::invalid_argument("scenario." + why);
  if (problem.spec.base.order != problem.plant->state_dimension()) {
    throw std::invalid_argument("controller.order: must equal the plant's state dimension");
  }

  TuningOutcome outcome;
  for (const auto& p : problem.parameters) {
    const double v = tunable_value(problem.spec, p.name);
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
  outcome.search = minimize_bounded(
      problem.parameters, outcome.initial_values,
      [&](const std::vector<double>& values) { return evaluate(problem, values).cost; },
      problem.search, 2.0 * problem.weights.divergence_penalty);
  // The starting point competes too: a search that finds nothing better returns it.
  outcome.best_values = outcome.search.best_cost < outcome.initial.cost ? outcome.search.best_values
                                                                        : outcome.initial_values;
  outcome.best = evaluate(problem, outcome.best_values, /*record_trace=*/true);
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

}  // namespace afc::tuning
