// CSDP solve time of the control LMIs against problem size (docs/performance.md).
#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "afc/lmi/control_lmis.hpp"

namespace {

Eigen::MatrixXd stable_matrix(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      a(i, j) = normal(rng) / std::sqrt(n);
  return a - (Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues().real().maxCoeff() + 0.5) *
                 Eigen::MatrixXd::Identity(n, n);
}

void BM_LyapunovLmi(benchmark::State& state) {
  const Eigen::MatrixXd a = stable_matrix(static_cast<int>(state.range(0)), 3);
  for (auto _ : state)
    benchmark::DoNotOptimize(afc::lmi::min_trace_lyapunov(a).solution.objective);
  state.counters["variables"] = static_cast<double>(state.range(0) * (state.range(0) + 1) / 2);
}
BENCHMARK(BM_LyapunovLmi)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Arg(24)->Unit(benchmark::kMillisecond);

void BM_PdcSynthesis(benchmark::State& state) {
  const int rules = static_cast<int>(state.range(0)), n = 4;
  std::vector<Eigen::MatrixXd> a, b;
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  for (int i = 0; i < rules; ++i) {
    Eigen::MatrixXd ai(n, n), bi(n, 1);
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c)
        ai(r, c) = 0.5 * normal(rng);
      bi(r, 0) = normal(rng);
    }
    a.push_back(ai);
    b.push_back(bi);
  }
  for (auto _ : state)
    benchmark::DoNotOptimize(afc::lmi::pdc_synthesis(a, b).certified);
}
BENCHMARK(BM_PdcSynthesis)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

}  // namespace
