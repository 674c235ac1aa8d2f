// The whole pipeline: config -> design -> simulate -> NLopt -> frozen file -> runtime replay.
#include <gtest/gtest.h>

#include <sstream>

#include "commands.hpp"
#include "test_support.hpp"

namespace afc::cli {
namespace {

TEST(TuneReplay, ReplayOfTheFrozenFileReproducesTheTunedRunExactly) {
  test::ScratchDir dir("replay");
  std::ostringstream log;
  const TuneRun run = tune_to_directory(test::source_path("tests/data/quick_tune.yaml"),
                                        dir.path().string(), log, /*plots=*/true);
  for (const char* name : {"params.afc.json", "trace.csv", "convergence.csv", "summary.txt"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / name)) << name;
  }
  for (const char* name : {"tracking.png", "error.png", "control.png", "parameters.png"}) {
    EXPECT_EQ(test::read_text(dir.path() / name).substr(0, 4), "\x89PNG") << name;
  }
  EXPECT_LE(run.outcome.best.cost, run.outcome.initial.cost);
  EXPECT_EQ(run.outcome.search.evaluations, 8);

  const Replay replay = replay_frozen_file(run.params_path, /*record_trace=*/true);
  const design::Metrics& tuned = run.outcome.best.metrics;
  const design::Metrics& replayed = replay.result.metrics;
  EXPECT_EQ(replayed.ise, tuned.ise);
  EXPECT_EQ(replayed.iae, tuned.iae);
  EXPECT_EQ(replayed.max_error_after_transient, tuned.max_error_after_transient);
  EXPECT_EQ(replayed.max_abs_u, tuned.max_abs_u);
  EXPECT_EQ(replayed.control_energy, tuned.control_energy);
  EXPECT_EQ(replayed.max_parameter_norms, tuned.max_parameter_norms);
  EXPECT_EQ(replay.cost, run.outcome.best.nominal_cost);
  EXPECT_EQ(run.outcome.best.cost, run.outcome.best.nominal_cost);  // a single case
  EXPECT_EQ(replay.result.trace.to_csv(), test::read_text(dir.path() / "trace.csv"));

  // The certificate travelled with the controller and is sound.
  const auto& certificate = std::get<io::Certificate>(replay.frozen.certificate);
  EXPECT_LT(certificate.relative_residual, 1e-14);
  EXPECT_GT(certificate.p_min_eigenvalue, 0.0);
  EXPECT_LT(certificate.lambda_max_real_part, 0.0);
}

TEST(TuneReplay, EditingOneDigitMakesLoadingFailOnTheChecksum) {
  test::ScratchDir dir("digit");
  std::ostringstream log;
  const TuneRun run =
      tune_to_directory(test::source_path("tests/data/quick_tune.yaml"), dir.path().string(), log);
  const test::CommandResult sound = test::run_afc("verify '" + run.params_path + "'", dir);
  EXPECT_EQ(sound.exit_code, 0) << sound.err;
  EXPECT_NE(sound.out.find(": ok"), std::string::npos);
  EXPECT_NE(sound.out.find("certificate (recomputed)"), std::string::npos);
  std::string text = test::read_text(run.params_path);
  const std::size_t at = text.find("\"switching_gain\": ");
  ASSERT_NE(at, std::string::npos);
  std::size_t digit = text.find_first_of("0123456789", at + 18);
  text[digit] = text[digit] == '9' ? '8' : static_cast<char>(text[digit] + 1);
  test::write_text(run.params_path, text);

  const test::CommandResult r = test::run_afc("simulate '" + run.params_path + "'", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: " + run.params_path + ": checksum: mismatch"), std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty());
  const test::CommandResult verify = test::run_afc("verify '" + run.params_path + "'", dir);
  EXPECT_EQ(verify.exit_code, 2);
  EXPECT_NE(verify.err.find("checksum: mismatch"), std::string::npos) << verify.err;
}

TEST(TuneReplay, DefaultExampleThroughTheBinaryAsReadmeRunsIt) {
  // The README's main job, end to end through the command line: tune the seed-000 pendulum,
  // then replay the frozen file; the replay prints exactly the tuned run's metrics.
  test::ScratchDir dir("demo");
  const std::string out = (dir.path() / "out").string();
  const test::CommandResult tune = test::run_afc(
      "tune '" + test::source_path("examples/seed000_pendulum/tune.yaml") + "' --out '" + out + "'",
      dir);
  ASSERT_EQ(tune.exit_code, 0) << tune.err;
  const test::CommandResult sim = test::run_afc("simulate '" + out + "/params.afc.json'", dir);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const std::string summary = test::read_text(out + "/summary.txt");
  const std::string marker = "tuned configuration (nominal case):\n";
  const std::string tuned_block = summary.substr(summary.find(marker) + marker.size());
  const std::string replay_block = sim.out.substr(sim.out.find('\n') + 1);
  EXPECT_EQ(replay_block, tuned_block);
}

}  // namespace
}  // namespace afc::cli
