// Closed-loop simulation: fixed-step RK4 plant, sampled controller with zero-order hold.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "afc/design/plants/plant.hpp"
#include "afc/design/sim/delay_history.hpp"
#include "afc/design/sim/rk4.hpp"
#include "afc/design/sim/scenario.hpp"
#include "afc/runtime/faults.hpp"

namespace afc::design {

struct SimulationOptions {
  bool record_trace = false;
  long trace_every = 10;  ///< record every k-th controller sample
};

namespace detail {
// Controllers may expose parameter-block norms for traces and metrics; detect them.
template <typename C, typename = void>
struct has_parameter_norms : std::false_type {};
template <typename C>
struct has_parameter_norms<
    C, std::void_t<decltype(std::declval<const C&>().parameter_block_count()),
                   decltype(std::declval<const C&>().consequent_norm(Eigen::Index{}))>>
    : std::true_type {};

template <typename C>
Eigen::Index parameter_blocks(const C& c) {
  if constexpr (has_parameter_norms<C>::value) {
    return c.parameter_block_count();
  } else {
    return 0;
  }
}
template <typename C>
double parameter_norm(const C& c, Eigen::Index k) {
  if constexpr (has_parameter_norms<C>::value) {
    return c.consequent_norm(k);
  } else {
    (void)c, (void)k;
    return 0.0;
  }
}

// Controllers with an observer may expose its state estimate (x_hat, as long as the state).
template <typename C, typename = void>
struct has_state_estimate : std::false_type {};
template <typename C>
struct has_state_estimate<C, std::void_t<decltype(std::declval<const C&>().state_estimate())>>
    : std::true_type {};

// ||x - x_hat||_2^2 of the controller's estimate, or -1 when it has none of the state's length.
template <typename C>
double squared_estimate_error(const C& c, const Eigen::VectorXd& x) {
  if constexpr (has_state_estimate<C>::value) {
    const auto& estimate = c.state_estimate();
    if (static_cast<Eigen::Index>(estimate.size()) != x.size())
      return -1.0;
    double sum = 0.0;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double e = x[i] - static_cast<double>(estimate[i]);
      sum += e * e;
    }
    return sum;
  } else {
    (void)c, (void)x;
    return -1.0;
  }
}
}  // namespace detail

