// The Jet gradient of the simulated seed-000 cost equals central finite differences of the double
// cost (tuning::evaluate), on configurations where the pathwise derivative exists.
#include "afc/tuning/cost_gradient.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/sim/differentiable_simulation.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/runtime/schemes/gp_robust_fnn.hpp"

namespace afc::tuning {
namespace {

std::shared_ptr<const design::InvertedPendulum> pendulum(double pole_mass = 0.1) {
  return std::make_shared<design::InvertedPendulum>(
      design::InvertedPendulumParams{1.0, pole_mass, 0.5, 9.8});
}

// Seed 000 Example 2's pendulum, shortened to 1.5 s and made smooth: a wide boundary layer (the
// switching term stays on its linear part), radii far above the consequent norms (the projection
// and the outer clip never engage) and a b_hat floor below every estimate. The controller runs at
// T_s = 1 ms over 10 RK4 steps of 0.1 ms (zero-order hold), with a disturbance on the plant.
TuningProblem smooth_problem() {
  TuningProblem problem;
  problem.plant = pendulum();
  design::Scenario& s = problem.scenario;
  s.duration = 1.5;
  s.plant_step = 1e-4;
  s.initial_state = Eigen::Vector2d(0.1, 0.0);
  s.references = {{design::Signal::Shape::kSine, M_PI / 30, 1.0, 0.0, 0.0}};
  s.disturbances = {{design::Signal::Shape::kSine, 0.3, 10.0, 0.0, 0.0}};
  s.transient = 0.5;
  s.divergence_bound = 100.0;
  design::GpRobustFnnSpec& spec = problem.spec;
  spec.base.order = 2;
  spec.base.sample_time = 1e-3;
  spec.base.learning_rate = 5.0;
  spec.base.zeta = 1.5;
  spec.base.radii = Eigen::Vector4d::Constant(1e3);
  spec.base.switching_gain = 5.0;
  spec.base.boundary_layer = 20.0;
  spec.base.b_hat_floor = 0.05;
  spec.pole_rate = 2.0;
  spec.q = 10.0 * Eigen::Matrix2d::Identity();
  const double mx = M_PI / 6;
  spec.grids = {{-mx, mx, 5, 0.0}, {-mx, mx, 5, 0.0}, {-50, 50, 5, 0.0}};
  spec.seed = 2001;
  for (const std::string& name : tunable_names())
    problem.parameters.push_back({name, 0.0, 1e3, Scale::kLinear});
  problem.weights.ise = 1.0;
  problem.weights.effort = 1e-3;
  return problem;
}

std::vector<double> start_values(const TuningProblem& problem) {
  std::vector<double> v;
  for (const auto& p : problem.parameters)
    v.push_back(tunable_value(problem.spec, p.name));
  return v;
}

// What the smooth configuration relies on, measured on the double run: the largest
// |e_delta| / phi, the largest ||theta_k|| / m_k and the number of samples with b_hat at its floor.
struct Regime {
  double max_ratio = 0.0;
  double max_norm_fraction = 0.0;
  long floor_samples = 0;
  long samples = 0;
};

class WatchedController {
 public:
  explicit WatchedController(const runtime::GpRobustFnnParams& p) : c_(p), p_(p) {}
  void step(const double* x, const double* r, double* u) noexcept {
    c_.step(x, r, u);
    regime.max_ratio =
        std::max(regime.max_ratio, std::abs(c_.switching_variable()) / p_.boundary_layer);
    for (Eigen::Index k = 0; k < c_.parameter_block_count(); ++k)
      regime.max_norm_fraction =
          std::max(regime.max_norm_fraction, c_.consequent_norm(k) / p_.radii[k]);
    regime.floor_samples += (c_.faults() & runtime::kFaultGainFloorActive) ? 1 : 0;
    ++regime.samples;
  }
  std::uint32_t faults() const { return c_.faults(); }
  Regime regime;

