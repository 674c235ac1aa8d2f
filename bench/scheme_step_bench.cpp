// step() latency of every scheme at the sizes of the papers' examples (docs/performance.md). The
// parameter sets are examples/include/afc/examples/paper_parameters.hpp, so the benchmark measures
// exactly the controllers the closed-loop tests check.
#include <benchmark/benchmark.h>

#include <cmath>

#include "afc/runtime/schemes/feedback_linearisation.hpp"
#include "afc/runtime/schemes/pd_control.hpp"
#include "afc/examples/paper_parameters.hpp"

namespace {

using namespace afc;

// A slowly varying measurement, so that every step sees a new input (no caching effects).
double wave(long k, double amplitude) {
  return amplitude * std::sin(1e-3 * static_cast<double>(k));
}

template <typename Controller>
void run_mimo(benchmark::State& state, Controller& c, double* x, const double* r, double base) {
  double u[2];
  long k = 0;
  for (auto _ : state) {
    x[0] = base + wave(k++, 0.05);
    c.step(x, r, u);
    benchmark::DoNotOptimize(u[0]);
  }
}

// Seed 000, 3 x 3 x 2 rules (the small smooth set); the pendulum's 125-rule case is in
// runtime_bench (BM_GpRobustFnnStep/5).
void BM_Seed000GpRobustFnn(benchmark::State& state) {
  runtime::GpRobustFnnController<double> c(examples::seed000_smooth_params());
  double x[2] = {0.1, 0.0};
  const double r[3] = {0.0, 0.1, 0.0};
  long k = 0;
  for (auto _ : state) {
    x[0] = 0.1 + wave(k++, 0.05);
    benchmark::DoNotOptimize(c.step(x, r));
  }
  state.counters["rules"] = 18;
}
BENCHMARK(BM_Seed000GpRobustFnn);

// Seed 001 Ex. 2: two links, f_i over 27 rules (two 2-D pairs + the other input), g_i over 9.
void BM_Seed001ObserverIt2Fnn(benchmark::State& state) {
  runtime::ObserverIt2FnnController<double> c(examples::seed001_example2_params());
  double x[4] = {0.1, 0.0, -0.1, 0.0};
  const double r[6] = {0, 1, 0, 0, 1, 0};
  run_mimo(state, c, x, r, 0.1);
  state.counters["rules"] = 2 * (27 + 9);
}
BENCHMARK(BM_Seed001ObserverIt2Fnn);

// Seed 002 case 1: one output, 5 x 5 rules, tokens on.
void BM_Seed002HybridPetriFnn(benchmark::State& state) {
  runtime::HybridPetriFnnController<double> c(examples::seed002_case1_params(0.3));
  double x[2] = {0.2, 0.0};
  const double r[3] = {0.1, 0.05, -0.1};
  run_mimo(state, c, x, r, 0.1);
  state.counters["rules"] = 25;
}
BENCHMARK(BM_Seed002HybridPetriFnn);

// Seed 003 without (54) and with (55) the fuzzy-neural part (125 rules, 375 weights, P1 375^2).
void BM_Seed003HInfinity(benchmark::State& state) {
  runtime::HInfinityTrackingParams p;
  p.sample_time = 1e-3;
  if (state.range(0) > 0)
    p.fuzzy_neural =
        examples::seed003_fuzzy_neural(state.range(0) == 1 ? runtime::FuzzyNeuralLaw::kComposite
                                                       : runtime::FuzzyNeuralLaw::kGradient);
  runtime::HInfinityTrackingController c(p);
  double x[3] = {0.0, 0.0, 0.9};
  const double r[1] = {125.0};
  run_mimo(state, c, x, r, 0.0);
  state.counters["weights"] = state.range(0) > 0 ? 375 : 0;
}
BENCHMARK(BM_Seed003HInfinity)->Arg(0)->Arg(1)->Arg(2);

// Seed 004: two outputs, 81 rules, theta_f (81 x 2) and theta_g (81 x 4).
void BM_Seed004MimoRegularisedFuzzy(benchmark::State& state) {
  runtime::MimoRegularisedFuzzyController<double> c(examples::seed004_params(150.0));
  double x[4] = {0.5, 0.0, 0.25, 0.0};
  const double r[6] = {0, 1, 0, 0, 1, 0};
  run_mimo(state, c, x, r, 0.5);
  state.counters["rules"] = 81;
}
BENCHMARK(BM_Seed004MimoRegularisedFuzzy);

struct DiagonalModel {
  void drift(const double* x, double* f) const { f[0] = -x[0], f[1] = -x[2]; }
  void input_gain(const double*, double* g) const { g[0] = 2, g[1] = 0.5, g[2] = 0.1, g[3] = 1; }
};

void BM_BaselineFeedbackLinearisation(benchmark::State& state) {
  runtime::FeedbackLinearisation<DiagonalModel> c(DiagonalModel{}, Eigen::Vector2d(25, 25),
                                                  Eigen::Vector2d(15, 15));
  double x[4] = {0.5, 0.0, 0.25, 0.0};
  const double r[6] = {0, 1, 0, 0, 1, 0};
  run_mimo(state, c, x, r, 0.5);
}
BENCHMARK(BM_BaselineFeedbackLinearisation);

void BM_BaselinePd(benchmark::State& state) {
  runtime::PdController<> c(Eigen::Vector2d(50, 50), Eigen::Vector2d(10, 10));
  double x[4] = {0.5, 0.0, 0.25, 0.0};
  const double r[6] = {0, 1, 0, 0, 1, 0};
  run_mimo(state, c, x, r, 0.5);
}
BENCHMARK(BM_BaselinePd);

}  // namespace
