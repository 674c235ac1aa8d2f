// The simulator's saturation and observer-error metrics and the reference-model signal, against
// closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/sim/scenario.hpp"
#include "afc/design/sim/signal.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "afc/runtime/faults.hpp"
#include "afc/runtime/schemes/hybrid_petri_fnn.hpp"

namespace afc::design {
namespace {

// x1'' = u: with u held constant over a sample, x is quadratic in t and RK4 is exact.
class UnitDoubleIntegrator final : public SisoCompanionPlant {
 public:
  UnitDoubleIntegrator() : SisoCompanionPlant(2) {}
  double f(const double*) const override { return 0.0; }
  double g(const double*) const override { return 1.0; }
};

Scenario scenario(double duration, double sample_time) {
  Scenario s;
  s.duration = duration;
  s.plant_step = sample_time / 4;
  s.sample_time = sample_time;
  s.initial_state = Eigen::Vector2d(1.0, 0.0);
  s.references = {Signal{}};
  s.transient = 0.0;
  return s;
}

// Commands a wave of `period_samples` samples and clips it at |u| <= 1, flagging the clipped
// samples as the runtime schemes do.
struct ClippedWave {
  long period_samples = 20;
  bool square = true;  // else a sine of amplitude 2
  long k = 0;
  std::uint32_t faults_ = 0;
  void step(const double*, const double*, double* u) noexcept {
    const double phase =
        2.0 * M_PI * static_cast<double>(k % period_samples) / static_cast<double>(period_samples);
    ++k;
    // square: 2 on the first half period (clipped), 0.5 on the second (not clipped)
    const double wanted =
        square ? (k % period_samples <= period_samples / 2 && k % period_samples != 0 ? 2.0 : 0.5)
               : 2.0 * std::sin(phase);
    u[0] = std::max(-1.0, std::min(1.0, wanted));
    faults_ = std::abs(wanted) > 1.0 ? runtime::kFaultOutputSaturated : runtime::kFaultNone;
  }
  std::uint32_t faults() const { return faults_; }
};

TEST(SimulatorMetrics, SaturationFractionOfASquareWaveIsItsDutyCycle) {
  UnitDoubleIntegrator plant;
  ClippedWave controller;
  Scenario s = scenario(10.0, 0.01);  // 1000 samples, 50 whole periods of 20
  s.divergence_bound = 1e9;
  const SimulationResult r = simulate(plant, controller, s);
  ASSERT_FALSE(r.metrics.diverged);
  EXPECT_EQ(r.metrics.controller_samples, 1000);
  EXPECT_EQ(r.metrics.saturated_samples, 500);
  EXPECT_DOUBLE_EQ(r.metrics.saturation_fraction, 0.5);
}

TEST(SimulatorMetrics, SaturationFractionOfAClippedSine) {
  // |2 sin phi| > 1 on 2/3 of each period; sampled at N points per period the count differs
  // from 2 N / 3 by at most 2 per period.
  UnitDoubleIntegrator plant;
  ClippedWave controller;
  controller.square = false;
  controller.period_samples = 300;
  Scenario s = scenario(30.0, 0.01);  // 3000 samples, 10 periods
  s.divergence_bound = 1e9;
  const SimulationResult r = simulate(plant, controller, s);
  EXPECT_NEAR(r.metrics.saturation_fraction, 2.0 / 3.0, 2.0 / 300.0);
}

// An observer-based state feedback on the double integrator whose observer is the exact
// zero-order-hold discretisation x_hat+ = Phi x_hat + Gamma u, Phi = [1 T; 0 1],
// Gamma = [T^2/2; T] (a pure predictor: it never reads the measured state).
struct PredictorFeedback {
  double sample_time = 0.05;
  Eigen::Vector2d estimate{1.0, 0.0};  // x_hat of the current sample
  Eigen::Vector2d used{1.0, 0.0};      // x_hat the last step used
  double u_last = 0.0;
  bool started = false;
  void step(const double*, const double*, double* u) noexcept {
    const double t = sample_time;
    if (started) {
      estimate = Eigen::Vector2d(estimate[0] + t * estimate[1] + 0.5 * t * t * u_last,
                                 estimate[1] + t * u_last);
    }
    started = true;
    used = estimate;
    u_last = -2.0 * estimate[0] - 3.0 * estimate[1];
    u[0] = u_last;
  }
  std::uint32_t faults() const { return 0; }
  const Eigen::Vector2d& state_estimate() const { return used; }
};

TEST(SimulatorMetrics, ObserverErrorIsZeroWhenTheObserverStartsExact) {
  UnitDoubleIntegrator plant;
  PredictorFeedback controller;
  const SimulationResult r = simulate(plant, controller, scenario(5.0, 0.05));
  EXPECT_EQ(r.metrics.observer_samples, 100);
  EXPECT_LT(r.metrics.max_observer_error, 1e-13);
  EXPECT_LE(r.metrics.rms_observer_error, r.metrics.max_observer_error);
}

TEST(SimulatorMetrics, ObserverErrorOfAPositionOffsetStaysConstant) {
  // Started at x_hat = x + (d, 0): the predictor's error obeys e+ = Phi e, and Phi (d, 0) =
  // (d, 0), so ||x - x_hat|| = d at every sample: max = RMS = d.
  const double d = 0.25;
  UnitDoubleIntegrator plant;
  PredictorFeedback controller;
  controller.estimate = Eigen::Vector2d(1.0 + d, 0.0);
  const SimulationResult r = simulate(plant, controller, scenario(5.0, 0.05));
  EXPECT_NEAR(r.metrics.max_observer_error, d, 1e-12);
  EXPECT_NEAR(r.metrics.rms_observer_error, d, 1e-12);
}

TEST(SimulatorMetrics, ControllersWithoutAnEstimateReportNoObserverError) {
  UnitDoubleIntegrator plant;
  ClippedWave controller;
  Scenario s = scenario(1.0, 0.01);
  s.divergence_bound = 1e9;
  const SimulationResult r = simulate(plant, controller, s);
  EXPECT_EQ(r.metrics.observer_samples, 0);
  EXPECT_EQ(r.metrics.max_observer_error, 0.0);
  EXPECT_EQ(r.metrics.rms_observer_error, 0.0);
}

TEST(SimulatorMetrics, Seed002ObserverErrorIsMeasuredEverySample) {
  // Seed 002 exposes x_hat = y_m - e_hat; the simulator compares it with the true state at
  // every sample. Its observer starts away from x and converges (the paper: "x_hat catches up
  // with x"), so the RMS error over the run is well below the largest (initial) one.
  const InvertedPendulum plant(InvertedPendulumParams{});
  runtime::HybridPetriFnnController<double> controller(examples::seed002_case1_params(0.3));
  Scenario s;
  s.duration = 5.0;
  s.plant_step = 1e-3;
  s.sample_time = 1e-3;
  s.initial_state = Eigen::Vector2d(0.2, 0.0);
  s.references = {Signal::sum({{Signal::Shape::kSine, 0.1, 0.5, 0.0, 0.0},
                               {Signal::Shape::kSine, 0.1, 1.0, M_PI / 2, 0.0}})};
  s.transient = 1.0;
  const Metrics m = simulate(plant, controller, s).metrics;
  ASSERT_FALSE(m.diverged);
  EXPECT_EQ(m.observer_samples, m.controller_samples);
  EXPECT_EQ(m.controller_samples, 5000);
  EXPECT_GT(m.max_observer_error, 0.0);
  EXPECT_TRUE(std::isfinite(m.max_observer_error));
  EXPECT_LT(m.rms_observer_error, 0.5 * m.max_observer_error);
}

TEST(ReferenceModel, SecondOrderStepResponseIsTheClosedForm) {
  // r(t) = c (1 - (1 + w tau) e^{-w tau}), r' = c w^2 tau e^{-w tau},
  // r'' = c w^2 (1 - w tau) e^{-w tau}, tau = t - t0, for a step of height c at t0.
  const double w = 3.0, c = 2.0, t0 = 0.5;
  const Signal r = Signal::reference_model({{t0, c}}, w);
  EXPECT_TRUE(r.differentiable());
  EXPECT_EQ(r.value(0.2), 0.0);
  EXPECT_EQ(r.derivative(0.2, 1), 0.0);
  for (double t : {0.5, 0.6, 1.0, 2.0, 5.0}) {
    const double tau = t - t0, e = std::exp(-w * tau);
    EXPECT_NEAR(r.value(t), c * (1.0 - (1.0 + w * tau) * e), 1e-15) << t;
    EXPECT_NEAR(r.derivative(t, 1), c * w * w * tau * e, 1e-14) << t;
    EXPECT_NEAR(r.derivative(t, 2), c * w * w * (1.0 - w * tau) * e, 1e-13) << t;
  }
}

TEST(ReferenceModel, FirstAndThirdOrderClosedForms) {
  const double w = 1.5;
  const Signal first = Signal::reference_model({{0.0, 1.0}}, w, 1, 0.0);
  const Signal third = Signal::reference_model({{0.0, 1.0}}, w, 3, 0.0);
  for (double t : {0.0, 0.3, 1.0, 4.0}) {
    const double x = w * t, e = std::exp(-x);
    EXPECT_NEAR(first.value(t), 1.0 - e, 1e-15);
    EXPECT_NEAR(first.derivative(t, 1), w * e, 1e-15);
    EXPECT_NEAR(third.value(t), 1.0 - (1.0 + x + 0.5 * x * x) * e, 1e-15);
    EXPECT_NEAR(third.derivative(t, 1), w * 0.5 * x * x * e, 1e-15);  // w^3 t^2 e^{-wt} / 2
  }
}

TEST(ReferenceModel, StaircaseDerivativesAreConsistent) {
  // Several steps, starting from rest at 1: each derivative is the derivative of the one below
  // (central differences, away from the step instants), and the model settles on the command.
  const Signal r = Signal::reference_model({{0.0, 2.0}, {1.0, -1.0}, {2.5, 0.5}}, 4.0, 4, 1.0);
  EXPECT_EQ(r.value(-0.1), 1.0);
  const double h = 1e-5;
  for (double t : {0.4, 1.3, 2.0, 3.1}) {
    for (int k = 1; k <= 3; ++k) {
      const double numeric = (r.derivative(t + h, k - 1) - r.derivative(t - h, k - 1)) / (2 * h);
      EXPECT_NEAR(r.derivative(t, k), numeric, 1e-6 * (1.0 + std::abs(numeric))) << t << " " << k;
    }
  }
  EXPECT_NEAR(r.value(30.0), 0.5, 1e-12);
  EXPECT_NEAR(r.derivative(30.0, 1), 0.0, 1e-12);
}

TEST(ReferenceModel, ScenarioNeedsAnOrderCoveringTheRelativeDegree) {
  UnitDoubleIntegrator plant;  // relative degree 2: the controller reads r, r', r''
  Scenario s = scenario(1.0, 0.01);
  s.references = {Signal::reference_model({{0.0, 1.0}}, 2.0, 1)};
  EXPECT_NE(s.validate(plant).find("references[0].order"), std::string::npos) << s.validate(plant);
  s.references = {Signal::reference_model({{0.0, 1.0}}, 2.0, 2)};
  EXPECT_EQ(s.validate(plant), "");
  s.references = {Signal::reference_model({{1.0, 1.0}, {0.5, 2.0}}, 2.0, 2)};
  EXPECT_NE(s.validate(plant).find("non-decreasing"), std::string::npos);
}

TEST(ReferenceModel, TracksThroughTheSimulator) {
  // The controller receives [r, r', r''] of the model: a computed-torque law u = r'' + 2 w
  // (r' - x2) + w^2 (r - x1) on the double integrator starting on the model tracks it exactly
  // (to RK4 and sampling error), so the ISE is tiny.
  struct ComputedTorque {
    double w = 5.0;
    void step(const double* x, const double* r, double* u) noexcept {
      u[0] = r[2] + 2 * w * (r[1] - x[1]) + w * w * (r[0] - x[0]);
    }
    std::uint32_t faults() const { return 0; }
  } controller;
  UnitDoubleIntegrator plant;
  Scenario s = scenario(4.0, 1e-3);
  s.initial_state = Eigen::Vector2d(0.0, 0.0);
  s.references = {Signal::reference_model({{0.0, 1.0}, {2.0, 0.0}}, 3.0, 3)};
  const SimulationResult r = simulate(plant, controller, s);
  EXPECT_LT(r.metrics.max_error_after_transient, 1e-3);
}

}  // namespace
}  // namespace afc::design
