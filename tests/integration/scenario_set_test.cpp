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

}  // namespace
}  // namespace afc::cli
