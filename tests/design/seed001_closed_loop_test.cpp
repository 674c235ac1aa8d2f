// Seed 001's observer-based ST2FNN scheme in closed loop on the two-link arm of its Example 2,
// with the spec's defaults for the unpublished values (specs seed-001 sections 4, 5, 8.2, A19).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "afc/design/lyapunov.hpp"
#include "afc/design/plants/robots.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "afc/runtime/schemes/observer_it2_fnn.hpp"

namespace afc::design {
namespace {

Scenario example2_scenario() {
  Scenario s;
  s.duration = 10.0;
  s.plant_step = 1e-3;
  s.sample_time = 1e-3;
  s.initial_state = Eigen::Vector4d::Zero();
  const Signal sine{Signal::Shape::kSine, 1.0, 1.0, 0.0, 0.0};
  s.references = {sine, sine};
  s.transient = 5.0;
  return s;
}

// specs 6.2: the printed P_c, P_o of Ex. 2 and the auxiliary vectors P_o B, P_c K_o.
TEST(Seed001Design, PrintedLyapunovMatricesOfExampleTwo) {
  const auto p = examples::seed001_example2_params();
  EXPECT_NEAR(p.pc(0, 0), 87.0 / 26, 1e-12);
  EXPECT_NEAR(p.pc(0, 1), 1.0 / 338, 1e-14);
  EXPECT_NEAR(p.pc(1, 1), 85.0 / 4394, 1e-14);
  EXPECT_NEAR(p.po(0, 0), 1601.0 / 160, 1e-11);
  EXPECT_NEAR(p.po(0, 1), -0.5, 1e-12);
  EXPECT_NEAR(p.po(1, 1), 8001.0 / 256000, 1e-14);
  const Eigen::Vector2d pc_ko = p.pc * p.ko;
  EXPECT_NEAR(pc_ko[0], 272.42604, 1e-5);
  EXPECT_NEAR(pc_ko[1], 31.187984, 1e-6);
}

// The spec's exploratory run (oracle e_tilde, x(0) = 0, same MFs) tracked sin t with final
// |e_1| of about 0.05 at 10 s for the literal and robust compensators; Fig. 8 shows errors within
// about +-1 over 10 s and Fig. 9 inputs within +-200 after the start.
TEST(Seed001ExampleTwo, TracksTheSineWithBoundedParameters) {
  const PlanarArm arm(PlanarArmParams::seed001());
  const auto params = examples::seed001_example2_params();
  runtime::ObserverIt2FnnController<double> controller(params);
  const Metrics m = simulate(arm, controller, example2_scenario()).metrics;
  ASSERT_FALSE(m.diverged);
  EXPECT_EQ(m.fault_samples, 0);
  std::printf("Ex. 2: max|e| after 5 s = %.3e, ISE = %.3e, max|u| = %.1f\n",
              m.max_error_after_transient, m.ise, m.max_abs_u);
  EXPECT_LT(m.max_error_after_transient, 0.2);
  // Box projection: every g weight in [0.3, 8], q in [0, 1], so ||theta_g|| <= sqrt(18 * 64 + 2).
  ASSERT_EQ(m.max_parameter_norms.size(), 4u);
  EXPECT_LE(m.max_parameter_norms[1], std::sqrt(18 * 64.0 + 2));
  EXPECT_LE(m.max_parameter_norms[3], std::sqrt(18 * 64.0 + 2));
  for (int i = 0; i < 2; ++i) {
    const auto& b = controller.bound_estimates(i);
    EXPECT_GE(b.e_f, 0.0);
    EXPECT_LE(b.e_f, params.bound_cap + 1.0);  // frozen once at the cap (one step may pass it)
  }
}

// Output feedback only (specs A3 (a)): s from the measurable e_tilde_1 alone, so the unmeasured
// states are never read: a NaN there is not a fault. (On Ex. 2 this mode is not enough: the arm
// diverges after 6.2-6.8 s for all three compensator forms, even with learning off, because the
// dropped (P_o B)_2 e_tilde_2 part flips the sign of s; docs/reproductions.md.)
TEST(Seed001ExampleTwo, OutputOnlyModeReadsOnlyTheOutputs) {
  auto params = examples::seed001_example2_params();
  params.error_signal = runtime::ObservationErrorSignal::kOutputOnly;
  runtime::ObserverIt2FnnController<double> controller(params);
  const double nan = std::nan("");
  const double x[4] = {0.1, nan, -0.2, nan}, r[6] = {0, 1, 0, 0, 1, 0};
  double u[2];
  controller.step(x, r, u);
  EXPECT_EQ(controller.faults(), 0u);
  EXPECT_TRUE(std::isfinite(u[0]) && std::isfinite(u[1]));
  params.error_signal = runtime::ObservationErrorSignal::kOracle;
  runtime::ObserverIt2FnnController<double> oracle(params);
  oracle.step(x, r, u);
  EXPECT_EQ(oracle.faults(), runtime::kFaultNonFiniteInput);
}

TEST(Seed001ExampleTwo, RejectsInvalidDesigns) {
  auto p = examples::seed001_example2_params();
  p.channels[0].f_inputs.pop_back();
  EXPECT_THROW(runtime::ObserverIt2FnnController<double>{p}, std::invalid_argument);
  p = examples::seed001_example2_params();
  p.channels[1].theta_g0.resize(3);
  EXPECT_THROW(runtime::ObserverIt2FnnController<double>{p}, std::invalid_argument);
  p = examples::seed001_example2_params();
  p.weight_g_min = 0.0;
  EXPECT_THROW(runtime::ObserverIt2FnnController<double>{p}, std::invalid_argument);
  p = examples::seed001_example2_params();
  p.channels[0].f_inputs[0] = 6;
  EXPECT_THROW(runtime::ObserverIt2FnnController<double>{p}, std::invalid_argument);
}

}  // namespace
}  // namespace afc::design
