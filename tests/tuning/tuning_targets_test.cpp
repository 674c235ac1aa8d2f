// The seed examples' tuning targets (examples/src/targets): the paper's values reproduce the
// reproduction's own run of the paper's scenario, frozen files round-trip, every corner of the
// parameter box is a valid controller or a clean refusal, and evaluation does not depend on the
// thread count.
#include "afc/examples/tuning_targets.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/plants/robots.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/tuning/target.hpp"

namespace {

using afc::examples::find_tuning_example;

std::unique_ptr<afc::tuning::TuningTarget> make(const std::string& name) {
  return find_tuning_example(name).make_target();
}

// Case 0 of a target at the paper's values against a simulation built here from the parameter
// set and the scenario the reproduction (examples/src/seed00N.cpp) uses: the same controller on
// the same scenario gives the same run, bit for bit.
void expect_same_metrics(const afc::design::Metrics& a, const afc::design::Metrics& b) {
  EXPECT_FALSE(a.diverged);
  EXPECT_EQ(a.diverged, b.diverged);
  EXPECT_EQ(a.ise, b.ise);
  EXPECT_EQ(a.iae, b.iae);
  EXPECT_EQ(a.max_abs_u, b.max_abs_u);
  EXPECT_EQ(a.control_energy, b.control_energy);
  EXPECT_EQ(a.max_error_after_transient, b.max_error_after_transient);
  EXPECT_EQ(a.simulated_time, b.simulated_time);
}

TEST(TuningTargets, Seed001PaperValuesReproduceTheExample2Run) {
  // seed001.cpp, run(): the two-link arm, x(0) = 0, r = sin t on both links, 1 ms, 10 s, the
  // robust compensator (the reproduction's first run).
  const afc::design::PlanarArm arm(afc::design::PlanarArmParams::seed001());
  afc::design::Scenario s;
  s.duration = 10.0;
  s.plant_step = 1e-3;
  s.sample_time = 1e-3;
  s.initial_state = Eigen::Vector4d::Zero();
  const afc::design::Signal sine{afc::design::Signal::Shape::kSine, 1.0, 1.0, 0.0, 0.0};
  s.references = {sine, sine};
  s.transient = 5.0;
  auto p = afc::examples::seed001_example2_params();
  p.compensator = afc::runtime::CompensatorForm::kRobust;
  afc::runtime::ObserverIt2FnnController<double> controller(p);
  const afc::design::SimulationResult reference = afc::design::simulate(arm, controller, s);

  const auto target = make("seed001_two_link_robot");
  EXPECT_EQ(target->scheme(), "observer_it2_fnn");
  const afc::tuning::CaseRun run = target->run_case(target->initial_values(), 0, false);
  EXPECT_EQ(run.duration, s.duration);
  EXPECT_EQ(run.sample_time, s.sample_time);
  expect_same_metrics(run.metrics, reference.metrics);
}

TEST(TuningTargets, Seed002PaperValuesReproduceTheAlpha03Run) {
  // seed002.cpp, run(): the pendulum, x(0) = (0.2, 0), y_m = 0.1 sin 0.5t + 0.1 cos t, uniform
  // disturbance 0.03 (seed 1, 1 ms hold), 1 ms, 20 s, alpha = 0.3 with the tokens on.
  const afc::design::InvertedPendulum plant(afc::design::InvertedPendulumParams{});
  afc::design::Scenario s;
  s.duration = 20.0;
  s.plant_step = 1e-3;
  s.sample_time = 1e-3;
  s.initial_state = Eigen::Vector2d(0.2, 0.0);
  s.references = {
      afc::design::Signal::sum({{afc::design::Signal::Shape::kSine, 0.1, 0.5, 0.0, 0.0},
                                {afc::design::Signal::Shape::kSine, 0.1, 1.0, M_PI / 2, 0.0}})};
  afc::design::Signal noise;
  noise.shape = afc::design::Signal::Shape::kUniform;
  noise.amplitude = 0.03;
  noise.seed = 1;
  noise.hold = 1e-3;
  s.disturbances = {noise};
  s.transient = 1.0;
  afc::runtime::HybridPetriFnnController<double> controller(
      afc::examples::seed002_case1_params(0.3));
  const afc::design::SimulationResult reference = afc::design::simulate(plant, controller, s);

  const auto target = make("seed002_pendulum");
  EXPECT_EQ(target->scheme(), "hybrid_petri_fnn");
  const afc::tuning::CaseRun run = target->run_case(target->initial_values(), 0, false);
  EXPECT_EQ(run.duration, s.duration);
  expect_same_metrics(run.metrics, reference.metrics);
}

class EveryTarget : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryTarget, PaperValuesLieInsideTheBoxAndCaseZeroIsThePapers) {
  const auto target = make(GetParam());
  const auto parameters = target->parameters();
  const auto values = target->initial_values();
  ASSERT_EQ(values.size(), parameters.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(parameters[i].validate(), "") << parameters[i].name;
    EXPECT_GE(values[i], parameters[i].lower) << parameters[i].name;
    EXPECT_LE(values[i], parameters[i].upper) << parameters[i].name;
  }
  const auto names = target->case_names();
  ASSERT_GE(names.size(), 6u);
  EXPECT_EQ(names[0].rfind("paper", 0), 0u) << names[0];
  EXPECT_THROW(target->run_case(values, names.size(), false), std::invalid_argument);
}

