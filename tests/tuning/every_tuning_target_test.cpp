// Properties every registered tuning example (afc/examples/tuning_targets.hpp) must have, checked
// on each: the paper's values lie in the box and case 0 is the paper's scenario, bad values and
// case indices are refused, the frozen paper controller round-trips through the loader, every
// corner of the box is a controller or a clean refusal, and every case's cost is reproducible run
// to run and does not depend on the thread count. The paper-run reproductions of each example are
// in tuning_targets_test.cpp and seed_targets_000_003_004_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "afc/examples/tuning_targets.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/tuning/target.hpp"

namespace {

using afc::examples::find_tuning_example;

std::vector<std::string> example_names() {
  std::vector<std::string> names;
  for (const afc::examples::TuningExample& e : afc::examples::tuning_examples())
    names.push_back(e.name);
  return names;
}

class EveryTuningTarget : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<afc::tuning::TuningTarget> make() const {
    return find_tuning_example(GetParam()).make_target();
  }
  afc::tuning::TargetTuning settings(int threads) const {
    afc::tuning::TargetTuning s = find_tuning_example(GetParam()).default_settings();
    s.threads = threads;
    return s;
  }
};

TEST(EveryTuningTargetRegistry, HoldsOneExamplePerSeedPaper) {
  EXPECT_EQ(example_names(), (std::vector<std::string>{"seed000_pendulum", "seed001_two_link_robot",
                                                       "seed002_pendulum", "seed003_gyroscope",
                                                       "seed004_two_link_robot"}));
  EXPECT_THROW(find_tuning_example("seed999"), std::invalid_argument);
}

TEST_P(EveryTuningTarget, PaperValuesLieInsideTheBoxAndCaseZeroIsThePapers) {
  const auto target = make();
  EXPECT_EQ(target->name(), GetParam());
  const auto parameters = target->parameters();
  const auto values = target->initial_values();
  ASSERT_EQ(values.size(), parameters.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(parameters[i].validate(), "") << parameters[i].name;
    EXPECT_GE(values[i], parameters[i].lower) << parameters[i].name;
    EXPECT_LE(values[i], parameters[i].upper) << parameters[i].name;
  }
  const auto names = target->case_names();
  EXPECT_GE(names.size(), 6u);
  EXPECT_LE(names.size(), 8u);
  EXPECT_EQ(names[0].rfind("paper", 0), 0u) << names[0];
}

TEST_P(EveryTuningTarget, BadCaseIndicesAndValuesAreRefused) {
  const auto target = make();
  const auto values = target->initial_values();
  EXPECT_THROW(target->run_case(values, target->case_names().size(), false), std::invalid_argument);
  const std::vector<double> short_values(values.begin(), values.end() - 1);
  EXPECT_THROW(target->run_case(short_values, 0, false), std::invalid_argument);
  EXPECT_THROW(target->freeze(short_values), std::invalid_argument);
  std::vector<double> nan_values = values;
  nan_values[0] = std::nan("");
  EXPECT_THROW(target->run_case(nan_values, 0, false), std::invalid_argument);
  EXPECT_THROW(target->freeze(nan_values), std::invalid_argument);
}

TEST_P(EveryTuningTarget, FrozenPaperControllerRoundTripsThroughParse) {
  const auto target = make();
  const afc::io::FrozenFile frozen = target->freeze(target->initial_values());
  EXPECT_EQ(frozen.scheme, target->scheme());
  EXPECT_EQ(frozen.provenance.at("tuning_target"), GetParam());
  const std::string text = afc::io::serialise(frozen);
  const afc::io::FrozenFile parsed = afc::io::parse(text, "frozen");
  EXPECT_EQ(parsed.scheme, frozen.scheme);
  EXPECT_EQ(afc::io::serialise(parsed), text);
}

// The heaviest sweep of the suite (2^n nominal runs): scripts/run-sanitizers.sh leaves it out by
// its name (EveryCornerOfTheBox).
TEST_P(EveryTuningTarget, EveryCornerOfTheBoxIsAControllerOrACleanRefusal) {
  const auto target = make();
  const auto parameters = target->parameters();
  const afc::tuning::TargetTuning one_thread = settings(1);
  const std::size_t dims = parameters.size();
  ASSERT_LE(dims, 10u);
  const unsigned corners = 1u << dims;
  std::vector<afc::tuning::TargetEvaluation> results(corners);
  std::vector<std::vector<double>> points(corners, std::vector<double>(dims));
  for (unsigned c = 0; c < corners; ++c) {
    for (std::size_t i = 0; i < dims; ++i)
      points[c][i] = (c >> i) & 1u ? parameters[i].upper : parameters[i].lower;
  }
  // Two workers (targets are safe to call concurrently), each its share of the corners.
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < 2; ++w) {
    pool.emplace_back([&, w] {
      for (unsigned c = w; c < corners; c += 2)
        results[c] = afc::tuning::evaluate_target(*target, one_thread, points[c], true);
    });
  }
  for (auto& t : pool)
    t.join();
  unsigned valid = 0;
  for (unsigned c = 0; c < corners; ++c) {
    const afc::tuning::TargetEvaluation& e = results[c];
    ASSERT_TRUE(std::isfinite(e.cost)) << "corner " << c;
    if (!e.valid) {
      EXPECT_FALSE(e.failure.empty()) << "corner " << c;
      continue;
    }
    ++valid;
    EXPECT_TRUE(std::isfinite(e.runs[0].metrics.ise) || e.runs[0].metrics.diverged)
        << "corner " << c;
    // A valid controller freezes into a file the loader accepts (certificate recomputed).
    EXPECT_NO_THROW(afc::io::parse(afc::io::serialise(target->freeze(points[c])), "corner"))
        << "corner " << c;
  }
  // The parametrisations make every corner a controller (divergence is priced, not refused).
  EXPECT_EQ(valid, corners);
}

// At the paper's values and at a point between them and the centre of the box: an evaluation on
// 2 threads and one on 1 thread give the same cost of every case, bit for bit.
TEST_P(EveryTuningTarget, CaseCostsAreReproducibleAndIndependentOfTheThreadCount) {
  const auto target = make();
  const auto parameters = target->parameters();
  std::vector<double> between = target->initial_values();
  for (std::size_t i = 0; i < between.size(); ++i)
    between[i] = parameters[i].from_unit(0.5 * (parameters[i].to_unit(between[i]) + 0.5));
  for (const std::vector<double>& values : {target->initial_values(), between}) {
    // Two threads against one, case by case: a two-thread run that depended on scheduling would
    // differ from the serial one (a second two-thread run, dropped to save a full evaluation of
    // every case, checked nothing this does not).
    const auto a = afc::tuning::evaluate_target(*target, settings(2), values, false);
    const auto b = afc::tuning::evaluate_target(*target, settings(1), values, false);
    ASSERT_TRUE(a.valid) << a.failure;
    ASSERT_TRUE(b.valid) << b.failure;
    EXPECT_EQ(a.cost, b.cost);
    ASSERT_EQ(a.case_costs.size(), target->case_names().size());
    for (std::size_t k = 0; k < a.case_costs.size(); ++k) {
      EXPECT_EQ(a.case_costs[k], b.case_costs[k]) << "case " << k;
      EXPECT_EQ(a.runs[k].metrics.ise, b.runs[k].metrics.ise) << "case " << k;
      EXPECT_EQ(a.runs[k].metrics.max_abs_u, b.runs[k].metrics.max_abs_u) << "case " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SeedExamples, EveryTuningTarget, ::testing::ValuesIn(example_names()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           return param.param;
                         });

}  // namespace
