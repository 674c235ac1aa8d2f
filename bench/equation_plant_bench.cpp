// One derivative() of the inverted pendulum (seed 000 eq. (51)): the built-in C++ model against
// the same equations written in a config and run as muparser bytecode (design::EquationPlant).
// Results in docs/performance.md.
#include <benchmark/benchmark.h>

#include <cmath>

#include "afc/design/plants/equation_plant.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"

namespace {

afc::design::EquationPlantSpec pendulum_equations() {
  afc::design::EquationPlantSpec spec;
  spec.constants = {{"m", 0.1}, {"mc", 1.0}, {"l", 0.5}, {"g", 9.8}};
  spec.drift = {"(g*sin(x1) - m*l*x2^2*cos(x1)*sin(x1)/(mc+m)) / (l*(4/3 - m*cos(x1)^2/(mc+m)))"};
  spec.input_gain = {"(cos(x1)/(mc+m)) / (l*(4/3 - m*cos(x1)^2/(mc+m)))"};
  return spec;
}

// The state moves a little each call so that nothing is hoisted out of the loop.
void run(benchmark::State& state, const afc::design::Plant& plant) {
  double x[] = {0.1, -0.2}, dx[2];
  const double u = 1.5, d = 0.3;
  afc::design::PlantInput in;
  in.u = &u;
  in.d = &d;
  for (auto _ : state) {
    plant.derivative(x, in, dx);
    benchmark::DoNotOptimize(dx);
    x[0] += 1e-9 * dx[0];
    in.t += 1e-6;
  }
}

void BM_BuiltInPendulumDerivative(benchmark::State& state) {
  const afc::design::InvertedPendulum plant({1.0, 0.1, 0.5, 9.8});
  run(state, plant);
}
BENCHMARK(BM_BuiltInPendulumDerivative);

void BM_EquationPendulumDerivative(benchmark::State& state) {
  const afc::design::EquationPlant plant(pendulum_equations());
  run(state, plant);
}
BENCHMARK(BM_EquationPendulumDerivative);

// Both threads share one const plant, as the tuner's cases can: each call takes its own
// evaluator slot (equation_plant.hpp).
void BM_EquationPendulumDerivativeShared(benchmark::State& state) {
  static const afc::design::EquationPlant plant(pendulum_equations());
  run(state, plant);
}
BENCHMARK(BM_EquationPendulumDerivativeShared)->Threads(2);

}  // namespace
