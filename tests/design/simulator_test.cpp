#include "afc/design/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "afc/design/gp_robust_fnn_design.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"

namespace afc::design {
namespace {

// x1'' = -x1 + u: an oscillator in companion form.
class Oscillator final : public SisoCompanionPlant {
 public:
  Oscillator() : SisoCompanionPlant(2) {}
  double f(const double* x) const override { return -x[0]; }
  double g(const double*) const override { return 1.0; }
};

// x1'' = u.
class DoubleIntegrator final : public SisoCompanionPlant {
 public:
  DoubleIntegrator() : SisoCompanionPlant(2) {}
  double f(const double*) const override { return 0.0; }
  double g(const double*) const override { return 1.0; }
};

// Holds u = 1 until 0.5 s, then -1: checks the zero-order hold at the sample instants.
struct ScheduledInput {
  double sample_time = 0.1;
  long k = 0;
  void step(const double*, const double*, double* u) noexcept {
    u[0] = (k++ * sample_time < 0.5) ? 1.0 : -1.0;
  }
  std::uint32_t faults() const { return 0; }
};

Scenario basic(double duration, double h, double ts) {
  Scenario s;
  s.duration = duration;
  s.plant_step = h;
  s.sample_time = ts;
  s.initial_state = Eigen::Vector2d(1.0, 0.0);
  s.references = {Signal{}};
  s.transient = 0.0;
  return s;
}

TEST(Simulator, Rk4ConvergesAtFourthOrder) {
  // u = 0, x(0) = (1, 0): x1 = cos t. Measured through the ISE of e = 0 - x1 = -cos t, whose
  // Riemann sum has an O(h) quadrature error, so compare the final states instead.
  Oscillator plant;
  double errors[2];
  for (int i = 0; i < 2; ++i) {
    const double h = 0.1 / (1 << i);
    Scenario s = basic(2.0, h, h);
    struct Zero : ScheduledInput {
      void step(const double*, const double*, double* u) noexcept { u[0] = 0.0; }
    } controller;
    SimulationOptions o;
    o.record_trace = true;
    o.trace_every = 1;
    const SimulationResult r = simulate(plant, controller, s, o);
    // The last row is at t = 2 - h; its x1 was produced by RK4 steps from 0.
    const auto& row = r.trace.rows.back();
    errors[i] = std::abs(row[1] - std::cos(row[0]));
  }
  EXPECT_NEAR(errors[0] / errors[1], 16.0, 1.0);
}

TEST(Simulator, ZeroOrderHoldIsExactOnADoubleIntegrator) {
  DoubleIntegrator plant;
  ScheduledInput controller;
  Scenario s = basic(1.0, 0.01, 0.1);
  s.initial_state = Eigen::Vector2d(0.0, 0.0);
  SimulationOptions o;
  o.record_trace = true;
  o.trace_every = 1;
  const SimulationResult r = simulate(plant, controller, s, o);
  ASSERT_EQ(r.trace.rows.size(), 10u);
  // u = +1 on [0, 0.5), -1 on [0.5, 1): x1(0.9) = 0.125 + 0.5 * 0.4 - 0.16 / 2.
  const auto& last = r.trace.rows.back();
  EXPECT_NEAR(last[0], 0.9, 1e-15);
  EXPECT_NEAR(last[1], 0.125 + 0.5 * 0.4 - 0.5 * 0.16, 1e-13);
  EXPECT_NEAR(last[2], 0.5 - 0.4, 1e-13);
  EXPECT_EQ(r.metrics.max_abs_u, 1.0);
  EXPECT_NEAR(r.metrics.control_energy, 1.0, 1e-12);
  EXPECT_FALSE(r.metrics.diverged);
}

// Measurement noise reaches the controller only: it sees x + n, while the plant, the errors and the
// metrics use the true state.
TEST(Simulator, MeasurementNoiseIsAddedToWhatTheControllerReads) {
  struct Recorder {
    std::vector<double> seen;
    void step(const double* x, const double*, double* u) noexcept {
      seen.push_back(x[0]);
      u[0] = 0.0;
    }
    std::uint32_t faults() const { return 0; }
  };
  DoubleIntegrator plant;
  Scenario s = basic(1.0, 0.01, 0.1);
  s.initial_state = Eigen::Vector2d(0.3, 0.0);  // u = 0: x stays at 0.3
  Signal noise;
  noise.shape = Signal::Shape::kUniform;
  noise.amplitude = 0.05;
  noise.seed = 7;
  noise.hold = 0.1;
  s.measurement_noise = {noise, Signal{}};
  ASSERT_EQ(s.validate(plant), "");
  Recorder controller;
  controller.seen.reserve(16);
  SimulationOptions o;
  o.record_trace = true;
  o.trace_every = 1;
  const SimulationResult r = simulate(plant, controller, s, o);
  ASSERT_EQ(controller.seen.size(), 10u);
  double spread = 0.0;
  for (std::size_t k = 0; k < controller.seen.size(); ++k) {
    const double t = 0.1 * static_cast<double>(k);
    EXPECT_DOUBLE_EQ(controller.seen[k], 0.3 + noise.value(t));
    EXPECT_DOUBLE_EQ(r.trace.rows[k][1], 0.3);  // the trace holds the true state
    spread = std::max(spread, std::abs(controller.seen[k] - 0.3));
  }
  EXPECT_GT(spread, 0.0);
  EXPECT_LE(spread, 0.05);
  s.measurement_noise = {noise};
  EXPECT_NE(s.validate(plant).find("measurement_noise"), std::string::npos);
}

TEST(Simulator, DivergenceStopsTheRun) {
  DoubleIntegrator plant;
  struct Push : ScheduledInput {
    void step(const double*, const double*, double* u) noexcept { u[0] = 1e4; }
  } controller;
  Scenario s = basic(10.0, 1e-3, 1e-3);
  s.divergence_bound = 10.0;
  const SimulationResult r = simulate(plant, controller, s);
  EXPECT_TRUE(r.metrics.diverged);
  EXPECT_LT(r.metrics.simulated_time, 0.1);
}

TEST(Simulator, PendulumClosedLoopIsDeterministicAndRespectsTheProjectionBounds) {
  GpRobustFnnSpec spec;
  spec.base.order = 2;
  spec.base.sample_time = 1e-4;
  spec.base.radii = Eigen::Vector4d(30, 30, 30, 15);
  spec.base.boundary_layer = 0.05;
  spec.q = 10.0 * Eigen::Matrix2d::Identity();
  const double mx = M_PI / 6;
  spec.grids = {{-mx, mx, 5, 0.0}, {-mx, mx, 5, 0.0}, {-50, 50, 5, 0.0}};
  const GpRobustFnnDesign d = design_gp_robust_fnn(spec);
  EXPECT_LT((d.params.lyapunov_p - (Eigen::Matrix2d() << 15, 5, 5, 5).finished()).norm(), 1e-13);

  InvertedPendulum plant({1.0, 0.1, 0.5, 9.8});
  Scenario s = basic(2.0, 1e-4, 1e-4);
  s.initial_state = Eigen::Vector2d(M_PI / 30, 0.0);
  s.references = {{Signal::Shape::kSine, M_PI / 30, 1.0, 0.0, 0.0}};
  s.disturbances = {{Signal::Shape::kSine, 0.3, 10.0, 0.0, 0.0}};
  runtime::GpRobustFnnController<double> first(d.params), second(d.params);
  const Metrics a = simulate(plant, first, s).metrics;
  const Metrics b = simulate(plant, second, s).metrics;
  EXPECT_EQ(a.ise, b.ise);
  EXPECT_EQ(a.max_abs_u, b.max_abs_u);
  EXPECT_FALSE(a.diverged);
  for (int k = 0; k < 4; ++k)
    EXPECT_LE(a.max_parameter_norms[k], 2.0 * spec.base.radii[k]);
}

}  // namespace
}  // namespace afc::design

