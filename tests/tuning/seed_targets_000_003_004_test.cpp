// The tuning targets of seeds 000, 003 and 004 (examples/src/targets): the paper's values give the
// reproduction's own run of the paper's scenario (simulated here from the parameter sets), seed
// 000's generic target prices exactly what the existing seed-000 tuner (tuning::evaluate) prices
// and freezes the design layer's controller. The properties every target shares are checked for
// all of them in every_tuning_target_test.cpp.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/design/gp_robust_fnn_design.hpp"
#include "afc/design/plants/gyroscope.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/plants/robots.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "afc/examples/tuning_targets.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/tuning/gp_robust_fnn_tuning.hpp"
#include "afc/tuning/target.hpp"

namespace {

using afc::examples::find_tuning_example;

std::unique_ptr<afc::tuning::TuningTarget> make_seed_target(const std::string& name) {
  return find_tuning_example(name).make_target();
}

// ---------------------------------------------------------------------------------------------
// Seed 000: examples/seed000_pendulum/tune.yaml, written out in C++ (the CLI's config parser
// builds the same problem from the YAML).

afc::design::GpRobustFnnSpec seed000_spec() {
  afc::design::GpRobustFnnSpec spec;
  spec.base.order = 2;
  spec.base.sample_time = 1e-4;
  spec.base.learning_rate = 10.0;
  spec.base.zeta = 2.0;
  spec.base.radii = Eigen::Vector4d(30, 30, 30, 15);
  spec.base.switching_gain = 20.0;
  spec.base.boundary_layer = 0.0;
  spec.base.b_hat_floor = 0.05;
  spec.pole_rate = 1.0;
  spec.q = 10.0 * Eigen::Matrix2d::Identity();
  const double mx = M_PI / 6;
  spec.grids = {{-mx, mx, 5, 0.0}, {-mx, mx, 5, 0.0}, {-50, 50, 5, 0.0}};
  spec.seed = 2001;
  return spec;
}

afc::design::Scenario seed000_scenario() {
  afc::design::Scenario s;
  s.duration = 10.0;
  s.plant_step = 1e-4;
  s.sample_time = 1e-4;
  s.initial_state = Eigen::Vector2d(M_PI / 30, 0.0);
  s.references = {{afc::design::Signal::Shape::kSine, M_PI / 30, 1.0, 0.0, 0.0}};
  s.disturbances = {{afc::design::Signal::Shape::kSine, 0.3, 10.0, 0.0, 0.0}};
  s.transient = 2.0;
  s.divergence_bound = 100.0;
  return s;
}

std::shared_ptr<const afc::design::Plant> seed000_pendulum(double mass_scale, double length_scale) {
  return std::make_shared<afc::design::InvertedPendulum>(afc::design::InvertedPendulumParams{
      1.0 * mass_scale, 0.1 * mass_scale, 0.5 * length_scale, 9.8});
}

// tune.yaml's problem plus the target's scenario set (its case names say what each case is).
afc::tuning::TuningProblem seed000_problem() {
  afc::tuning::TuningProblem p;
  p.plant = seed000_pendulum(1.0, 1.0);
  p.scenario = seed000_scenario();
  p.spec = seed000_spec();
  p.parameters = {{"pole_rate", 0.5, 10.0, afc::tuning::Scale::kLog},
                  {"switching_gain", 0.5, 40.0, afc::tuning::Scale::kLog},
                  {"learning_rate", 1.0, 200.0, afc::tuning::Scale::kLog},
                  {"boundary_layer", 0.0, 0.5, afc::tuning::Scale::kLinear},
                  {"lyapunov_q11", 1.0, 1000.0, afc::tuning::Scale::kLog}};
  p.weights.ise = 1.0e4;
  p.weights.effort = 1.0e-3;
  p.weights.max_gain_floor_fraction = 0.01;
  p.variations.push_back({"masses x0.8", seed000_pendulum(0.8, 1.0), seed000_scenario()});
  p.variations.push_back({"masses x1.2", seed000_pendulum(1.2, 1.0), seed000_scenario()});
  p.variations.push_back({"length x1.2", seed000_pendulum(1.0, 1.2), seed000_scenario()});
  afc::design::Scenario start = seed000_scenario();
  start.initial_state = Eigen::Vector2d(-M_PI / 30, 0.0);
  p.variations.push_back({"other start", seed000_pendulum(1.0, 1.0), start});
  afc::design::Scenario noisy = seed000_scenario();
  afc::design::Signal uniform;
  uniform.shape = afc::design::Signal::Shape::kUniform;
  uniform.amplitude = 0.3;
  uniform.seed = 1;
  uniform.hold = 0.01;
  noisy.disturbances = {uniform};
  p.variations.push_back({"uniform disturbance", seed000_pendulum(1.0, 1.0), noisy});
  return p;
}

afc::tuning::TargetTuning settings_like(const afc::tuning::TuningProblem& p, int threads) {
  afc::tuning::TargetTuning t;
  t.weights = p.weights;
  t.aggregation = p.aggregation;
  t.threads = threads;
  return t;
}

TEST(SeedTargets000, PaperValuesReproduceTheRobustnessReproductionsRobustRun) {
  // seed000.cpp, robustness(): the same spec and scenario with y_f = 20.
  const afc::design::GpRobustFnnDesign d = afc::design::design_gp_robust_fnn(seed000_spec());
  afc::runtime::GpRobustFnnController<double> controller(d.params);
  const afc::design::InvertedPendulum plant({1.0, 0.1, 0.5, 9.8});
  const afc::design::SimulationResult reference =
      afc::design::simulate(plant, controller, seed000_scenario());

  const auto target = make_seed_target("seed000_pendulum");
  EXPECT_EQ(target->scheme(), "gp_robust_fnn");
  const afc::tuning::CaseRun run = target->run_case(target->initial_values(), 0, false);
  EXPECT_EQ(run.duration, 10.0);
  EXPECT_EQ(run.sample_time, 1e-4);
  EXPECT_FALSE(run.metrics.diverged);
  EXPECT_EQ(run.metrics.ise, reference.metrics.ise);
  EXPECT_EQ(run.metrics.max_abs_u, reference.metrics.max_abs_u);
  EXPECT_EQ(run.metrics.control_energy, reference.metrics.control_energy);
  EXPECT_EQ(run.metrics.max_error_after_transient, reference.metrics.max_error_after_transient);
  EXPECT_EQ(run.metrics.gain_floor_samples, reference.metrics.gain_floor_samples);
}

TEST(SeedTargets000, GenericCostEqualsTheSeed000TunersCost) {
  const afc::tuning::TuningProblem problem = seed000_problem();
  const auto target = make_seed_target("seed000_pendulum");
  ASSERT_EQ(target->case_names().size(), 1 + problem.variations.size());
  const auto parameters = target->parameters();
  ASSERT_EQ(parameters.size(), problem.parameters.size());
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    EXPECT_EQ(parameters[i].name, problem.parameters[i].name);
    EXPECT_EQ(parameters[i].lower, problem.parameters[i].lower);
    EXPECT_EQ(parameters[i].upper, problem.parameters[i].upper);
    EXPECT_EQ(parameters[i].scale, problem.parameters[i].scale);
  }
  // The paper's values (b_hat at its floor: a constraint violation under tune.yaml's cost) and a
  // feasible point away from them.
  const std::vector<std::vector<double>> points = {target->initial_values(),
                                                   {2.0, 3.0, 30.0, 0.05, 100.0}};
  for (const auto& values : points) {
    const afc::tuning::Evaluation expected = afc::tuning::evaluate(problem, values);
    ASSERT_TRUE(expected.valid);
    const afc::tuning::TargetEvaluation got =
        afc::tuning::evaluate_target(*target, settings_like(problem, 2), values, false);
    ASSERT_TRUE(got.valid) << got.failure;
    EXPECT_EQ(got.cost, expected.cost);
    ASSERT_EQ(got.case_costs.size(), expected.case_costs.size());
    for (std::size_t k = 0; k < got.case_costs.size(); ++k)
      EXPECT_EQ(got.case_costs[k], expected.case_costs[k]) << "case " << k;
    EXPECT_EQ(got.runs[0].metrics.ise, expected.metrics.ise);
    // Case 0 alone is the problem without its variations.
    afc::tuning::TuningProblem nominal = problem;
    nominal.variations.clear();
    EXPECT_EQ(afc::tuning::evaluate_target(*target, settings_like(problem, 1), values, true).cost,
              afc::tuning::evaluate(nominal, values).cost);
  }
  // The paper's values break tune.yaml's b_hat-floor constraint; the example's default cost drops
  // it (the paper's cost is then ISE and effort, a price rather than a penalty).
  const afc::tuning::Evaluation paper = afc::tuning::evaluate(problem, target->initial_values());
  EXPECT_GT(paper.nominal_cost, 0.5 * problem.weights.divergence_penalty);
  afc::tuning::TargetTuning defaults = find_tuning_example("seed000_pendulum").default_settings();
  EXPECT_EQ(defaults.weights.ise, problem.weights.ise);
  EXPECT_EQ(defaults.weights.effort, problem.weights.effort);
  const double expected_price = problem.weights.ise * paper.metrics.ise +
                                problem.weights.effort * paper.metrics.control_energy / 10.0;
  defaults.threads = 1;
  EXPECT_EQ(afc::tuning::evaluate_target(*target, defaults, target->initial_values(), true).cost,
            expected_price);
}

