// The seed examples' tune files (format afc-tune-example): each parses, names a registered
// target and states exactly that target's default settings (what bench/tuning_vs_paper runs); and
// `afc tune` on one of them, with a tiny budget, writes a frozen file that `afc verify` accepts and
// that is no worse than the paper's values (the start competes in every stage).
#include <gtest/gtest.h>

#include <set>

#include "afc/examples/tuning_targets.hpp"
#include "afc/io/atomic_file.hpp"
#include "example_tune_command.hpp"
#include "integration/test_support.hpp"

namespace afc::cli {
namespace {

const char* const kTuneFiles[] = {
    "examples/seed000_pendulum/tune-example.yaml", "examples/seed001_two_link_robot/tune.yaml",
    "examples/seed002_pendulum_alpha_sweep/tune.yaml", "examples/seed003_gyroscope/tune.yaml",
    "examples/seed004_two_link_robot/tune.yaml"};

TEST(ExampleTune, EveryTuneFileStatesItsTargetsDefaultSettings) {
  std::set<std::string> covered;
  for (const char* file : kTuneFiles) {
    const std::string path = test::source_path(file);
    const ExampleTuneConfig c = parse_example_tune_config(io::read_file(path), path);
    const tuning::TargetTuning d = examples::find_tuning_example(c.example).default_settings();
    covered.insert(c.example);
    EXPECT_TRUE(c.max_abs_u_from_paper) << file;
    ASSERT_EQ(c.settings.stages.size(), d.stages.size()) << file;
    for (std::size_t k = 0; k < d.stages.size(); ++k) {
      EXPECT_EQ(c.settings.stages[k].algorithm, d.stages[k].algorithm) << file;
      EXPECT_EQ(c.settings.stages[k].max_evaluations, d.stages[k].max_evaluations) << file;
      EXPECT_EQ(c.settings.stages[k].seed, d.stages[k].seed) << file;
      EXPECT_EQ(c.settings.stages[k].initial_step, d.stages[k].initial_step) << file;
    }
    EXPECT_EQ(c.settings.aggregation, d.aggregation) << file;
    EXPECT_EQ(c.settings.weights.ise, d.weights.ise) << file;
    EXPECT_EQ(c.settings.weights.effort, d.weights.effort) << file;
  }
  // One tune file per registered example.
  EXPECT_EQ(covered.size(), examples::tuning_examples().size());
}

TEST(ExampleTune, TinyBudgetRunWritesAVerifiedFileNoWorseThanThePaper) {
  const test::ScratchDir scratch("example-tune");
  const test::ScratchTune tune = test::tune_in_scratch(
      scratch,
      test::with_max_evaluations(
          io::read_file(test::source_path("examples/seed002_pendulum_alpha_sweep/tune.yaml")), 3));
  ASSERT_EQ(tune.result.exit_code, 0) << tune.result.err;
  const auto& out = tune.out;
  for (const char* f : {"params.afc.json", "summary.txt", "trace.csv", "trace_paper.csv",
                        "convergence.csv", "checkpoint-stage1.jsonl", "checkpoint-stage2.jsonl"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  const test::CommandResult v =
      test::run_afc("verify '" + (out / "params.afc.json").string() + "'", scratch);
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  const nlohmann::json frozen = nlohmann::json::parse(test::read_text(out / "params.afc.json"));
  EXPECT_EQ(frozen.at("scheme"), "hybrid_petri_fnn");
  const double paper = frozen.at("provenance").at("paper_cost").get<double>();
  const double tuned = frozen.at("provenance").at("tuned_cost").get<double>();
  EXPECT_LE(tuned, paper);
}

TEST(ExampleTune, BadExampleFilesAreRefusedWithTheField) {
  EXPECT_THROW(parse_example_tune_config("format: afc-tune-example\nversion: 1\nexample: nope\n"
                                         "tuning: {optimiser: [{algorithm: LN_BOBYQA, "
                                         "max_evaluations: 3}], cost: {ise_weight: 1}}\n",
                                         "x.yaml"),
               io::InputError);
  try {
    parse_example_tune_config(
        "format: afc-tune-example\nversion: 1\nexample: seed002_pendulum\n"
        "tuning: {optimiser: [{algorithm: LD_LBFGS, max_evaluations: 3}], "
        "cost: {ise_weight: 1}}\n",
        "x.yaml");
    FAIL() << "expected an error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tuning.optimiser"), std::string::npos) << e.what();
  }
  // A misspelt stage algorithm is answered with the registry's closest derivative-free names.
  try {
    parse_example_tune_config(
        "format: afc-tune-example\nversion: 1\nexample: seed002_pendulum\n"
        "tuning: {optimiser: [{algorithm: ln_sbplx_, max_evaluations: 3}], "
        "cost: {ise_weight: 1}}\n",
        "x.yaml");
    FAIL() << "expected an error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'ln_sbplx_' is not a derivative-free NLopt algorithm "
                                         "this command runs (closest: LN_SBPLX"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("; see afc list)"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(is_example_tune_config("# c\nformat: afc-tune-example\n"));
  EXPECT_FALSE(is_example_tune_config("format: afc-tune\n"));
}

}  // namespace
}  // namespace afc::cli
