// Closed-loop simulation in a generic scalar (double or ceres::Jet), for exact derivatives of a
// simulated cost with respect to the controller's parameters (forward mode, pathwise).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/sim/scenario.hpp"
#include "afc/runtime/faults.hpp"

namespace afc::design {

/// The integrals a tuning cost is made of, in the simulation's scalar, plus the run's counts.
/// Defined as in Metrics (scenario.hpp): left-end-point Riemann sums on the plant grid.
template <typename T>
struct DifferentiableMetrics {
  T ise = T(0.0);             ///< int sum_i e_i^2 dt
  T control_energy = T(0.0);  ///< int sum_j u_j^2 dt
  T max_abs_u = T(0.0);       ///< max_j |u_j| over the samples
  double simulated_time = 0.0;
  bool diverged = false;
  long fault_samples = 0;
  long gain_floor_samples = 0;
  long saturated_samples = 0;
};

/// The right-hand side of a SISO companion plant x_n' = f(x) + g(x) u + d, for a model that
/// offers templated `drift_formula(x)` and `gain_formula(x)` (e.g. InvertedPendulum). The
/// arithmetic is that of CompanionPlant::derivative, so a double run is the plant's own.
template <typename Model>
class SisoCompanionDynamics {
 public:
  SisoCompanionDynamics(const Model& model, int order) : model_(model), order_(order) {}

  int state_dimension() const { return order_; }
  std::vector<int> relative_degrees() const { return {order_}; }
  int input_dimension() const { return 1; }

  /// dx = x'(t) for input u (one value) and disturbance d (one value, or nullptr for none).
  template <typename T>
  void operator()(double /*t*/, const T* x, const T* u, const double* d, T* dx) const {
    for (int k = 0; k + 1 < order_; ++k)
      dx[k] = x[k + 1];
    T top = model_.drift_formula(x) + (d ? d[0] : 0.0);
    top += model_.gain_formula(x) * u[0];
    dx[order_ - 1] = top;
  }

 private:
  const Model& model_;
  int order_;
};

inline SisoCompanionDynamics<InvertedPendulum> differentiable_dynamics(
    const InvertedPendulum& pendulum) {
  return SisoCompanionDynamics<InvertedPendulum>(pendulum, pendulum.state_dimension());
}

/// design::simulate for a scalar T: the plant (a templated right-hand side, see
/// SisoCompanionDynamics) takes T_s / h RK4 steps of size h while the controller's output is held;
/// sample and stage times are step index * h; references, disturbances and measurement noise are
/// evaluated in double exactly as there. For T = double and a single-input plant the ISE and
/// control energy are those of design::simulate bit for bit (with several inputs the sum of
/// squares may be ordered differently from Eigen's squaredNorm); for a Jet their derivative parts
/// are the exact derivatives of the discrete run (pathwise: valid where no branch of the
/// controller, e.g. a saturation or a projection switching on, changes within a neighbourhood of
/// the parameters).
///
/// Dynamics requirements: state_dimension(), relative_degrees() (companion blocks; the outputs are
/// the first state of each), input_dimension(), and
/// `void operator()(double t, const T* x, const T* u, const double* d, T* dx) const`.
/// Controller requirements: `void step(const T* x, const T* r, T* u) noexcept` and
/// `std::uint32_t faults() const`. Plants with state delays are not supported. Throws
/// std::invalid_argument for a scenario whose sizes do not match the dynamics.
template <typename T, typename Dynamics, typename Controller>
DifferentiableMetrics<T> simulate_differentiable(const Dynamics& dynamics, Controller& controller,
                                                 const Scenario& scenario) {
  using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
  using std::abs;
  using std::isfinite;
  const int n = dynamics.state_dimension(), m = dynamics.input_dimension();
  const std::vector<int> degrees = dynamics.relative_degrees();
  if (scenario.initial_state.size() != n)
    throw std::invalid_argument("scenario.initial_state: needs the plant's state dimension");
  if (scenario.references.size() != degrees.size())
    throw std::invalid_argument("scenario.references: needs one reference per output");
  if (!scenario.measurement_noise.empty() &&
      scenario.measurement_noise.size() != static_cast<std::size_t>(n)) {
    throw std::invalid_argument("scenario.measurement_noise: needs one signal per state");
  }
  const long substeps = scenario.substeps();
  const long samples = scenario.samples();
  const double h = scenario.plant_step;

  std::vector<int> output_state;
  int reference_size = 0, offset = 0;
  for (int r : degrees) {
    output_state.push_back(offset);
    offset += r;
    reference_size += r + 1;
  }

  DifferentiableMetrics<T> metrics;
  Vector x = scenario.initial_state.template cast<T>();
  Vector measured = x;
  Vector reference(reference_size), u = Vector::Constant(m, T(0.0));
  Vector k1(n), k2(n), k3(n), k4(n), stage(n);
  const std::size_t channels = scenario.disturbances.size();
  std::vector<double> disturbance(channels, 0.0);
  auto rhs = [&](double t, const Vector& state, Vector& out) {
    for (std::size_t c = 0; c < channels; ++c)
      disturbance[c] = scenario.disturbances[c].value(t);
    dynamics(t, state.data(), u.data(), channels == 0 ? nullptr : disturbance.data(), out.data());
  };
  long grid_index = 0;

  for (long k = 0; k < samples; ++k) {
    const double t_sample = static_cast<double>(k * substeps) * h;
    int at = 0;
    for (std::size_t i = 0; i < degrees.size(); ++i) {
      for (int d = 0; d <= degrees[i]; ++d)
        reference[at++] = T(scenario.references[i].derivative(t_sample, d));
    }
    const T* seen = x.data();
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
    for (int j = 0; j < m; ++j) {
      if (abs(u[j]) > metrics.max_abs_u)
        metrics.max_abs_u = abs(u[j]);
    }

    for (long s = 0; s < substeps; ++s, ++grid_index) {
      const double t = static_cast<double>(grid_index) * h;
      T error_sum(0.0), energy(0.0);
      for (std::size_t i = 0; i < output_state.size(); ++i) {
        const T e = scenario.references[i].value(t) - x[output_state[i]];
        error_sum += e * e;
      }
      for (int j = 0; j < m; ++j)
        energy += u[j] * u[j];
      metrics.ise += error_sum * h;
      metrics.control_energy += energy * h;

      // The stages of rk4_step (rk4.hpp), written out for T.
      rhs(t, x, k1);
      stage = x + (0.5 * h) * k1;
      rhs(t + 0.5 * h, stage, k2);
      stage = x + (0.5 * h) * k2;
      rhs(t + 0.5 * h, stage, k3);
      stage = x + h * k3;
      rhs(t + h, stage, k4);
      x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);

      bool bad = false;
      for (int i = 0; i < n; ++i)
        bad = bad || !isfinite(x[i]) || abs(x[i]) > scenario.divergence_bound;
      if (bad) {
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
  return metrics;
}

}  // namespace afc::design