TEST(SeedTargets000, FreezeHoldsTheDesignLayersControllerAndCertificate) {
  const afc::tuning::TuningProblem problem = seed000_problem();
  const auto target = make_seed_target("seed000_pendulum");
  const std::vector<double> values = {2.0, 3.0, 30.0, 0.05, 100.0};
  const afc::tuning::Evaluation e = afc::tuning::evaluate(problem, values);
  ASSERT_TRUE(e.valid);
  const afc::io::FrozenFile frozen = target->freeze(values);
  afc::io::FrozenFile expected;
  expected.scheme = "gp_robust_fnn";
  expected.controller = e.design.params;
  expected.certificate = e.design.certificate;
  expected.provenance = frozen.provenance;
  EXPECT_EQ(afc::io::serialise(frozen), afc::io::serialise(expected));
  // The error dynamics of the tuned pole rate: a double pole at -2, kappa = (4, 4).
  const auto& p = afc::io::parameters<afc::runtime::GpRobustFnnParams>(frozen);
  EXPECT_DOUBLE_EQ(p.kappa[0], 4.0);
  EXPECT_DOUBLE_EQ(p.kappa[1], 4.0);
  EXPECT_EQ(p.lyapunov_q(0, 0), 100.0);
}

// ---------------------------------------------------------------------------------------------
// Seed 003: the reproduction's "rho = 0.1, with FN (55)" run.

