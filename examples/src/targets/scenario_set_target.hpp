// What every seed example's tuning target shares: a scheme run on a named list of cases (a plant
// and a scenario each, case 0 the paper's), a parameter box with the paper's values, and the
// plumbing around them (case and value checks, the CaseRun of a simulation, the frozen file's
// provenance, the cost and search stages of the examples). A target file then says only what is
// particular to its example: the cases, the box and how values become a controller.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "afc/design/plants/plant.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/tuning/target.hpp"

namespace afc::examples::detail {

/// One case of a target: a plant and a scenario, named for the reports.
struct TargetCase {
  std::string name;
  std::shared_ptr<const design::Plant> plant;
  design::Scenario scenario;
};

/// A case on a plant of type `P` built from its parameters `params`.
template <typename P, typename Params>
TargetCase make_case(std::string name, const Params& params, design::Scenario scenario) {
  return {std::move(name), std::make_shared<P>(params), std::move(scenario)};
}

/// The CaseRun of a finished simulation of `scenario` (metrics, trace, duration, sample time).
tuning::CaseRun case_run(design::SimulationResult&& result, const design::Scenario& scenario);

/// A target over a fixed list of cases. run_case() and freeze() check the case index and the
/// values (one finite number per parameter) before the derived class sees them.
class ScenarioSetTarget : public tuning::TuningTarget {
 public:
  ScenarioSetTarget(std::string name, std::string scheme,
                    std::vector<tuning::TunableParameter> parameters,
                    std::vector<double> paper_values, std::vector<TargetCase> cases);

  std::string name() const final { return name_; }
  std::string scheme() const final { return scheme_; }
  std::vector<tuning::TunableParameter> parameters() const final { return parameters_; }
  std::vector<double> initial_values() const final { return paper_values_; }
  std::vector<std::string> case_names() const final;
  tuning::CaseRun run_case(const std::vector<double>& values, std::size_t k,
                           bool record_trace) const final;
  io::FrozenFile freeze(const std::vector<double>& values) const final;

 protected:
  /// Simulates the controller of `values` (already checked) on `c`.
  virtual tuning::CaseRun simulate_case(const std::vector<double>& values, const TargetCase& c,
                                        bool record_trace) const = 0;
  /// The frozen file of the controller of `values` (already checked), without provenance.
  virtual io::FrozenFile freeze_controller(const std::vector<double>& values) const = 0;

 private:
  void check_values(const std::vector<double>& values) const;

  std::string name_;
  std::string scheme_;
  std::vector<tuning::TunableParameter> parameters_;
  std::vector<double> paper_values_;
  std::vector<TargetCase> cases_;
};

/// The common shape of a scheme target: the controller is `Controller(params_of(values))`,
/// simulated as is (the trace every `trace_every` samples), and frozen by `freeze_params`
/// (io::freeze of the parameters unless given).
template <typename Controller, typename Params>
class SchemeTarget final : public ScenarioSetTarget {
 public:
  using ParamsOf = std::function<Params(const std::vector<double>&)>;
  using FreezeParams = std::function<io::FrozenFile(const Params&)>;

  SchemeTarget(
      std::string name, std::string scheme, std::vector<tuning::TunableParameter> parameters,
      std::vector<double> paper_values, std::vector<TargetCase> cases, ParamsOf params_of,
      int trace_every, FreezeParams freeze_params = [](const Params& p) { return io::freeze(p); })
      : ScenarioSetTarget(std::move(name), std::move(scheme), std::move(parameters),
                          std::move(paper_values), std::move(cases)),
        params_of_(std::move(params_of)),
        freeze_params_(std::move(freeze_params)),
        trace_every_(trace_every) {}

 protected:
  tuning::CaseRun simulate_case(const std::vector<double>& values, const TargetCase& c,
                                bool record_trace) const override {
    Controller controller(params_of_(values));
    design::SimulationOptions o;
    o.record_trace = record_trace;
    o.trace_every = trace_every_;
    return case_run(design::simulate(*c.plant, controller, c.scenario, o), c.scenario);
  }
  io::FrozenFile freeze_controller(const std::vector<double>& values) const override {
    return freeze_params_(params_of_(values));
  }

 private:
  ParamsOf params_of_;
  FreezeParams freeze_params_;
  int trace_every_;
};

/// The examples' cost: weights.ise ISE + weights.effort mean u^2, cases averaged, on 2 threads,
/// with the given search stages.
tuning::TargetTuning example_tuning(double ise_weight, double effort_weight,
                                    std::vector<tuning::SearchOptions> stages);
/// A global CRS2 stage (seed 1) of `evaluations` evaluations.
tuning::SearchOptions global_stage(int evaluations);
/// A local BOBYQA stage of `evaluations` evaluations, initial step `initial_step` (unit box).
tuning::SearchOptions local_stage(int evaluations, double initial_step);

}  // namespace afc::examples::detail
