// Multi-scenario tuning: aggregation, and results that do not depend on the thread count.
#include <gtest/gtest.h>

#include <algorithm>

#include "config.hpp"
#include "test_support.hpp"

namespace afc::cli {
namespace {

TEST(ScenarioSet, AggregatesAsDefined) {
  const std::vector<double> costs = {3.0, 10.0, 1.0, 6.0};
  EXPECT_DOUBLE_EQ(tuning::aggregate_costs(costs, tuning::Aggregation::kMean, 0.25), 5.0);
  EXPECT_DOUBLE_EQ(tuning::aggregate_costs(costs, tuning::Aggregation::kWorst, 0.25), 10.0);
  EXPECT_DOUBLE_EQ(tuning::aggregate_costs(costs, tuning::Aggregation::kCvar, 0.25),
                   10.0);  // worst 1 of 4
  EXPECT_DOUBLE_EQ(tuning::aggregate_costs(costs, tuning::Aggregation::kCvar, 0.5),
                   8.0);  // worst 2 of 4
  EXPECT_DOUBLE_EQ(tuning::aggregate_costs(costs, tuning::Aggregation::kCvar, 1.0), 5.0);  // = mean
}

TEST(ScenarioSet, SameResultWithOneAndTwoThreads) {
  test::ScratchDir dir("scenarios");
  std::string text = test::read_text(test::source_path("tests/data/quick_tune.yaml"));
  text += "  scenarios:\n    mass_scales: [0.8, 1.2]\n    aggregate: worst\n    threads: 1\n";
  const auto path = (dir.path() / "tune.yaml").string();
  test::write_text(path, text);
  TuneConfig config = load_tune_config(path);
  ASSERT_EQ(config.problem.variations.size(), 2u);
  const tuning::TuningOutcome one = tuning::tune(config.problem);
  config.problem.threads = 2;
  const tuning::TuningOutcome two = tuning::tune(config.problem);
  EXPECT_EQ(one.best_values, two.best_values);
  EXPECT_EQ(one.best.cost, two.best.cost);
  EXPECT_EQ(one.best.case_costs, two.best.case_costs);
  ASSERT_EQ(one.best.case_costs.size(), 3u);
  // worst-case aggregation: the cost is the largest case cost, and the nominal one is among them.
  EXPECT_EQ(one.best.cost,
            *std::max_element(one.best.case_costs.begin(), one.best.case_costs.end()));
  EXPECT_EQ(one.best.nominal_cost, one.best.case_costs[0]);
}

// The LMI margin as a constraint: the error dynamics of quick_tune.yaml have a double pole at
// -pole_rate = -1, so an LMI decay certificate exists for every rate below 1 and for none above.
TEST(CostConstraints, LmiDecayMarginRulesOutSlowErrorDynamics) {
  const TuneConfig config = load_tune_config(test::source_path("tests/data/quick_tune.yaml"));
  tuning::TuningProblem problem = config.problem;
  const std::vector<double> start = {1.0, 20.0, 10.0, 0.0, 10.0};
  ASSERT_EQ(problem.parameters[0].name, "pole_rate");
  const tuning::Evaluation free = tuning::evaluate(problem, start);
  ASSERT_TRUE(free.valid);
  problem.weights.min_lmi_decay_rate = 0.9;
  EXPECT_EQ(tuning::evaluate(problem, start).cost, free.cost);
  problem.weights.min_lmi_decay_rate = 1.2;
  const tuning::Evaluation slow = tuning::evaluate(problem, start);
  EXPECT_GE(slow.cost, 0.5 * problem.weights.divergence_penalty);
  EXPECT_LT(slow.cost, problem.weights.divergence_penalty);  // behind feasible, ahead of diverged
  // A faster pole meets it again.
  std::vector<double> faster = start;
  faster[0] = 1.5;
  EXPECT_LT(tuning::evaluate(problem, faster).cost, 0.5 * problem.weights.divergence_penalty);
}

}  // namespace
}  // namespace afc::cli

namespace afc::cli {
namespace {

TEST(CostConstraints, ViolationsRankBetweenFeasibleAndDivergedRuns) {
  design::Scenario s;
  s.duration = 10.0;
  s.sample_time = 1e-3;
  tuning::CostWeights w;
  w.ise = 1.0;
  w.max_abs_u = 50.0;
  w.max_gain_floor_fraction = 0.01;
  design::Metrics ok;
  ok.ise = 2.0;
  ok.simulated_time = 10.0;
  ok.max_abs_u = 40.0;
  const double feasible = tuning::price(ok, s, w);
  EXPECT_EQ(feasible, 2.0);
  design::Metrics loud = ok, louder = ok, floored = ok, diverged = ok;
  loud.max_abs_u = 60.0;
  louder.max_abs_u = 200.0;
  floored.gain_floor_samples = 5000;  // half of the 10 000 samples
  diverged.diverged = true;
  diverged.simulated_time = 9.99;
  const double a = tuning::price(loud, s, w), b = tuning::price(louder, s, w),
               c = tuning::price(floored, s, w);
  const double d = tuning::price(diverged, s, w);
  EXPECT_GT(a, 0.5 * w.divergence_penalty);
  EXPECT_LT(a, b);  // a larger violation costs more
  EXPECT_LT(b, w.divergence_penalty);
  EXPECT_LT(c, w.divergence_penalty);
  EXPECT_GT(d, w.divergence_penalty);  // diverging is worse than any violation
}

}  // namespace
}  // namespace afc::cli

namespace afc::cli {
namespace {

TEST(CostConstraints, CertificateMarginRulesOutWeakCandidates) {
  test::ScratchDir dir("margin");
  const TuneConfig config = load_tune_config(test::source_path("tests/data/quick_tune.yaml"));
  tuning::TuningProblem problem = config.problem;
  const std::vector<double> start = {1.0, 20.0, 10.0, 0.0, 10.0};  // the config's own values
  const tuning::Evaluation free = tuning::evaluate(problem, start);
  ASSERT_TRUE(free.valid);
  const double margin = free.design.certificate.p_min_eigenvalue;
  problem.weights.min_p_eigenvalue = 0.5 * margin;
  EXPECT_EQ(tuning::evaluate(problem, start).cost, free.cost);  // satisfied: unchanged
  problem.weights.min_p_eigenvalue = 2.0 * margin;
  const tuning::Evaluation weak = tuning::evaluate(problem, start);
  EXPECT_GE(weak.cost, 0.5 * problem.weights.divergence_penalty);
  EXPECT_EQ(weak.nominal_cost, free.nominal_cost);  // the replayable price is the run's own
}

}  // namespace
}  // namespace afc::cli