double psi_model(double t) {  // 125 / (s + 5)^3 step response (specs 7.5)
  return 1.0 - std::exp(-5 * t) * (1 + 5 * t + 12.5 * t * t);
}

TEST(SeedTargets003, PaperValuesReproduceTheRho01WithFnRun) {
  const double ts = 1e-3;
  afc::runtime::HInfinityTrackingParams p = afc::examples::seed003_params(0.1, ts);
  p.fuzzy_neural = afc::examples::seed003_fuzzy_neural(afc::runtime::FuzzyNeuralLaw::kComposite);
  afc::runtime::HInfinityTrackingController controller(p);
  const afc::design::GyroscopeSurrogate plant({});
  afc::design::Scenario s;
  s.duration = 5.0;
  s.plant_step = 1e-4;
  s.sample_time = ts;
  s.initial_state = Eigen::Vector3d::Zero();
  s.references = {afc::design::Signal{afc::design::Signal::Shape::kConstant, 0.0, 1.0, 0.0, 125.0}};
  s.disturbances = {afc::design::Signal{afc::design::Signal::Shape::kSine, 2.0, 1.0, 0.0, 0.0}};
  afc::design::SimulationOptions o;
  o.record_trace = true;
  o.trace_every = 1;
  const afc::design::SimulationResult reference = afc::design::simulate(plant, controller, s, o);
  // The reproduction's measure: psi (x3) against the closed-form psi_m, max on [3, 5] s.
  double ise = 0.0, steady = 0.0;
  for (const auto& row : reference.trace.rows) {
    const double e = row[3] - psi_model(row[0]);
    ise += e * e * ts;
    if (row[0] >= 3.0)
      steady = std::max(steady, std::abs(e));
  }

  const auto target = make_seed_target("seed003_gyroscope");
  EXPECT_EQ(target->scheme(), "hinf_tracking");
  const afc::tuning::CaseRun run = target->run_case(target->initial_values(), 0, false);
  EXPECT_EQ(run.duration, 5.0);
  EXPECT_EQ(run.sample_time, ts);
  EXPECT_FALSE(run.metrics.diverged);
  // Same controller, same run: the input is bit for bit the reproduction's.
  EXPECT_EQ(run.metrics.max_abs_u, reference.metrics.max_abs_u);
  EXPECT_EQ(run.metrics.control_energy, reference.metrics.control_energy);
  // The tracking figures are of psi - psi_m; the controller's psi_m is an RK4 solution of the
  // reference model, the closed form agrees with it far below the errors measured.
  EXPECT_NEAR(run.metrics.max_error_after_transient, steady, 1e-9);
  EXPECT_NEAR(run.metrics.ise, ise, 1e-9 * ise);
  // The peak torque is theta_m''(0) = 125 (e = 0 and x = 0 at t = 0).
  EXPECT_DOUBLE_EQ(run.metrics.max_abs_u, 125.0);
}

