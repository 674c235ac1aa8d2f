#include "afc/tuning/cost_gradient.hpp"

#include <ceres/jet.h>

#include <cmath>
#include <stdexcept>

#include "afc/design/lyapunov.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/sim/differentiable_simulation.hpp"
#include "afc/runtime/math/companion.hpp"
#include "afc/runtime/schemes/gp_robust_fnn.hpp"

namespace afc::tuning {
namespace {

// One derivative lane per tunable: a fixed-size Jet wide enough for all of them (unused lanes
// stay zero), so one instantiation of the controller and the simulation serves every problem.
constexpr int kLanes = 7;
using Jet = ceres::Jet<double, kLanes>;

const design::InvertedPendulum& differentiable_plant(const design::Plant* plant,
                                                     const std::string& field) {
  const auto* pendulum = dynamic_cast<const design::InvertedPendulum*>(plant);
  if (pendulum == nullptr) {
    throw std::invalid_argument(field +
                                ": the cost gradient needs a plant with templated dynamics "
                                "(design::InvertedPendulum)");
  }
  return *pendulum;
}

void check_supported(const TuningProblem& problem, const std::vector<double>& values) {
  if (!problem.plant)
    throw std::invalid_argument("plant: missing");
  differentiable_plant(problem.plant.get(), "plant");
  for (const TuningCase& c : problem.variations)
    differentiable_plant(c.plant.get(), "tuning.scenarios." + c.name + ".plant");
  if (!problem.variations.empty() && problem.aggregation != Aggregation::kMean) {
    throw std::invalid_argument(
        "tuning.scenarios.aggregation: the cost gradient supports only the mean over cases");
  }
  if (values.size() != problem.parameters.size()) {
    throw std::invalid_argument("values: expected one value per tuning parameter (" +
                                std::to_string(problem.parameters.size()) + ")");
  }
  static_assert(kLanes >= 7, "one derivative lane per tunable");
  if (problem.parameters.size() > static_cast<std::size_t>(kLanes))
    throw std::invalid_argument("tuning.parameters: at most " + std::to_string(kLanes));
  const std::vector<std::string>& known = tunable_names();
  for (std::size_t i = 0; i < problem.parameters.size(); ++i) {
    const std::string& name = problem.parameters[i].name;
    bool found = false;
    for (const std::string& k : known)
      found = found || k == name;
    if (!found) {
      throw std::invalid_argument("tuning.parameters." + name +
                                  ": not a differentiable tunable of the seed-000 scheme");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (problem.parameters[j].name == name)
        throw std::invalid_argument("tuning.parameters." + name + ": listed twice");
    }
  }
}

// dP for Lambda^T P + P Lambda = -Q perturbed by (dLambda, dQ): differentiating gives
// Lambda^T dP + dP Lambda = -(dLambda^T P + P dLambda + dQ), a Lyapunov equation with the same
// Lambda, solved by the same solver as P.
Eigen::MatrixXd lyapunov_derivative(const Eigen::MatrixXd& lambda, const Eigen::MatrixXd& p,
                                    const Eigen::MatrixXd& d_lambda, const Eigen::MatrixXd& d_q) {
  Eigen::MatrixXd rhs = d_lambda.transpose() * p + p * d_lambda + d_q;
  rhs = 0.5 * (rhs + rhs.transpose()).eval();  // symmetric in exact arithmetic; make it exactly so
  const design::LyapunovResult result = design::solve_continuous_lyapunov(lambda, rhs);
  if (!result.ok())
    throw std::runtime_error("lyapunov_q: the derivative of P could not be solved: " +
                             result.reason);
  return result.x;
}

// d kappa / d rate for the n-fold pole at -rate: kappa_j (coefficient of s^j in (s + rate)^n) is
// C(n, j) rate^(n - j), so its derivative is C(n, j) (n - j) rate^(n - j - 1).
Eigen::VectorXd repeated_pole_gain_derivative(int n, double rate) {
  Eigen::VectorXd d(n);
  double binomial = 1.0;  // C(n, j)
  for (int j = 0; j < n; ++j) {
    d[j] = binomial * (n - j) * std::pow(rate, n - j - 1);
    binomial = binomial * (n - j) / (j + 1);
  }
  return d;
}

bool is_repeated_pole_gain(const Eigen::VectorXd& kappa, double rate) {
  const int n = static_cast<int>(kappa.size());
  double binomial = 1.0;
  for (int j = 0; j < n; ++j) {
    const double expected = binomial * std::pow(rate, n - j);
    if (!(std::abs(kappa[j] - expected) <= 1e-10 * std::abs(expected)))
      return false;
    binomial = binomial * (n - j) / (j + 1);
  }
  return true;
}

// The designed double parameters with each tunable's derivative seeded in its lane.
runtime::GpRobustFnnParamsT<Jet> seeded_parameters(const TuningProblem& problem,
                                                   const std::vector<double>& values,
                                                   const runtime::GpRobustFnnParams& designed) {
  design::GpRobustFnnSpec spec = problem.spec;
  for (std::size_t i = 0; i < problem.parameters.size(); ++i)
    set_tunable(spec, problem.parameters[i].name, values[i]);
  runtime::GpRobustFnnParamsT<Jet> seeded = designed.cast<Jet>();
  const Eigen::Index n = designed.order;
  const Eigen::MatrixXd lambda = runtime::companion_matrix(designed.kappa);
  for (std::size_t i = 0; i < problem.parameters.size(); ++i) {
    const std::string& name = problem.parameters[i].name;
    const int lane = static_cast<int>(i);
    Eigen::MatrixXd d_p;
    if (name == "pole_rate") {
      // Only the repeated-pole design (kappa_j = C(n, j) rate^(n - j)) is differentiated; other
      // gain designs (an LMI) are recognised by their kappa.
      if (!is_repeated_pole_gain(designed.kappa, spec.pole_rate)) {
        throw std::invalid_argument(
            "tuning.parameters.pole_rate: differentiable only with the repeated-pole gain design");
      }
      const Eigen::VectorXd d_kappa = repeated_pole_gain_derivative(designed.order, spec.pole_rate);
      Eigen::MatrixXd d_lambda = Eigen::MatrixXd::Zero(n, n);
      d_lambda.row(n - 1) = -d_kappa.transpose();
      d_p = lyapunov_derivative(lambda, designed.lyapunov_p, d_lambda, Eigen::MatrixXd::Zero(n, n));
      for (Eigen::Index j = 0; j < n; ++j)
        seeded.kappa[j].v[lane] = d_kappa[j];
    } else if (name == "lyapunov_q11") {
      Eigen::MatrixXd d_q = Eigen::MatrixXd::Zero(n, n);
      d_q(0, 0) = 1.0;
      d_p = lyapunov_derivative(lambda, designed.lyapunov_p, Eigen::MatrixXd::Zero(n, n), d_q);
      seeded.lyapunov_q(0, 0).v[lane] = 1.0;
    } else if (name == "switching_gain") {
      seeded.switching_gain.v[lane] = 1.0;
    } else if (name == "learning_rate") {
      seeded.learning_rate.v[lane] = 1.0;
    } else if (name == "boundary_layer") {
      seeded.boundary_layer.v[lane] = 1.0;
    } else if (name == "zeta") {
      seeded.zeta.v[lane] = 1.0;
    } else if (name == "b_hat_floor") {
      seeded.b_hat_floor.v[lane] = 1.0;
    }
    if (d_p.size() > 0) {
      for (Eigen::Index c = 0; c < n; ++c) {
        for (Eigen::Index r = 0; r < n; ++r)
          seeded.lyapunov_p(r, c).v[lane] = d_p(r, c);
      }
    }
  }
  return seeded;
}

// price() on the smooth branch (a finished run within its constraints), with the reason when the
// run is priced by a penalty instead.
bool smooth_price(const design::DifferentiableMetrics<Jet>& metrics,
                  const design::Scenario& scenario, const CostWeights& weights, Jet& cost,
                  std::string& reason) {
  if (metrics.diverged) {
    reason = "the run diverged";
    return false;
  }
  if (metrics.fault_samples > 0) {
    reason = "the controller held its output (a non-finite value)";
    return false;
  }
  if (metrics.max_abs_u.a > weights.max_abs_u) {
    reason = "max |u| exceeds its limit";
    return false;
  }
  const double samples =
      std::max(1.0, std::floor(metrics.simulated_time / scenario.sample_time + 1e-9));
  if (static_cast<double>(metrics.gain_floor_samples) / samples > weights.max_gain_floor_fraction) {
    reason = "the b_hat floor is active too often";
    return false;
  }
  cost = weights.ise * metrics.ise + weights.effort * metrics.control_energy / scenario.duration;
  return true;
}

}  // namespace

CostGradient simulated_cost_gradient(const TuningProblem& problem,
                                     const std::vector<double>& values) {
  check_supported(problem, values);
  CostGradient out;
  const Evaluation evaluation = evaluate(problem, values);
  out.cost = evaluation.cost;
  if (!evaluation.valid) {
    out.reason = "the candidate could not be designed: " + evaluation.failure;
    return out;
  }
  const double margin = evaluation.design.certificate.p_min_eigenvalue,
               wanted = problem.weights.min_p_eigenvalue;
  if (wanted > 0.0 && margin < wanted) {
    out.reason = "lambda_min(P) is below weights.min_p_eigenvalue";
    return out;
  }

  const runtime::GpRobustFnnParamsT<Jet> seeded =
      seeded_parameters(problem, values, evaluation.design.params);
  const std::size_t cases = 1 + problem.variations.size();
  Jet sum(0.0);
  for (std::size_t k = 0; k < cases; ++k) {
    const design::Plant* plant =
        k == 0 ? problem.plant.get() : problem.variations[k - 1].plant.get();
    design::Scenario scenario = k == 0 ? problem.scenario : problem.variations[k - 1].scenario;
    scenario.sample_time = seeded.sample_time;
    runtime::GpRobustFnnController<Jet> controller(seeded);
    const auto dynamics = design::differentiable_dynamics(differentiable_plant(plant, "plant"));
    const design::DifferentiableMetrics<Jet> metrics =
        design::simulate_differentiable<Jet>(dynamics, controller, scenario);
    Jet cost;
    if (!smooth_price(metrics, scenario, problem.weights, cost, out.reason)) {
      if (k > 0)
        out.reason = "tuning.scenarios." + problem.variations[k - 1].name + ": " + out.reason;
      return out;
    }
    sum += cost;
  }
  // aggregate_costs' mean, in the same order.
  const Jet mean = sum / static_cast<double>(cases);
  out.differentiated_cost = mean.a;
  out.smooth = true;
  out.gradient.resize(problem.parameters.size());
  for (std::size_t i = 0; i < problem.parameters.size(); ++i)
    out.gradient[i] = mean.v[static_cast<int>(i)];
  return out;
}

}  // namespace afc::tuning
