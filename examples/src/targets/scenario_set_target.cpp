#include "scenario_set_target.hpp"

#include <cmath>
#include <stdexcept>

namespace afc::examples::detail {

tuning::CaseRun case_run(design::SimulationResult&& result, const design::Scenario& scenario) {
  tuning::CaseRun run;
  run.metrics = std::move(result.metrics);
  run.trace = std::move(result.trace);
  run.duration = scenario.duration;
  run.sample_time = scenario.sample_time;
  return run;
}

ScenarioSetTarget::ScenarioSetTarget(std::string name, std::string scheme,
                                     std::vector<tuning::TunableParameter> parameters,
                                     std::vector<double> paper_values,
                                     std::vector<TargetCase> cases)
    : name_(std::move(name)),
      scheme_(std::move(scheme)),
      parameters_(std::move(parameters)),
      paper_values_(std::move(paper_values)),
      cases_(std::move(cases)) {}

std::vector<std::string> ScenarioSetTarget::case_names() const {
  std::vector<std::string> names;
  for (const TargetCase& c : cases_)
    names.push_back(c.name);
  return names;
}

void ScenarioSetTarget::check_values(const std::vector<double>& values) const {
  if (values.size() != parameters_.size()) {
    throw std::invalid_argument("values: expected " + std::to_string(parameters_.size()) +
                                " entries");
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]))
      throw std::invalid_argument(parameters_[i].name + ": must be finite");
  }
}

tuning::CaseRun ScenarioSetTarget::run_case(const std::vector<double>& values, std::size_t k,
                                            bool record_trace) const {
  if (k >= cases_.size())
    throw std::invalid_argument("case: index out of range");
  check_values(values);
  return simulate_case(values, cases_[k], record_trace);
}

io::FrozenFile ScenarioSetTarget::freeze(const std::vector<double>& values) const {
  check_values(values);
  io::FrozenFile f = freeze_controller(values);
  f.provenance["tuning_target"] = name_;
  return f;
}

tuning::TargetTuning example_tuning(double ise_weight, double effort_weight,
                                    std::vector<tuning::SearchOptions> stages) {
  tuning::TargetTuning t;
  t.weights.ise = ise_weight;
  t.weights.effort = effort_weight;
  t.aggregation = tuning::Aggregation::kMean;
  t.threads = 2;
  t.stages = std::move(stages);
  return t;
}

tuning::SearchOptions global_stage(int evaluations) {
  tuning::SearchOptions s;
  s.algorithm = "GN_CRS2_LM";
  s.max_evaluations = evaluations;
  s.seed = 1;
  return s;
}

tuning::SearchOptions local_stage(int evaluations, double initial_step) {
  tuning::SearchOptions s;
  s.algorithm = "LN_BOBYQA";
  s.max_evaluations = evaluations;
  s.initial_step = initial_step;
  return s;
}

}  // namespace afc::examples::detail