TEST_P(EveryTarget, FrozenPaperControllerRoundTripsThroughParse) {
  const auto target = make(GetParam());
  const afc::io::FrozenFile frozen = target->freeze(target->initial_values());
  EXPECT_EQ(frozen.scheme, target->scheme());
  const std::string text = afc::io::serialise(frozen);
  const afc::io::FrozenFile parsed = afc::io::parse(text, "frozen");
  EXPECT_EQ(parsed.scheme, frozen.scheme);
  EXPECT_EQ(afc::io::serialise(parsed), text);
}

TEST_P(EveryTarget, EveryCornerOfTheBoxIsAValidControllerOrACleanRefusal) {
  const auto target = make(GetParam());
  const auto parameters = target->parameters();
  afc::tuning::TargetTuning settings = find_tuning_example(GetParam()).default_settings();
  settings.threads = 1;
  const std::size_t dims = parameters.size();
  ASSERT_LE(dims, 10u);
  int valid = 0;
  for (unsigned corner = 0; corner < (1u << dims); ++corner) {
    std::vector<double> values(dims);
    for (std::size_t i = 0; i < dims; ++i)
      values[i] = (corner >> i) & 1u ? parameters[i].upper : parameters[i].lower;
    const afc::tuning::TargetEvaluation e =
        afc::tuning::evaluate_target(*target, settings, values, /*nominal_only=*/true);
    ASSERT_TRUE(std::isfinite(e.cost)) << "corner " << corner;
    if (!e.valid) {
      EXPECT_FALSE(e.failure.empty()) << "corner " << corner;
      continue;
    }
    ++valid;
    // A valid controller freezes into a file the loader accepts (certificate recomputed).
    EXPECT_NO_THROW(afc::io::parse(afc::io::serialise(target->freeze(values)), "corner"))
        << "corner " << corner;
  }
  // The parametrisations make every corner a controller (divergence is priced, not refused).
  EXPECT_EQ(valid, 1 << dims);
}

TEST_P(EveryTarget, EvaluationDoesNotDependOnTheThreadCount) {
  const auto target = make(GetParam());
  afc::tuning::TargetTuning one = find_tuning_example(GetParam()).default_settings();
  afc::tuning::TargetTuning two = one;
  one.threads = 1;
  two.threads = 2;
  // A point away from the paper's, so that the check covers more than the start.
  std::vector<double> values = target->initial_values();
  const auto parameters = target->parameters();
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = parameters[i].from_unit(0.5 * (parameters[i].to_unit(values[i]) + 0.5));
  const auto a = afc::tuning::evaluate_target(*target, one, values, false);
  const auto b = afc::tuning::evaluate_target(*target, two, values, false);
  ASSERT_TRUE(a.valid);
  ASSERT_TRUE(b.valid);
  EXPECT_EQ(a.cost, b.cost);
  ASSERT_EQ(a.case_costs.size(), target->case_names().size());
  for (std::size_t k = 0; k < a.case_costs.size(); ++k) {
    EXPECT_EQ(a.case_costs[k], b.case_costs[k]) << "case " << k;
    EXPECT_EQ(a.runs[k].metrics.ise, b.runs[k].metrics.ise) << "case " << k;
    EXPECT_EQ(a.runs[k].metrics.max_abs_u, b.runs[k].metrics.max_abs_u) << "case " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(SeedExamples, EveryTarget,
                         ::testing::Values("seed001_two_link_robot", "seed002_pendulum"));

}  // namespace