 private:
  runtime::GpRobustFnnController<double> c_;
  runtime::GpRobustFnnParams p_;
};

Regime regime_of(const TuningProblem& problem, const std::vector<double>& values) {
  const Evaluation e = evaluate(problem, values);
  EXPECT_TRUE(e.valid) << e.failure;
  WatchedController watched(e.design.params);
  design::Scenario s = problem.scenario;
  s.sample_time = e.design.params.sample_time;
  design::simulate(*problem.plant, watched, s);
  return watched.regime;
}

// Fourth-order central differences of the double cost,
//   c' ~ (8 (c(v + h) - c(v - h)) - (c(v + 2h) - c(v - 2h))) / (12 h),  h = 1e-3 |v|.
// Why this step: the truncation error is h^4 |c^(5)| / 30, ~1e-12 relative for a cost that varies
// on the scale of the parameter itself; the double cost carries rounding noise of ~1e-14 relative
// (15 000 RK4 steps and 1 500 controller steps, each perturbed value rounds differently), which
// the difference amplifies by ~|c| / (h |c'|), i.e. to ~1e-10 .. 1e-8 for these derivatives. A
// second-order difference would need h ~ 1e-5 |v| for the same truncation error and amplify the
// noise a hundred times more, which is close to the 1e-6 tolerance where |c'| v << c. The
// smooth regime holds with wide margins (checked below), so +-2h stays inside it.
std::vector<double> central_differences(const TuningProblem& problem,
                                        const std::vector<double>& values) {
  std::vector<double> d(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double h = 1e-3 * std::abs(values[i]);
    auto at = [&](double offset) {
      std::vector<double> v = values;
      v[i] += offset;
      return evaluate(problem, v).cost;
    };
    d[i] = (8.0 * (at(h) - at(-h)) - (at(2.0 * h) - at(-2.0 * h))) / (12.0 * h);
  }
  return d;
}

// |ad - fd| <= 1e-6 |fd| for every parameter whose derivative is not structurally zero; a zero
// derivative (a branch that never engages) must be exactly zero in both.
void expect_gradient_matches(const TuningProblem& problem, const std::vector<double>& values,
                             const std::vector<std::string>& structurally_zero) {
  const CostGradient g = simulated_cost_gradient(problem, values);
  ASSERT_TRUE(g.smooth) << g.reason;
  const Evaluation e = evaluate(problem, values);
  EXPECT_EQ(g.cost, e.cost);  // bit for bit: it is evaluate's cost
  EXPECT_NEAR(g.differentiated_cost, e.cost, 1e-12 * e.cost);
  std::printf("cost %.17g, Jet value part %.17g (relative difference %.2e)\n", e.cost,
              g.differentiated_cost, std::abs(g.differentiated_cost - e.cost) / e.cost);
  const std::vector<double> fd = central_differences(problem, values);
  ASSERT_EQ(g.gradient.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string& name = problem.parameters[i].name;
    const bool zero = std::find(structurally_zero.begin(), structurally_zero.end(), name) !=
                      structurally_zero.end();
    const double relative = std::abs(g.gradient[i] - fd[i]) / std::abs(fd[i]);
    std::printf("  %-15s value %-8g AD % .12e  FD % .12e  relative error %.2e\n", name.c_str(),
                values[i], g.gradient[i], fd[i], zero ? 0.0 : relative);
    if (zero) {
      EXPECT_EQ(g.gradient[i], 0.0) << name;
      EXPECT_EQ(fd[i], 0.0) << name;
    } else {
      // A derivative that matters: at least 1e-6 of cost / value.
      EXPECT_GT(std::abs(fd[i]) * std::abs(values[i]), 1e-6 * e.cost) << name;
      EXPECT_LE(relative, 1e-6) << name;
    }
  }
}

TEST(CostGradient, MatchesCentralDifferencesForEveryTunable) {
  const TuningProblem problem = smooth_problem();
  const std::vector<double> values = start_values(problem);
  const Regime r = regime_of(problem, values);
  ASSERT_LT(r.max_ratio, 0.5);          // sat never reaches its corners
  ASSERT_LT(r.max_norm_fraction, 0.5);  // ||theta_k|| < m_k: projection and clip stay off
  ASSERT_EQ(r.floor_samples, 0);        // b_hat > b_min throughout
  // Neither zeta nor b_min enters the arithmetic of this run (their branches stay off), so the
  // cost does not depend on them at all: both derivatives are exactly zero.
  expect_gradient_matches(problem, values, {"zeta", "b_hat_floor"});
}

// The b_hat floor active at every sample (b_min above every estimate): then b_hat = b_min divides
// the control law and the cost depends smoothly on b_min. The weaker loop has larger errors, so
// the boundary layer is widened to keep the switching term linear.
TEST(CostGradient, MatchesCentralDifferencesWithTheGainFloorAlwaysActive) {
  TuningProblem problem = smooth_problem();
  problem.spec.base.b_hat_floor = 4.0;
  problem.spec.base.boundary_layer = 80.0;
  const std::vector<double> values = start_values(problem);
  const Regime r = regime_of(problem, values);
  ASSERT_EQ(r.floor_samples, r.samples);
  ASSERT_LT(r.max_ratio, 0.5);
  ASSERT_LT(r.max_norm_fraction, 0.5);
  expect_gradient_matches(problem, values, {"zeta"});
}

// The mean over the nominal case and a variation (heavier pole, other initial state).
TEST(CostGradient, MatchesCentralDifferencesOfTheMeanOverCases) {
  TuningProblem problem = smooth_problem();
  TuningCase heavy{"heavy_pole", pendulum(0.15), problem.scenario};
  heavy.scenario.initial_state = Eigen::Vector2d(-0.05, 0.1);
  problem.variations.push_back(heavy);
  problem.parameters = {{"pole_rate", 0.1, 10.0, Scale::kLinear},
                        {"learning_rate", 0.1, 100.0, Scale::kLog},
                        {"lyapunov_q11", 1.0, 100.0, Scale::kLinear}};
  const std::vector<double> values = start_values(problem);
  expect_gradient_matches(problem, values, {});
}

// For double, the differentiable simulation is design::simulate: same step, sample and time
// conventions, same plant arithmetic, so the integrals agree bit for bit.
TEST(DifferentiableSimulation, DoubleRunEqualsTheSimulator) {
  const TuningProblem problem = smooth_problem();
  const Evaluation e = evaluate(problem, start_values(problem));
  ASSERT_TRUE(e.valid);
  design::Scenario s = problem.scenario;
  s.sample_time = e.design.params.sample_time;
  runtime::GpRobustFnnController<double> a(e.design.params), b(e.design.params);
  const design::SimulationResult reference = design::simulate(*problem.plant, a, s);
  const auto plant = pendulum();
  const design::DifferentiableMetrics<double> m =
      design::simulate_differentiable<double>(design::differentiable_dynamics(*plant), b, s);
  EXPECT_EQ(m.ise, reference.metrics.ise);
  EXPECT_EQ(m.control_energy, reference.metrics.control_energy);
  EXPECT_EQ(m.max_abs_u, reference.metrics.max_abs_u);
  EXPECT_EQ(m.simulated_time, reference.metrics.simulated_time);
  EXPECT_FALSE(m.diverged);
}

TEST(CostGradient, OneGradientCostsAFewEvaluations) {
  const TuningProblem problem = smooth_problem();
  const std::vector<double> values = start_values(problem);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const Evaluation e = evaluate(problem, values);
  const auto t1 = Clock::now();
  const CostGradient g = simulated_cost_gradient(problem, values);
  const auto t2 = Clock::now();
  const double eval_s = std::chrono::duration<double>(t1 - t0).count();
  const double grad_s = std::chrono::duration<double>(t2 - t1).count();
  std::printf("one evaluate %.3f s, one gradient (7 lanes, includes an evaluate) %.3f s: %.1fx\n",
              eval_s, grad_s, grad_s / eval_s);
  EXPECT_TRUE(e.valid);
  EXPECT_TRUE(g.smooth);  // wall-clock time is reported, not asserted
}

TEST(CostGradient, PenalisedCandidateHasNoGradient) {
  TuningProblem problem = smooth_problem();
  problem.weights.max_abs_u = 1e-3;  // every run breaks it
  const std::vector<double> values = start_values(problem);
  const CostGradient g = simulated_cost_gradient(problem, values);
  EXPECT_FALSE(g.smooth);
  EXPECT_TRUE(g.gradient.empty());
  EXPECT_NE(g.reason.find("max |u|"), std::string::npos) << g.reason;
  EXPECT_EQ(g.cost, evaluate(problem, values).cost);
}

class SquarePlant final : public design::SisoCompanionPlant {
 public:
  SquarePlant() : SisoCompanionPlant(2) {}
  double f(const double* x) const override { return -x[0] * x[0]; }
  double g(const double*) const override { return 1.0; }
};

void expect_invalid(const TuningProblem& problem, const std::vector<double>& values,
                    const std::string& field) {
  try {
    simulated_cost_gradient(problem, values);
    ADD_FAILURE() << "expected std::invalid_argument on " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind(field + ":", 0), 0u) << e.what();
  }
}

TEST(CostGradient, UnsupportedConfigurationsAreRefused) {
  const TuningProblem base = smooth_problem();
  const std::vector<double> values = start_values(base);

  TuningProblem other_plant = base;
  other_plant.plant = std::make_shared<SquarePlant>();
  expect_invalid(other_plant, values, "plant");

  TuningProblem worst = base;
  worst.variations.push_back({"copy", pendulum(), base.scenario});
  worst.aggregation = Aggregation::kWorst;
  expect_invalid(worst, values, "tuning.scenarios.aggregation");

  TuningProblem unknown = base;
  unknown.parameters.back().name = "radius";
  expect_invalid(unknown, values, "tuning.parameters.radius");

  TuningProblem twice = base;
  twice.parameters.back().name = "zeta";
  expect_invalid(twice, values, "tuning.parameters.zeta");

  expect_invalid(base, {1.0}, "values");
}

}  // namespace
}  // namespace afc::tuning
