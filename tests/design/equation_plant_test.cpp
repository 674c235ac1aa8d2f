#include "afc/design/plants/equation_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "afc/design/gp_robust_fnn_design.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/runtime/schemes/gp_robust_fnn.hpp"
#include "runtime/allocation_counter.hpp"

namespace afc::design {
namespace {

// Seed 000 eq. (51) written as a user would, in the sign convention of seed 002 eq. (39) (numerator
// and denominator multiplied by -1 / (M + m)); same constants as InvertedPendulumParams{1, 0.1,
// 0.5, 9.8}.
EquationPlantSpec pendulum_equations() {
  EquationPlantSpec spec;
  spec.relative_degrees = {2};
  spec.state_names = {"x1", "x2"};
  spec.constants = {{"m", 0.1}, {"mc", 1.0}, {"l", 0.5}, {"g", 9.8}};
  spec.drift = {"(g*sin(x1) - m*l*x2^2*cos(x1)*sin(x1)/(mc+m)) / (l*(4/3 - m*cos(x1)^2/(mc+m)))"};
  spec.input_gain = {"(cos(x1)/(mc+m)) / (l*(4/3 - m*cos(x1)^2/(mc+m)))"};
  return spec;
}

std::string message_of(const EquationPlantSpec& spec) {
  try {
    EquationPlant plant(spec);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(EquationPlant, PendulumEquationsMatchTheBuiltInModel) {
  const EquationPlant equations(pendulum_equations());
  const InvertedPendulum builtin({1.0, 0.1, 0.5, 9.8});
  ASSERT_EQ(equations.state_dimension(), 2);
  ASSERT_EQ(equations.input_dimension(), 1);
  for (double angle = -1.5; angle <= 1.5; angle += 0.25) {
    for (double rate = -3.0; rate <= 3.0; rate += 1.5) {
      const double x[] = {angle, rate};
      double f = 0.0, g = 0.0;
      equations.drift(0.0, x, &f);
      equations.input_gain(0.0, x, &g);
      // Algebraically equal; the two evaluation orders differ by a few roundings.
      EXPECT_NEAR(f, builtin.f(x), 1e-14 * (1.0 + std::abs(builtin.f(x))));
      EXPECT_NEAR(g, builtin.g(x), 1e-14 * std::abs(builtin.g(x)));
    }
  }
}

// The seed-000 controller of tests/data/quick_tune.yaml (paper's design) on both plants, over the
// 10 s run of examples/seed000_pendulum: the trajectories agree to 1e-12 relative.
TEST(EquationPlant, ClosedLoopTrajectoryEqualsTheBuiltInPendulum) {
  GpRobustFnnSpec spec;
  spec.base.order = 2;
  spec.base.sample_time = 1e-4;
  spec.base.radii = Eigen::Vector4d(30, 30, 30, 15);
  spec.q = 10.0 * Eigen::Matrix2d::Identity();
  const double mx = M_PI / 6;
  spec.grids = {{-mx, mx, 5, 0.0}, {-mx, mx, 5, 0.0}, {-50, 50, 5, 0.0}};
  spec.seed = 2001;
  const GpRobustFnnDesign design = design_gp_robust_fnn(spec);

  Scenario s;
  s.duration = 10.0;
  s.plant_step = 1e-4;
  s.sample_time = 1e-4;
  s.initial_state = Eigen::Vector2d(M_PI / 30, 0.0);
  s.references = {{Signal::Shape::kSine, M_PI / 30, 1.0, 0.0, 0.0}};
  s.disturbances = {{Signal::Shape::kSine, 0.3, 10.0, 0.0, 0.0}};
  ASSERT_EQ(s.validate(InvertedPendulum({1.0, 0.1, 0.5, 9.8})), "");
  SimulationOptions options;
  options.record_trace = true;
  options.trace_every = 1;

  const InvertedPendulum builtin({1.0, 0.1, 0.5, 9.8});
  const EquationPlant equations(pendulum_equations());
  runtime::GpRobustFnnController<double> on_builtin(design.params), on_equations(design.params);
  const SimulationResult a = simulate(builtin, on_builtin, s, options);
  const SimulationResult b = simulate(equations, on_equations, s, options);
  ASSERT_FALSE(a.metrics.diverged);
  ASSERT_FALSE(b.metrics.diverged);
  ASSERT_EQ(a.trace.rows.size(), b.trace.rows.size());
  ASSERT_EQ(a.trace.rows.size(), 100000u);
  double worst = 0.0;
  for (std::size_t k = 0; k < a.trace.rows.size(); ++k) {
    for (std::size_t c = 1; c <= 2; ++c) {  // x1, x2
      const double ref = a.trace.rows[k][c], got = b.trace.rows[k][c];
      worst = std::max(worst, std::abs(got - ref) / std::max(1.0, std::abs(ref)));
    }
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_NEAR(b.metrics.ise, a.metrics.ise, 1e-12 * a.metrics.ise);
  EXPECT_NEAR(b.metrics.max_abs_u, a.metrics.max_abs_u, 1e-12 * a.metrics.max_abs_u);
  std::printf("[ figures  ] max relative state difference over the run: %.3e\n", worst);
}

// x1' = x2, x2' = F + G u + d with F = -k x1 + a sin(w t), G = 1 + x1^2: checks t, user names,
// constants and the composition with u and d.
TEST(EquationPlant, TimeDependentEquationsWithUserNames) {
  EquationPlantSpec spec;
  spec.relative_degrees = {2};
  spec.state_names = {"angle", "rate"};
  spec.constants = {{"k", 4.0}, {"a", 0.5}, {"w", 3.0}};
  spec.drift = {"-k*angle + a*sin(w*t)"};
  spec.input_gain = {"1 + angle^2"};
  const EquationPlant plant(spec);
  const double x[] = {0.3, -0.7}, u = 2.0, d = 0.25;
  PlantInput in;
  in.t = 0.4;
  in.u = &u;
  in.d = &d;
  double dx[2];
  plant.derivative(x, in, dx);
  EXPECT_EQ(dx[0], -0.7);
  const double expected = -4.0 * 0.3 + 0.5 * std::sin(3.0 * 0.4) + (1.0 + 0.09) * 2.0 + 0.25;
  EXPECT_NEAR(dx[1], expected, 1e-15);
}

// Two outputs of relative degree 1 and 2, two inputs: x = [y1, y2, y2'].
TEST(EquationPlant, MultiInputMultiOutputCompanionForm) {
  EquationPlantSpec spec;
  spec.relative_degrees = {1, 2};
  spec.inputs = 2;
  spec.drift = {"-x1", "x1*x2 - x3"};
  spec.input_gain = {"1", "0.5", "x2", "2"};
  const EquationPlant plant(spec);
  ASSERT_EQ(plant.state_dimension(), 3);
  ASSERT_EQ(plant.spec().state_names, (std::vector<std::string>{"x1", "x2", "x3"}));
  const double x[] = {1.0, 2.0, 3.0}, u[] = {0.5, -1.0};
  PlantInput in;
  in.u = u;
  double dx[3];
  plant.derivative(x, in, dx);
  EXPECT_EQ(dx[0], -1.0 + 1.0 * 0.5 + 0.5 * -1.0);
  EXPECT_EQ(dx[1], 3.0);
  EXPECT_EQ(dx[2], (2.0 - 3.0) + 2.0 * 0.5 + 2.0 * -1.0);
  EXPECT_EQ(plant.drift_field(1), "f[1]");
  EXPECT_EQ(plant.input_gain_field(1, 0), "g[1][0]");
}

TEST(EquationPlant, BadEquationsNameTheFieldAndThePosition) {
  EquationPlantSpec spec = pendulum_equations();
  spec.drift = {"x1 + x3"};
  EXPECT_EQ(message_of(spec), "f: unknown name 'x3' at position 6");
  spec.drift = {"x1 + u"};
  EXPECT_NE(message_of(spec).find("f: unknown name 'u' at position 6 (the input"),
            std::string::npos);
  spec.drift = {"sin(x1"};
  EXPECT_EQ(message_of(spec).rfind("f: ", 0), 0u) << message_of(spec);
  spec.drift = {""};
  EXPECT_EQ(message_of(spec), "f: the expression is empty");
  spec.drift = {"x1 = 2"};
  EXPECT_EQ(message_of(spec),
            "f: assignment ('=') at position 4 is not allowed (use == to compare)");
  spec.drift = {"x1 == 2 ? 1 : x2 <= 3"};
  EXPECT_EQ(message_of(spec), "(no error)");
  spec.drift = {"x1, x2"};
  EXPECT_EQ(message_of(spec), "f: expected one expression, found 2 separated by commas");
  spec = pendulum_equations();
  spec.input_gain = {"2 *"};
  EXPECT_EQ(message_of(spec).rfind("g: unexpected end of the expression", 0), 0u)
      << message_of(spec);
}

TEST(EquationPlant, BadNamesAndConstantsAreRefused) {
  EquationPlantSpec spec = pendulum_equations();
  spec.state_names = {"x1", "2x"};
  EXPECT_NE(message_of(spec).find("states[1]: '2x' is not a name"), std::string::npos);
  spec.state_names = {"x1", "sin"};
  EXPECT_EQ(message_of(spec), "states[1]: 'sin' is the name of a function");
  spec.state_names = {"x1", "t"};
  EXPECT_EQ(message_of(spec), "states[1]: 't' is the time");
  spec.state_names = {"x1", "g"};
  EXPECT_EQ(message_of(spec), "constants.g: 'g' is defined twice");
  spec.state_names = {"x1"};
  EXPECT_EQ(message_of(spec), "states: expected 2 names (one per state), got 1");
  spec = pendulum_equations();
  spec.constants.push_back({"bad", std::nan("")});
  EXPECT_EQ(message_of(spec), "constants.bad: must be a finite number");
  spec = pendulum_equations();
  spec.constants.push_back({"huge", INFINITY});
  EXPECT_EQ(message_of(spec), "constants.huge: must be a finite number");
  spec = pendulum_equations();
  spec.input_gain = {"1", "2"};
  EXPECT_NE(message_of(spec).find("g: expected 1 x 1 expressions"), std::string::npos);
  spec = pendulum_equations();
  spec.relative_degrees = {0};
  EXPECT_NE(message_of(spec).find("relative_degrees: "), std::string::npos);
}

// A constant const plant evaluated from two threads at once gives what one thread gives.
TEST(EquationPlant, ConcurrentCallersOnOneSharedPlantAgreeWithSerialCalls) {
  const EquationPlant plant(pendulum_equations());
  const int count = 20000;
  std::vector<double> serial(2 * count), parallel(2 * count);
  const double u = 0.7;
  auto run = [&](std::vector<double>& out, int begin, int end) {
    for (int k = begin; k < end; ++k) {
      const double x[] = {std::sin(0.001 * k), std::cos(0.003 * k)};
      PlantInput in;
      in.t = 1e-4 * k;
      in.u = &u;
      plant.derivative(x, in, &out[2 * static_cast<std::size_t>(k)]);
    }
  };
  run(serial, 0, count);
  std::vector<double> other(2 * count);
  std::thread first([&] { run(parallel, 0, count); });
  std::thread second([&] { run(other, 0, count); });
  first.join();
  second.join();
  EXPECT_EQ(serial, parallel);
  EXPECT_EQ(serial, other);
}

TEST(EquationPlant, DerivativeDoesNotAllocate) {
  if (!test::kCountsAllocations)
    GTEST_SKIP() << "AddressSanitizer owns malloc";
  const EquationPlant plant(pendulum_equations());
  const double x[] = {0.2, 0.1}, u = 1.0;
  PlantInput in;
  in.u = &u;
  double dx[2];
  plant.derivative(x, in, dx);
  const long before = test::allocations();
  for (int k = 0; k < 1000; ++k)
    plant.derivative(x, in, dx);
  EXPECT_EQ(test::allocations(), before);
}

}  // namespace
}  // namespace afc::design
