#include "afc/tuning/warm_start.hpp"

#include <stdexcept>
#include <string>

#include "afc/design/sim/simulator.hpp"
#include "afc/runtime/schemes/gp_robust_fnn.hpp"

namespace afc::tuning {
namespace {

// Scales `block` onto the ball of radius `radius` when it lies outside; true when it did.
bool scale_into_ball(Eigen::Ref<Eigen::VectorXd> block, double radius) {
  const double norm = block.norm();
  if (norm <= radius)
    return false;
  block *= radius / norm;
  return true;
}

}  // namespace

ConsequentWarmStart identify_consequent_warm_start(const TuningProblem& problem, double ridge,
                                                   int log_every) {
  const auto* plant = dynamic_cast<const design::SisoCompanionPlant*>(problem.plant.get());
  if (plant == nullptr)
    throw std::invalid_argument(
        "tuning.warm_start: identification needs a SISO companion-form plant");
  if (problem.spec.base.nominal_point != runtime::NominalPoint::kAffine) {
    throw std::invalid_argument(
        "tuning.warm_start: identification needs the affine nominal point (u_0 = 0)");
  }
  if (log_every < 1)
    throw std::invalid_argument("tuning.warm_start: log_every must be >= 1");
  const design::GpRobustFnnDesign d = design::design_gp_robust_fnn(problem.spec);
  design::Scenario scenario = problem.scenario;
  scenario.sample_time = d.params.sample_time;
  runtime::GpRobustFnnController<double> controller(d.params);
  design::SimulationOptions options;
  options.record_trace = true;
  options.trace_every = log_every;
  const design::SimulationResult run = design::simulate(*plant, controller, scenario, options);
  if (run.metrics.diverged)
    throw std::invalid_argument("tuning.warm_start: the configured controller's run diverges");

  const int n = d.params.order;
  const auto rows = static_cast<Eigen::Index>(run.trace.rows.size());
  Eigen::MatrixXd premises(rows, n + 1);  // the controller's premise (x, u_0 = 0)
  ConsequentWarmStart w;
  w.ridge = ridge;
  w.f_targets.resize(rows);
  w.g_targets.resize(rows);
  std::vector<double> x(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < rows; ++k) {
    const std::vector<double>& row = run.trace.rows[static_cast<std::size_t>(k)];
    for (int i = 0; i < n; ++i) {
      x[static_cast<std::size_t>(i)] = row[static_cast<std::size_t>(1 + i)];  // column x_{i+1}
      premises(k, i) = x[static_cast<std::size_t>(i)];
    }
    premises(k, n) = 0.0;
    w.f_targets[k] = plant->f(x.data());
    w.g_targets[k] = plant->g(x.data());
  }
  IdentificationOptions fit;
  fit.ridge = ridge;
  w.firing = grid_firing_strengths(d.params.partitions, d.params.membership_form, premises,
                                   fit.firing_threshold);
  const Eigen::MatrixXd no_inputs(rows, 0);  // zero-order consequents: theta_k per rule
  w.f_fit = identify_consequents(w.firing, no_inputs, w.f_targets, fit);
  w.g_fit = identify_consequents(w.firing, no_inputs, w.g_targets, fit);

  w.consequents = d.params.initial_consequents;
  w.consequents.col(0) = w.f_fit.consequents.col(0);
  w.consequents.col(n + 1) = w.g_fit.consequents.col(0);
  w.f_scaled = scale_into_ball(w.consequents.col(0), d.params.radii[0]);
  w.g_scaled = scale_into_ball(w.consequents.col(n + 1), d.params.radii[n + 1]);
  return w;
}

}  // namespace afc::tuning