namespace afc::design {
namespace {

// x'(t) = -x(t - 1) with history x = 1 for t <= 0: by the method of steps
// x(t) = sum_k (-1)^k (t - (k - 1))^k / k! on [k - 1, k], piecewise polynomial of degree <= 3 up to
// t = 3, which RK4 with cubic Hermite history reproduces to round-off.
class DelayedDecay final : public Plant {
 public:
  int state_dimension() const override { return 1; }
  std::vector<double> delays() const override { return {1.0}; }
  void derivative(const double*, const PlantInput& in, double* dx) const override {
    dx[0] = -in.delayed[0][0];
  }
};

struct Silent {
  void step(const double*, const double*, double* u) noexcept { u[0] = 0.0; }
  std::uint32_t faults() const { return 0; }
};

TEST(Simulator, StateDelaysFollowTheMethodOfSteps) {
  DelayedDecay plant;
  Silent controller;
  Scenario s;
  s.duration = 3.0;
  s.plant_step = 1e-2;
  s.sample_time = 1e-2;
  s.initial_state = Eigen::VectorXd::Ones(1);
  s.references = {Signal{}};
  s.transient = 0.0;
  ASSERT_EQ(s.validate(plant), "");
  SimulationOptions o;
  o.record_trace = true;
  o.trace_every = 1;
  const SimulationResult r = simulate(plant, controller, s, o);
  auto exact = [](double t) {
    double x = 1.0, factorial = 1.0;
    for (int k = 1; k <= 3 && t > k - 1; ++k) {
      factorial *= k;
      x += std::pow(-1.0, k) * std::pow(t - (k - 1), k) / factorial;
    }
    return x;
  };
  double worst = 0.0;
  for (const auto& row : r.trace.rows)
    worst = std::max(worst, std::abs(row[1] - exact(row[0])));
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(exact(2.0), -0.5, 1e-15);
  // A delay shorter than the step is refused.
  s.plant_step = 2.0;
  s.sample_time = 2.0;
  EXPECT_NE(s.validate(plant).find("plant_step"), std::string::npos);
}

class TwoDoubleIntegrators final : public CompanionPlant {
 public:
  TwoDoubleIntegrators() : CompanionPlant({2, 2}, 2) {}
  void drift(double, const double*, double* f) const override { f[0] = f[1] = 0.0; }
  void input_gain(double, const double*, double* g) const override {
    g[0] = 1, g[1] = 0, g[2] = 0, g[3] = 1;
  }
};

struct ConstantPair {
  int references_seen = 0;
  void step(const double*, const double* r, double* u) noexcept {
    references_seen = static_cast<int>(r[3] == 5.0);  // r_2 = 5 is the fourth reference value
    u[0] = 1.0;
    u[1] = -2.0;
  }
  std::uint32_t faults() const { return 0; }
};

TEST(Simulator, MultiInputCompanionPlants) {
  TwoDoubleIntegrators plant;
  ConstantPair controller;
  Scenario s;
  s.duration = 1.0;
  s.plant_step = 1e-2;
  s.sample_time = 1e-2;
  s.initial_state = Eigen::Vector4d::Zero();
  s.references = {Signal{}, Signal{Signal::Shape::kConstant, 0.0, 1.0, 0.0, 5.0}};
  s.transient = 0.0;
  ASSERT_EQ(s.validate(plant), "");
  SimulationOptions o;
  o.record_trace = true;
  o.trace_every = 100;
  const SimulationResult r = simulate(plant, controller, s, o);
  EXPECT_EQ(controller.references_seen, 1);  // layout [r1, r1', r1'', r2, r2', r2'']
  EXPECT_EQ(r.metrics.max_abs_u, 2.0);
  EXPECT_NEAR(r.metrics.control_energy, 5.0, 1e-12);
  ASSERT_EQ(r.trace.columns.size(), 1u + 4u + 4u + 2u + 1u);
  s.references.pop_back();
  EXPECT_NE(s.validate(plant).find("references: expected 2"), std::string::npos);
}

TEST(Signal, RandomShapesArePureFunctionsOfTime) {
  Signal u{Signal::Shape::kUniform, 0.03, 1.0, 0.0, 0.0, 7, 1e-3};
  Signal g{Signal::Shape::kGaussian, 2.0, 1.0, 0.0, 0.0, 7, 1e-3};
  EXPECT_EQ(u.value(0.0105), u.value(0.0101));  // same hold interval
  EXPECT_NE(u.value(0.0105), u.value(0.0115));
  const int n = 100000;
  double mean_u = 0, max_u = 0, mean_g = 0, var_g = 0;
  for (int k = 0; k < n; ++k) {
    const double t = (k + 0.5) * 1e-3;
    const double a = u.value(t), b = g.value(t);
    mean_u += a / n;
    max_u = std::max(max_u, std::abs(a));
    mean_g += b / n;
    var_g += b * b / n;
  }
  EXPECT_LE(max_u, 0.03);
  EXPECT_GT(max_u, 0.0299);
  // Five standard errors: U[-a, a] has sd a / sqrt(3); N(0, 4) has sd 2, and var's sd is 4
  // sqrt(2/n).
  EXPECT_LT(std::abs(mean_u), 5 * 0.03 / std::sqrt(3.0 * n));
  EXPECT_LT(std::abs(mean_g), 5 * 2.0 / std::sqrt(n));
  EXPECT_LT(std::abs(var_g - 4.0), 5 * 4.0 * std::sqrt(2.0 / n));
}

}  // namespace
}  // namespace afc::design