/// Runs `controller` (the runtime object itself, as embedded) against `plant`.
///
/// At each sample t_k = k T_s the controller sees the state x(t_k) (plus the scenario's measurement
/// noise, if any) and, for each output i
/// of a companion-form plant, the reference derivatives [r_i, ..., r_i^(r_i)](t_k) (a plant not in
/// companion form has one output, x_1, and receives [r, r', r'']). Its inputs are held while the
/// plant takes T_s / h RK4 steps of size h; disturbances are evaluated at the stage times, delayed
/// states are interpolated from the stored history (DelayHistory). Times are step index * h, never
/// accumulated, so runs are bit-for-bit repeatable.
///
/// Controller requirements: `void step(const double* x, const double* r, double* u) noexcept` and
/// `std::uint32_t faults() const`; optionally `parameter_block_count()` and `consequent_norm(k)`,
/// and `state_estimate()` (x_hat of the last step, indexable, as long as the state) for the
/// observer-error metrics, compared with the true state x(t_k) after each step.
/// Precondition: scenario.validate(plant) is empty.
template <typename Controller>
SimulationResult simulate(const Plant& plant, Controller& controller, const Scenario& scenario,
                          const SimulationOptions& options = {}) {
  const int n = plant.state_dimension(), m = plant.input_dimension(),
            nd = plant.disturbance_dimension();
  const long substeps = scenario.substeps();
  const long samples = scenario.samples();
  const double h = scenario.plant_step;
  const Eigen::Index blocks = detail::parameter_blocks(controller);

  // Outputs: the first state of each companion block (or x_1), and the reference layout.
  std::vector<int> output_state, reference_order;
  if (const auto* companion = dynamic_cast<const CompanionPlant*>(&plant)) {
    int offset = 0;
    for (int r : companion->relative_degrees()) {
      output_state.push_back(offset);
      reference_order.push_back(r);
      offset += r;
    }
  } else {
    output_state.push_back(0);
    reference_order.push_back(2);
  }
  const std::size_t outputs = output_state.size();
  int reference_size = 0;
  for (int r : reference_order)
    reference_size += r + 1;

  const std::vector<double> delays = plant.delays();
  double max_delay = 0.0;
  for (double d : delays)
    max_delay = std::max(max_delay, d);

  SimulationResult result;
  Metrics& metrics = result.metrics;
  metrics.max_parameter_norms.assign(static_cast<std::size_t>(blocks), 0.0);
  if (options.record_trace) {
    auto& cols = result.trace.columns;
    cols.push_back("t");
    for (int i = 0; i < n; ++i)
      cols.push_back("x" + std::to_string(i + 1));
    for (std::size_t i = 0; i < outputs; ++i) {
      const std::string suffix = outputs > 1 ? std::to_string(i + 1) : "";
      cols.push_back("r" + suffix);
      cols.push_back("e" + suffix);
    }
    for (int j = 0; j < m; ++j)
      cols.push_back(m > 1 ? "u" + std::to_string(j + 1) : "u");
    for (Eigen::Index k = 0; k < blocks; ++k)
      cols.push_back("theta" + std::to_string(k) + "_norm");
    cols.push_back("faults");
  }

  Eigen::VectorXd x = scenario.initial_state;
  Eigen::VectorXd measured = x;  // what the controller reads: x plus measurement noise
  Eigen::VectorXd reference(reference_size), u = Eigen::VectorXd::Zero(m),
                                             u_previous = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd disturbance = Eigen::VectorXd::Zero(nd);
  Rk4Workspace workspace(n);
  DelayHistory history(n, h, max_delay, scenario.initial_state);
  std::vector<Eigen::VectorXd> delayed_states(delays.size(), Eigen::VectorXd::Zero(n));
  std::vector<const double*> delayed_pointers(delays.size());
  for (std::size_t j = 0; j < delays.size(); ++j)
    delayed_pointers[j] = delayed_states[j].data();
  long grid_index = 0;
  double observer_error_sum = 0.0;  // sum over samples of ||x - x_hat||^2

  auto rhs = [&](double t, const Eigen::VectorXd& state, Eigen::VectorXd& out) {
    for (int c = 0; c < nd && c < static_cast<int>(scenario.disturbances.size()); ++c) {
      disturbance[c] = scenario.disturbances[static_cast<std::size_t>(c)].value(t);
    }
    for (std::size_t j = 0; j < delays.size(); ++j)
      history.evaluate(t - delays[j], delayed_states[j]);
    PlantInput in;
    in.t = t;
    in.u = u.data();
    in.d = scenario.disturbances.empty() ? nullptr : disturbance.data();
    in.delayed = delays.empty() ? nullptr : delayed_pointers.data();
    plant.derivative(state.data(), in, out.data());
  };

  for (long k = 0; k < samples; ++k) {
    const double t_sample = static_cast<double>(k * substeps) * h;
    int at = 0;
    for (std::size_t i = 0; i < outputs; ++i) {
      for (int d = 0; d <= reference_order[i]; ++d)
        reference[at++] = scenario.references[i].derivative(t_sample, d);
    }
    const double* seen = x.data();
    if (!scenario.measurement_noise.empty()) {
      for (int i = 0; i < n; ++i)
        measured[i] =
            x[i] + scenario.measurement_noise[static_cast<std::size_t>(i)].value(t_sample);
      seen = measured.data();
    }
    controller.step(seen, reference.data(), u.data());
    const std::uint32_t faults = controller.faults();
    if (faults & (runtime::kFaultNonFiniteInput | runtime::kFaultNonFiniteOutput))
      ++metrics.fault_samples;
    if (faults & runtime::kFaultGainFloorActive)
      ++metrics.gain_floor_samples;
    if (faults & runtime::kFaultOutputSaturated)
      ++metrics.saturated_samples;
    ++metrics.controller_samples;
    if (!(faults & runtime::kFaultNonFiniteInput)) {
      const double squared = detail::squared_estimate_error(controller, x);
      if (squared >= 0.0) {
        ++metrics.observer_samples;
        observer_error_sum += squared;
        metrics.max_observer_error = std::max(metrics.max_observer_error, std::sqrt(squared));
      }
    }
    metrics.max_abs_u = std::max(metrics.max_abs_u, u.cwiseAbs().maxCoeff());
    if (k > 0)
      metrics.u_total_variation += (u - u_previous).cwiseAbs().sum();
    u_previous = u;
    for (Eigen::Index b = 0; b < blocks; ++b) {
      auto& slot = metrics.max_parameter_norms[static_cast<std::size_t>(b)];
      slot = std::max(slot, detail::parameter_norm(controller, b));
    }
    if (options.record_trace && k % options.trace_every == 0) {
      std::vector<double> row;
      row.push_back(t_sample);
      for (int i = 0; i < n; ++i)
        row.push_back(x[i]);
      for (std::size_t i = 0; i < outputs; ++i) {
        const double r = scenario.references[i].value(t_sample);
        row.push_back(r);
        row.push_back(r - x[output_state[i]]);
      }
      for (int j = 0; j < m; ++j)
        row.push_back(u[j]);
      for (Eigen::Index b = 0; b < blocks; ++b)
        row.push_back(detail::parameter_norm(controller, b));
      row.push_back(static_cast<double>(faults));
      result.trace.rows.push_back(std::move(row));
    }

    for (long s = 0; s < substeps; ++s, ++grid_index) {
      const double t = static_cast<double>(grid_index) * h;
      double error_sum = 0.0, abs_sum = 0.0, largest = 0.0;
      for (std::size_t i = 0; i < outputs; ++i) {
        const double e = scenario.references[i].value(t) - x[output_state[i]];
        error_sum += e * e;
        abs_sum += std::abs(e);
        largest = std::max(largest, std::abs(e));
      }
      metrics.ise += error_sum * h;
      metrics.iae += abs_sum * h;
      metrics.itae += t * abs_sum * h;
      metrics.control_energy += u.squaredNorm() * h;
      if (t >= scenario.transient)
        metrics.max_error_after_transient = std::max(metrics.max_error_after_transient, largest);

      if (delays.empty()) {
        rk4_step(rhs, t, h, x, workspace);
      } else {
        // Record (x_k, x'(t_k)) before the stages read the history up to t_k.
        rhs(t, x, workspace.k1);
        history.push(grid_index, x, workspace.k1);
        rk4_step_with_first_stage(rhs, t, h, x, workspace);
      }
      if (!x.allFinite() || x.cwiseAbs().maxCoeff() > scenario.divergence_bound) {
        metrics.diverged = true;
        metrics.simulated_time = t + h;
        break;
      }
    }
    if (metrics.diverged)
      break;
  }
  if (!metrics.diverged)
    metrics.simulated_time = static_cast<double>(samples * substeps) * h;
  if (metrics.simulated_time > 0.0) {
    metrics.rms_error = std::sqrt(metrics.ise / metrics.simulated_time);
    metrics.rms_u = std::sqrt(metrics.control_energy / metrics.simulated_time);
  }
  if (metrics.controller_samples > 0) {
    metrics.saturation_fraction = static_cast<double>(metrics.saturated_samples) /
                                  static_cast<double>(metrics.controller_samples);
  }
  if (metrics.observer_samples > 0) {
    metrics.rms_observer_error =
        std::sqrt(observer_error_sum / static_cast<double>(metrics.observer_samples));
  }
  return result;
}

}  // namespace afc::design
