// Shared pieces of the reproductions (not installed).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "afc/design/plants/plant.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/examples/reproduction.hpp"

namespace afc::examples::detail {

Reproduction seed000_parameter_drift();
Reproduction seed000_pendulum_robustness();
Reproduction seed001_flexible_joint();
Reproduction seed001_two_link_robot();
Reproduction seed001_type1_vs_type2();
Reproduction seed002_pendulum_alpha_sweep();
Reproduction seed002_coupled_pendulums();
Reproduction seed002_two_link_robot();
Reproduction seed003_gyroscope();
Reproduction seed004_two_link_robot();

/// Simulates with a trace every `trace_every` samples and labels the run.
template <typename Controller>
Run simulate_run(const std::string& label, const design::Plant& plant, Controller& controller,
                 const design::Scenario& scenario, long trace_every) {
  design::SimulationOptions o;
  o.record_trace = true;
  o.trace_every = trace_every;
  design::SimulationResult r = design::simulate(plant, controller, scenario, o);
  return Run{label, std::move(r.trace), std::move(r.metrics), std::nullopt};
}

/// The option `key` (seconds of simulated time): > 0 and at most 1e5 s (a longer run is a typo,
/// not an experiment), else `fallback` when absent. Fails naming the field otherwise.
double duration_option(const io::JsonField& options, const char* key, double fallback);

/// The list option `key`, or `fallback` when absent; every entry must satisfy `valid`, else the
/// entry's field fails with `reason`.
std::vector<double> numbers_option(const io::JsonField& options, const char* key,
                                   std::vector<double> fallback, bool (*valid)(double),
                                   const char* reason);

/// Index of `name` in the trace columns (throws std::logic_error when absent).
std::size_t column(const design::Trace& trace, const std::string& name);

/// Max |column| over rows with t >= from.
double max_abs(const design::Trace& trace, const std::string& name, double from = 0.0);
double max_value(const design::Trace& trace, const std::string& name, double from = 0.0);
double min_value(const design::Trace& trace, const std::string& name, double from = 0.0);

/// Appends a column `name` = (1/2) int_0^t sum_i e_i^2 dt (trapezoid over the recorded rows).
void append_running_cost(design::Trace& trace, const std::vector<std::string>& errors,
                         const std::string& name);

/// Curves of `column` for every run, titled "<label>".
std::vector<Curve> per_run(const std::vector<Run>& runs, const std::string& column);

}  // namespace afc::examples::detail
