// Closed-loop simulation: fixed-step RK4 plant, sampled controller with zero-order hold.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "afc/design/plants/plant.hpp"
#include "afc/design/sim/rk4.hpp"
#include "afc/design/sim/scenario.hpp"
#include "afc/runtime/faults.hpp"

namespace afc::design {

struct SimulationOptions {
  bool record_trace = false;
  long trace_every = 10;  ///< record every k-th controller sample
};

/// Runs `controller` (the runtime object itself, as embedded) against `plant`.
///
/// At each sample t_k = k T_s the controller sees the exact state x(t_k) and the reference
/// derivatives [r, r', ..., r^{(n)}](t_k) and returns u, held constant while the plant takes
/// T_s / h RK4 steps of size h (the disturbance is evaluated at the RK4 stage times). Times are
/// computed as step index * h, never accumulated, so runs are bit-for-bit repeatable.
///
/// Controller requirements: `double step(const double* x, const double* r) noexcept`,
/// `std::uint32_t faults() const`, `Eigen::Index parameter_block_count() const` and
/// `double consequent_norm(Eigen::Index k) const`.
/// Preconditions: scenario.validate(plant.state_dimension()) is empty; the plant has one input,
/// one disturbance channel and no state delays (MIMO and delayed plants: see the issue tracker).
template <typename Controller>
SimulationResult simulate(const Plant& plant, Controller& controller, const Scenario& scenario,
                          const SimulationOptions& options = {}) {
  const int n = plant.state_dimension();
  const long substeps = scenario.substeps();
  const long samples = scenario.samples();
  const double h = scenario.plant_step;
  const Eigen::Index blocks = controller.parameter_block_count();

  SimulationResult result;
  Metrics& m = result.metrics;
  m.max_parameter_norms.assign(static_cast<std::size_t>(blocks), 0.0);
  if (options.record_trace) {
    auto& cols = result.trace.columns;
    cols.push_back("t");
    for (int i = 0; i < n; ++i)
      cols.push_back("x" + std::to_string(i + 1));
    cols.insert(cols.end(), {"r", "e", "u"});
    for (Eigen::Index k = 0; k < blocks; ++k)
      cols.push_back("theta" + std::to_string(k) + "_norm");
    cols.push_back("faults");
  }

  Eigen::VectorXd x = scenario.initial_state;
  Eigen::VectorXd reference(n + 1);
  Rk4Workspace workspace(n);
  auto rhs = [&](double t, const Eigen::VectorXd& state, double u, Eigen::VectorXd& out) {
    const double d = scenario.disturbance.value(t);
    PlantInput in;
    in.t = t;
    in.u = &u;
    in.d = &d;
    plant.derivative(state.data(), in, out.data());
  };

  for (long k = 0; k < samples; ++k) {
    const double t_sample = static_cast<double>(k * substeps) * h;
    for (int i = 0; i <= n; ++i)
      reference[i] = scenario.reference.derivative(t_sample, i);
    const double u = controller.step(x.data(), reference.data());
    const std::uint32_t faults = controller.faults();
    if (faults & (runtime::kFaultNonFiniteInput | runtime::kFaultNonFiniteOutput))
      ++m.fault_samples;
    if (faults & runtime::kFaultGainFloorActive)
      ++m.gain_floor_samples;
    if (faults & runtime::kFaultOutputSaturated)
      ++m.saturated_samples;
    m.max_abs_u = std::max(m.max_abs_u, std::abs(u));
    for (Eigen::Index b = 0; b < blocks; ++b) {
      auto& slot = m.max_parameter_norms[static_cast<std::size_t>(b)];
      slot = std::max(slot, controller.consequent_norm(b));
    }
    if (options.record_trace && k % options.trace_every == 0) {
      std::vector<double> row;
      row.push_back(t_sample);
      for (int i = 0; i < n; ++i)
        row.push_back(x[i]);
      row.insert(row.end(), {reference[0], reference[0] - x[0], u});
      for (Eigen::Index b = 0; b < blocks; ++b)
        row.push_back(controller.consequent_norm(b));
      row.push_back(static_cast<double>(controller.faults()));
      result.trace.rows.push_back(std::move(row));
    }

    for (long s = 0; s < substeps; ++s) {
      const double t = static_cast<double>(k * substeps + s) * h;
      const double e = scenario.reference.value(t) - x[0];
      m.ise += e * e * h;
      m.iae += std::abs(e) * h;
      m.control_energy += u * u * h;
      if (t >= scenario.transient)
        m.max_error_after_transient = std::max(m.max_error_after_transient, std::abs(e));

      rk4_step([&](double tau, const Eigen::VectorXd& state,
                   Eigen::VectorXd& out) { rhs(tau, state, u, out); },
               t, h, x, workspace);

      if (!x.allFinite() || x.cwiseAbs().maxCoeff() > scenario.divergence_bound) {
        m.diverged = true;
        m.simulated_time = t + h;
        return result;
      }
    }
  }
  m.simulated_time = static_cast<double>(samples * substeps) * h;
  return result;
}

}  // namespace afc::design
