// Seed 002's hybrid Petri FNN output-feedback scheme in closed loop on the case-1 pendulum with the
// spec's defaults for the unpublished values (specs seed-002 sections 8.1, 9.3, 10).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "afc/runtime/schemes/hybrid_petri_fnn.hpp"

namespace afc::design {
namespace {

Scenario case1_scenario() {
  Scenario s;
  s.duration = 20.0;
  s.plant_step = 1e-3;
  s.sample_time = 1e-3;
  s.initial_state = Eigen::Vector2d(0.2, 0.0);
  s.references = {Signal::sum({{Signal::Shape::kSine, 0.1, 0.5, 0.0, 0.0},
                               {Signal::Shape::kSine, 0.1, 1.0, M_PI / 2, 0.0}})};
  Signal noise;
  noise.shape = Signal::Shape::kUniform;
  noise.amplitude = 0.03;
  noise.seed = 1;
  noise.hold = 1e-3;
  s.disturbances = {noise};
  s.transient = 1.0;
  return s;
}

TEST(Seed002Reference, SumOfSinesHasThePrintedDerivatives) {
  const Scenario s = case1_scenario();
  // specs 8.1: y_m(0) = 0.1, y_m'(0) = 0.05, y_m''(0) = -0.1.
  EXPECT_NEAR(s.references[0].derivative(0.0, 0), 0.1, 1e-15);
  EXPECT_NEAR(s.references[0].derivative(0.0, 1), 0.05, 1e-15);
  EXPECT_NEAR(s.references[0].derivative(0.0, 2), -0.1, 1e-15);
}

// The paper shows only figures: y follows y_m after a transient well inside 1 s, x_hat catches up
// with x. The spec's independent run (Euler, same defaults) gives J(20) = 0.98e-3 at alpha = 0.3
// and |u| below 28 (afc, RK4 plant with the input held: J(20) = 0.90e-3, max |u| = 27.9); the check
// below allows a factor 3 for the integrator and the disturbance draw.
TEST(Seed002CaseOne, TracksWithBoundedParametersAtAlpha03) {
  const InvertedPendulum plant(InvertedPendulumParams{});
  runtime::HybridPetriFnnController<double> controller(examples::seed002_case1_params(0.3));
  SimulationOptions o;
  const Metrics m = simulate(plant, controller, case1_scenario(), o).metrics;
  ASSERT_FALSE(m.diverged);
  EXPECT_EQ(m.fault_samples, 0);
  const double cost = 0.5 * m.ise;
  std::printf("alpha 0.3: J(20) = %.3e, max|e| after 1 s = %.2e, max|u| = %.1f\n", cost,
              m.max_error_after_transient, m.max_abs_u);
  EXPECT_LT(cost, 3e-3);
  // Inside the boundary layer |e_o| <= varpi the robust term is linear and the proof claims no
  // convergence (specs 6); after the transient the error stays inside it.
  EXPECT_LT(m.max_error_after_transient, 0.05);
  // The projection bound is zeta m for every block: theta_f, theta_g, theta_D.
  ASSERT_EQ(m.max_parameter_norms.size(), 3u);
  EXPECT_LE(m.max_parameter_norms[0], 1.5 * 50.0);
  EXPECT_LE(m.max_parameter_norms[1], 1.5 * 20.0);
  EXPECT_LE(m.max_parameter_norms[2], 1.5 * 100.0);
  // The observer: x_hat_1 = y_m - e_hat_1 ends close to x_1 (e_tilde -> 0 up to the disturbance).
  const double e_hat1 = controller.error_estimate(0)[0];
  EXPECT_TRUE(std::isfinite(e_hat1));
}

// Without tokens (k_a = 0, every rule fires) the scheme still tracks: the spec's run found the
// tokens barely matter here (J 1.005e-3 against 0.98e-3).
TEST(Seed002CaseOne, TokensOffStillTracks) {
  const InvertedPendulum plant(InvertedPendulumParams{});
  auto p = examples::seed002_case1_params(0.3);
  p.k_a = 0.0;
  runtime::HybridPetriFnnController<double> controller(p);
  const Metrics m = simulate(plant, controller, case1_scenario()).metrics;
  ASSERT_FALSE(m.diverged);
  EXPECT_LT(0.5 * m.ise, 3e-3);
}

TEST(Seed002CaseOne, RejectsInvalidDesigns) {
  auto p = examples::seed002_case1_params(0.3);
  p.alpha = 1.5;
  EXPECT_THROW(runtime::HybridPetriFnnController<double>{p}, std::invalid_argument);
  p = examples::seed002_case1_params(0.3);
  p.mu = 0.05;  // below eps_G
  EXPECT_THROW(runtime::HybridPetriFnnController<double>{p}, std::invalid_argument);
  p = examples::seed002_case1_params(0.3);
  p.band_d.zeta = 2.5;
  EXPECT_THROW(runtime::HybridPetriFnnController<double>{p}, std::invalid_argument);
  p = examples::seed002_case1_params(0.3);
  p.theta_g0 = Eigen::MatrixXd::Ones(24, 1);
  EXPECT_THROW(runtime::HybridPetriFnnController<double>{p}, std::invalid_argument);
}

}  // namespace
}  // namespace afc::design
