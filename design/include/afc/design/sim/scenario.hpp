// One closed-loop simulation scenario and what it measures.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "afc/design/plants/plant.hpp"
#include "afc/design/sim/signal.hpp"

namespace afc::design {

struct Scenario {
  double duration = 20.0;         ///< [s]
  double plant_step = 1e-4;       ///< RK4 step h [s]
  double sample_time = 1e-4;      ///< controller period T_s, an integer multiple of h [s]
  Eigen::VectorXd initial_state;  ///< also the state history before t = 0 for delayed plants
  /// One reference per tracked output y_i. For a companion-form plant the controller receives
  /// [r_i, r_i', ..., r_i^(r_i)] for each output in turn (r_i its relative degree).
  std::vector<Signal> references;
  /// One disturbance per channel of the plant (empty: none), added as the plant defines.
  std::vector<Signal> disturbances;
  /// Measurement noise: empty, or one signal per state, added to the state the controller reads
  /// at each sample (the plant, the errors and the metrics use the true state).
  std::vector<Signal> measurement_noise;
  double transient = 5.0;         ///< max |e| is measured from this time on [s]
  double divergence_bound = 1e3;  ///< a run stops as diverged when any |x_i| exceeds it

  /// Empty when valid for `plant`, else "FIELD: reason".
  std::string validate(const Plant& plant) const;
  /// Controller samples per run (duration / sample_time, rounded down).
  long samples() const;
  /// Plant steps per controller sample.
  long substeps() const;
};

/// Closed-loop figures of one run. The tracking errors are e_i = r_i - y_i, summed over the
/// outputs; integrals are Riemann sums on the plant grid (left end points).
struct Metrics {
  double ise = 0.0;                        ///< int sum_i e_i^2 dt
  double iae = 0.0;                        ///< int sum_i |e_i| dt
  double itae = 0.0;                       ///< int t sum_i |e_i| dt
  double rms_error = 0.0;                  ///< sqrt(ISE / simulated time)
  double max_error_after_transient = 0.0;  ///< max_i |e_i(t)|, t >= transient
  double max_abs_u = 0.0;                  ///< max_j |u_j|
  double control_energy = 0.0;             ///< int sum_j u_j^2 dt
  double rms_u = 0.0;                      ///< sqrt(control energy / simulated time)
  double u_total_variation = 0.0;          ///< sum over samples of |u_j(k) - u_j(k-1)| (chattering)
  double simulated_time = 0.0;             ///< [s] (less than duration when diverged)
  bool diverged = false;
  long fault_samples = 0;       ///< samples with a non-finite input or output (held output)
  long gain_floor_samples = 0;  ///< samples where the controller's gain floor was active
  long saturated_samples = 0;   ///< samples where the output limit clipped u
  long controller_samples = 0;  ///< controller samples run (fewer than samples() when diverged)
  /// saturated_samples / controller_samples: the fraction of samples at which some input was at
  /// its bound (the controller reported kFaultOutputSaturated).
  double saturation_fraction = 0.0;
  /// ||x(t_k) - x_hat_k||_2 over the samples, for controllers that expose their state estimate
  /// x_hat (`state_estimate()`, as long as the state): the largest and the RMS value. Only
  /// samples whose inputs were finite count; observer_samples is 0 for other controllers.
  double max_observer_error = 0.0;
  double rms_observer_error = 0.0;
  long observer_samples = 0;
  std::vector<double> max_parameter_norms;  ///< max over time of each parameter block's norm
};

/// Sampled signals of a run, one row per recorded controller sample.
struct Trace {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  std::string to_csv() const;
};

struct SimulationResult {
  Metrics metrics;
  Trace trace;
};

}  // namespace afc::design
