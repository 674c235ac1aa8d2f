// Seed 004's two-link arm in closed loop: the known-model law against its closed form, and the
// adaptive scheme (regularised inverse, delta term, tanh bound) on the paper's scenario.
#include <gtest/gtest.h>

#include <cmath>

#include "afc/design/plants/robots.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "afc/runtime/schemes/feedback_linearisation.hpp"
#include "afc/runtime/schemes/mimo_regularised_fuzzy.hpp"

namespace afc::design {
namespace {

// The plant's own F and G as the "known model".
struct ArmModel {
  const PlanarArm* arm;
  void drift(const double* x, double* f) const { arm->drift(0.0, x, f); }
  void input_gain(const double* x, double* g) const { arm->input_gain(0.0, x, g); }
};

Scenario paper_scenario(double duration, double step) {
  Scenario s;
  s.duration = duration;
  s.plant_step = step;
  s.sample_time = step;
  s.initial_state = Eigen::Vector4d(0.5, 0, 0.25, 0);
  const Signal sine{Signal::Shape::kSine, 1.0, 1.0, 0.0, 0.0};
  s.references = {sine, sine};
  s.transient = 5.0;
  return s;
}

// specs B.9 item 7: s_i = s_i(0) e^{-15 t}, e_1 = 0.65 e^{-25t} - 1.15 e^{-15t}, u(0) = [-836.29,
// -292.95].
TEST(Seed004KnownModel, MatchesTheClosedFormTransient) {
  const PlanarArm arm(PlanarArmParams::seed004());
  auto run = [&](double step, double& u0_1, double& u0_2) {
    runtime::FeedbackLinearisation<ArmModel> law(ArmModel{&arm}, Eigen::Vector2d(25, 25),
                                                 Eigen::Vector2d(15, 15));
    const double x0[4] = {0.5, 0, 0.25, 0}, r0[6] = {0, 1, 0, 0, 1, 0};
    double u[2];
    law.step(x0, r0, u);
    u0_1 = u[0], u0_2 = u[1];
    SimulationOptions o;
    o.record_trace = true;
    o.trace_every = 1;
    const SimulationResult r = simulate(arm, law, paper_scenario(0.3, step), o);
    double worst = 0.0;
    for (const auto& row : r.trace.rows) {
      const double t = row[0];
      const double e1 = 0.65 * std::exp(-25 * t) - 1.15 * std::exp(-15 * t);
      const double e2 = 0.275 * std::exp(-25 * t) - 0.525 * std::exp(-15 * t);
      worst = std::max({worst, std::abs(row[6] - e1), std::abs(row[8] - e2)});  // e = r - y columns
    }
    return worst;
  };
  double u1 = 0, u2 = 0;
  const double coarse = run(1e-3, u1, u2);
  EXPECT_NEAR(u1, -836.29, 5e-3);
  EXPECT_NEAR(u2, -292.95, 5e-3);
  const double fine = run(5e-4, u1, u2);
  // The sampled law holds u over each period, so it follows the continuous closed form to O(T_s):
  // halving T_s halves the deviation.
  EXPECT_LT(coarse, 0.02);
  EXPECT_NEAR(coarse / fine, 2.0, 0.2);
}

TEST(Seed004Adaptive, TracksOnThePaperScenarioAndRespectsTheBound) {
  const PlanarArm arm(PlanarArmParams::seed004());
  for (double bound : {std::numeric_limits<double>::infinity(), 150.0, 50.0}) {
    runtime::MimoRegularisedFuzzyController<double> controller(examples::seed004_params(bound));
    const Metrics m = simulate(arm, controller, paper_scenario(10.0, 1e-4)).metrics;
    ASSERT_FALSE(m.diverged) << bound;
    EXPECT_EQ(m.fault_samples, 0);
    if (std::isfinite(bound)) {
      EXPECT_LE(m.max_abs_u, bound) << bound;  // tanh rounds to exactly 1 for large arguments
    }
    // The spec's own runs with eta_0 = 0.2 kept max |e_i| over [5, 10] s below 1e-3.
    if (!std::isfinite(bound)) {
      EXPECT_LT(m.max_error_after_transient, 1e-3);
    }
    std::printf("u_M = %g: max|u| = %.1f, max|e| after 5 s = %.2e, delta = %.3f\n", bound,
                m.max_abs_u, m.max_error_after_transient, controller.delta());
  }
}

}  // namespace
}  // namespace afc::design

#include "afc/design/plants/robots.hpp"
#include "afc/runtime/schemes/pd_control.hpp"

namespace afc::design {
namespace {

// PD plus gravity compensation drives a robot arm to any set-point (Takegaki & Arimoto 1981):
// the seed-002 arm with gravity settles at q = (0.5, -0.3).
struct GravityCompensation {
  const UniformRodArm* arm;
  void operator()(const double* x, const double*, double* out) const {
    const Eigen::Vector2d g = arm->gravity_torque(x[0], x[2]);
    out[0] = g[0];
    out[1] = g[1];
  }
};

TEST(PdBaseline, GravityCompensatedSetPointRegulation) {
  const UniformRodArm arm({});
  runtime::PdController<GravityCompensation> pd(Eigen::Vector2d(40, 20), Eigen::Vector2d(8, 3),
                                                GravityCompensation{&arm});
  Scenario s;
  s.duration = 15.0;
  s.plant_step = 1e-3;
  s.sample_time = 1e-3;
  s.initial_state = Eigen::Vector4d::Zero();
  s.references = {Signal{Signal::Shape::kConstant, 0, 1, 0, 0.5},
                  Signal{Signal::Shape::kConstant, 0, 1, 0, -0.3}};
  s.transient = 12.0;
  const Metrics m = simulate(arm, pd, s).metrics;
  EXPECT_FALSE(m.diverged);
  EXPECT_LT(m.max_error_after_transient, 1e-3);
  // Without the gravity term the same gains leave a steady-state error.
  runtime::PdController<> plain(Eigen::Vector2d(40, 20), Eigen::Vector2d(8, 3));
  EXPECT_GT(simulate(arm, plain, s).metrics.max_error_after_transient, 1e-2);
}

}  // namespace
}  // namespace afc::design
