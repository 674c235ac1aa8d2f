// The tuning targets of seeds 001 and 002 (examples/src/targets): the paper's values reproduce the
// reproduction's own run of the paper's scenario. The properties every target shares are checked
// for all of them in every_tuning_target_test.cpp.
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

std::unique_ptr<afc::tuning::TuningTarget> make_named_target(const std::string& name) {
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

  const auto target = make_named_target("seed001_two_link_robot");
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

  const auto target = make_named_target("seed002_pendulum");
  EXPECT_EQ(target->scheme(), "hybrid_petri_fnn");
  const afc::tuning::CaseRun run = target->run_case(target->initial_values(), 0, false);
  EXPECT_EQ(run.duration, s.duration);
  expect_same_metrics(run.metrics, reference.metrics);
}

}  // namespace
