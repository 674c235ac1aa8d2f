// Closed-loop throughput of every reproduction (the papers' examples as `afc reproduce` runs them,
// traces included): wall time per run and plant steps simulated per second. docs/performance.md.
#include <benchmark/benchmark.h>

#include <nlohmann/json.hpp>

#include "afc/examples/reproduction.hpp"

namespace {

void BM_Reproduction(benchmark::State& state, const afc::examples::Reproduction* r) {
  const nlohmann::json empty = nlohmann::json::object();
  const afc::io::JsonField options(empty, "bench", "options");
  double steps = 0.0;
  for (auto _ : state) {
    const afc::examples::ReproductionResult result = r->run(options);
    steps = 0.0;
    for (const auto& run : result.runs) {
      steps += run.metrics.simulated_time;  // seconds of closed loop simulated
      benchmark::DoNotOptimize(run.trace.rows.size());
    }
  }
  // Seconds of closed loop simulated per run, and per wall-clock second.
  state.counters["sim_s"] = steps;
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate);
}

const int kRegistered = [] {
  for (const auto& r : afc::examples::reproductions()) {
    benchmark::RegisterBenchmark(("BM_Reproduction/" + r.name).c_str(), BM_Reproduction, &r)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  return 0;
}();

}  // namespace
