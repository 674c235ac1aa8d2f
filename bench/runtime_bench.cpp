// step() latency of the seed-000 controller, closed-loop simulation throughput, and the Lyapunov
// solver against problem size.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "afc/design/gp_robust_fnn_design.hpp"
#include "afc/design/lyapunov.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/sim/simulator.hpp"

namespace {

afc::design::GpRobustFnnDesign pendulum_design(int sets) {
  afc::design::GpRobustFnnSpec spec;
  spec.base.order = 2;
  spec.base.radii = Eigen::Vector4d(30, 30, 30, 15);
  spec.base.boundary_layer = 0.05;
  spec.q = 10.0 * Eigen::Matrix2d::Identity();
  const double mx = M_PI / 6;
  spec.grids = {{-mx, mx, sets, 0.0}, {-mx, mx, sets, 0.0}, {-50, 50, sets, 0.0}};
  return afc::design::design_gp_robust_fnn(spec);
}

// One control period at the paper's size (5 sets per input: 125 rules) and around it.
void BM_GpRobustFnnStep(benchmark::State& state) {
  const int sets = static_cast<int>(state.range(0));
  afc::runtime::GpRobustFnnController<double> controller(pendulum_design(sets).params);
  double x[2] = {0.05, 0.0};
  const double r[3] = {0.0, 0.1, 0.0};
  long k = 0;
  for (auto _ : state) {
    x[0] = 0.05 * std::sin(1e-3 * static_cast<double>(k++));
    benchmark::DoNotOptimize(controller.step(x, r));
  }
  state.counters["rules"] = sets * sets * sets;
}
BENCHMARK(BM_GpRobustFnnStep)->Arg(3)->Arg(5)->Arg(7);

// Closed-loop seconds simulated per wall second (1 s of Example 2 at h = T_s = 1e-4).
void BM_PendulumClosedLoop(benchmark::State& state) {
  const auto design = pendulum_design(5);
  const afc::design::InvertedPendulum plant({1.0, 0.1, 0.5, 9.8});
  afc::design::Scenario s;
  s.duration = 1.0;
  s.initial_state = Eigen::Vector2d(M_PI / 30, 0.0);
  s.references = {{afc::design::Signal::Shape::kSine, M_PI / 30, 1.0, 0.0, 0.0}};
  s.disturbances = {{afc::design::Signal::Shape::kSine, 0.3, 10.0, 0.0, 0.0}};
  for (auto _ : state) {
    afc::runtime::GpRobustFnnController<double> controller(design.params);
    benchmark::DoNotOptimize(afc::design::simulate(plant, controller, s).metrics.ise);
  }
  state.counters["steps/s"] =
      benchmark::Counter(1e4, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PendulumClosedLoop)->Unit(benchmark::kMillisecond);

void BM_ContinuousLyapunov(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937 rng(1);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(n, n), q = Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      a(i, j) = normal(rng) / std::sqrt(n);
  a -= 2.0 * Eigen::MatrixXd::Identity(n, n);
  for (auto _ : state)
    benchmark::DoNotOptimize(afc::design::solve_continuous_lyapunov(a, q).x.data());
}
BENCHMARK(BM_ContinuousLyapunov)->Arg(2)->Arg(10)->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);

}  // namespace
