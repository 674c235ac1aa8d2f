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
  double step(const double*, const double*) noexcept {
    return (k++ * sample_time < 0.5) ? 1.0 : -1.0;
  }
  std::uint32_t faults() const { return 0; }
  Eigen::Index parameter_block_count() const { return 0; }
  double consequent_norm(Eigen::Index) const { return 0.0; }
};

Scenario basic(double duration, double h, double ts) {
  Scenario s;
  s.duration = duration;
  s.plant_step = h;
  s.sample_time = ts;
  s.initial_state = Eigen::Vector2d(1.0, 0.0);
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
      double step(const double*, const double*) noexcept { return 0.0; }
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

TEST(Simulator, DivergenceStopsTheRun) {
  DoubleIntegrator plant;
  struct Push : ScheduledInput {
    double step(const double*, const double*) noexcept { return 1e4; }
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
  s.reference = {Signal::Shape::kSine, M_PI / 30, 1.0, 0.0, 0.0};
  s.disturbance = {Signal::Shape::kSine, 0.3, 10.0, 0.0, 0.0};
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