TEST(SeedTargets003, PaperPolesGiveTheExamplesGainsAndBTransposeP) {
  const auto target = make_seed_target("seed003_gyroscope");
  const afc::io::FrozenFile frozen = target->freeze(target->initial_values());
  const auto& p = afc::io::parameters<afc::runtime::HInfinityTrackingParams>(frozen);
  // (s + 5)^3 = s^3 + 15 s^2 + 75 s + 125 (eq. (54)); B^T P_c5 (specs 3.5).
  EXPECT_EQ(p.feedback, Eigen::Vector3d(15.0, 75.0, 125.0));
  EXPECT_NEAR(p.bt_p[0], 0.04206, 1e-5);
  EXPECT_NEAR(p.bt_p[1], 4.8884, 1e-4);
  EXPECT_NEAR(p.bt_p[2], 9.1665, 1e-4);
  EXPECT_EQ(p.rho, 0.1);
  EXPECT_TRUE(p.fuzzy_neural.enabled);
  EXPECT_EQ(p.fuzzy_neural.law, afc::runtime::FuzzyNeuralLaw::kComposite);
  EXPECT_EQ(p.fuzzy_neural.initial_weight, 10.0);
  EXPECT_EQ(p.fuzzy_neural.initial_gain, 1.0);
}

// ---------------------------------------------------------------------------------------------
// Seed 004: the reproduction's "u_M = 150" run.

TEST(SeedTargets004, PaperValuesReproduceTheBound150Run) {
  const afc::design::PlanarArm arm(afc::design::PlanarArmParams::seed004());
  afc::design::Scenario s;
  s.duration = 10.0;
  s.plant_step = 1e-4;
  s.sample_time = 1e-4;
  s.initial_state = Eigen::Vector4d(0.5, 0, 0.25, 0);
  const afc::design::Signal sine{afc::design::Signal::Shape::kSine, 1.0, 1.0, 0.0, 0.0};
  s.references = {sine, sine};
  s.transient = 5.0;
  afc::runtime::MimoRegularisedFuzzyController<double> controller(
      afc::examples::seed004_params(150.0));
  const afc::design::SimulationResult reference = afc::design::simulate(arm, controller, s);

  const auto target = make_seed_target("seed004_two_link_robot");
  EXPECT_EQ(target->scheme(), "mimo_regularised_fuzzy");
  const afc::tuning::CaseRun run = target->run_case(target->initial_values(), 0, false);
  EXPECT_EQ(run.duration, 10.0);
  EXPECT_EQ(run.sample_time, 1e-4);
  EXPECT_FALSE(run.metrics.diverged);
  EXPECT_EQ(run.metrics.ise, reference.metrics.ise);
  EXPECT_EQ(run.metrics.iae, reference.metrics.iae);
  EXPECT_EQ(run.metrics.max_abs_u, reference.metrics.max_abs_u);
  EXPECT_EQ(run.metrics.control_energy, reference.metrics.control_energy);
  EXPECT_EQ(run.metrics.max_error_after_transient, reference.metrics.max_error_after_transient);
  // The tanh bound (36): |u_a| <= u_M.
  EXPECT_LE(run.metrics.max_abs_u, 150.0);
}

}  // namespace
