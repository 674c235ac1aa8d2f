// afc simulate on seed examples' frozen files (any scheme), and afc report on a tune directory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "afc/io/atomic_file.hpp"
#include "afc/io/frozen_file.hpp"
#include "commands.hpp"
#include "integration/test_support.hpp"

namespace afc {
namespace {

// Tunes seed 002's example with 3 evaluations per stage into DIR/out.
std::filesystem::path tiny_example_tune(const test::ScratchDir& scratch) {
  const test::ScratchTune tune = test::tune_in_scratch(
      scratch,
      test::with_max_evaluations(
          io::read_file(test::source_path("examples/seed002_pendulum_alpha_sweep/tune.yaml")), 3));
  EXPECT_EQ(tune.result.exit_code, 0) << tune.result.err;
  return tune.out;
}

double printed_cost(const std::string& out) {
  std::smatch m;
  EXPECT_TRUE(std::regex_search(out, m, std::regex("cost: ([-+0-9.eE]+)"))) << out;
  return m.empty() ? -1.0 : std::strtod(m[1].str().c_str(), nullptr);
}

TEST(ExampleReplay, SimulateReproducesTheTunedCaseZeroCostExactly) {
  const test::ScratchDir scratch("example-replay");
  const auto out = tiny_example_tune(scratch);
  const auto params = out / "params.afc.json";
  const test::CommandResult r = test::run_afc("simulate '" + params.string() + "'", scratch);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("scheme hybrid_petri_fnn, example seed002_pendulum"), std::string::npos)
      << r.out;
  const nlohmann::json frozen = nlohmann::json::parse(test::read_text(params));
  const double tuned_case0 = frozen.at("provenance").at("tuned_case_costs").at(0).get<double>();
  // 17 significant digits are printed, so the replay's cost reads back as the same double.
  EXPECT_EQ(printed_cost(r.out), tuned_case0);

  // Every metric of the run is printed, with the value design::simulate computes for the same
  // replay in this process; hybrid_petri_fnn has a state estimate, so the observer error too.
  const cli::Replay replay = cli::replay_frozen_file(params.string(), false);
  const design::Metrics& m = replay.result.metrics;
  ASSERT_GT(m.observer_samples, 0);
  EXPECT_GT(m.max_observer_error, 0.0);
  const struct {
    const char* name;
    double value;
  } printed[] = {{"ise", m.ise},
                 {"iae", m.iae},
                 {"itae", m.itae},
                 {"rms_error", m.rms_error},
                 {"max_error_after_transient", m.max_error_after_transient},
                 {"max_abs_u", m.max_abs_u},
                 {"control_energy", m.control_energy},
                 {"rms_u", m.rms_u},
                 {"u_total_variation", m.u_total_variation},
                 {"simulated_time", m.simulated_time},
                 {"controller_samples", static_cast<double>(m.controller_samples)},
                 {"fault_samples", static_cast<double>(m.fault_samples)},
                 {"gain_floor_samples", static_cast<double>(m.gain_floor_samples)},
                 {"saturated_samples", static_cast<double>(m.saturated_samples)},
                 {"saturation_fraction", m.saturation_fraction},
                 {"observer_samples", static_cast<double>(m.observer_samples)},
                 {"max_observer_error", m.max_observer_error},
                 {"rms_observer_error", m.rms_observer_error}};
  for (const auto& metric : printed) {
    std::smatch found;
    ASSERT_TRUE(std::regex_search(
        r.out, found, std::regex(std::string("\\n  ") + metric.name + ": ([-+0-9.eEinfa]+)\\n")))
        << metric.name << " not in\n"
        << r.out;
    EXPECT_EQ(std::strtod(found[1].str().c_str(), nullptr), metric.value) << metric.name;
  }
}

TEST(ExampleReplay, ValuesThatDoNotGiveTheFilesControllerAreRefused) {
  const test::ScratchDir scratch("example-replay-edited");
  const auto out = tiny_example_tune(scratch);
  io::FrozenFile frozen = io::load_frozen_file((out / "params.afc.json").string());
  // A consistent file (valid checksum) whose recorded values are not those of its controller.
  frozen.provenance["tuned_values"]["rho"] = 77.0;
  const auto edited = scratch.path() / "edited.afc.json";
  io::write_file_atomically(edited.string(), io::serialise(frozen));
  const test::CommandResult r = test::run_afc("simulate '" + edited.string() + "'", scratch);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("provenance.tuned_values"), std::string::npos) << r.err;
}

TEST(ExampleReplay, DesignedFileOfAnotherSchemeReplays) {
  const test::ScratchDir scratch("example-replay-design");
  const auto out = scratch.path() / "design";
  const test::CommandResult d =
      test::run_afc("design '" + test::source_path("examples/seed004_two_link_robot/tune.yaml") +
                        "' --out '" + out.string() + "'",
                    scratch);
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const test::CommandResult r =
      test::run_afc("simulate '" + (out / "params.afc.json").string() + "'", scratch);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("scheme mimo_regularised_fuzzy"), std::string::npos) << r.out;
  // The paper's controller at u_M = 150 uses all of it on case 0 (docs/tuning-results.md).
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("max_abs_u: ([-+0-9.eE]+)"))) << r.out;
  const double max_u = std::strtod(m[1].str().c_str(), nullptr);
  EXPECT_LE(max_u, 150.0);
  EXPECT_GT(max_u, 149.0);
  // mimo_regularised_fuzzy has no state estimate: no observer error is printed.
  EXPECT_EQ(r.out.find("observer"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n  saturation_fraction: "), std::string::npos) << r.out;
}

TEST(ReportCommand, RedrawsTheReportOfATuneDirectoryAndRefusesOtherDirectories) {
  const test::ScratchDir scratch("report-command");
  const auto out = tiny_example_tune(scratch);
  const auto page_dir = scratch.path() / "page";
  const test::CommandResult r =
      test::run_afc("report '" + out.string() + "' --out '" + page_dir.string() + "'", scratch);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* figure : {"tracking", "error", "control", "parameters", "convergence"}) {
    EXPECT_TRUE(std::filesystem::exists(page_dir / (std::string(figure) + ".svg"))) << figure;
  }
  const std::string page = test::read_text(page_dir / "report.html");
  EXPECT_NE(page.find("seed002_pendulum"), std::string::npos);

  // A directory without a tune run's files: exit 2, the missing file named, nothing written.
  const auto empty = scratch.path() / "empty";
  std::filesystem::create_directories(empty);
  const test::CommandResult bad = test::run_afc("report '" + empty.string() + "'", scratch);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("params.afc.json"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(empty / "report.html"));
}

TEST(VerifyCommand, PrintsTheLmiMarginOfTheFilesOwnP) {
  // Seed 000 Example 2's design (the printed defaults): kappa = (1, 2), Q = 10 I, P = [15 5; 5 5].
  // W = -(Lambda^T P + P Lambda) = 10 I, so alpha = 5 / lambda_max(P) = 5 / (10 + sqrt 50)
  // = 1 - 1/sqrt 2.
  const test::ScratchDir scratch("verify-margin");
  const test::CommandResult defaults = test::run_afc("design --print-defaults", scratch);
  ASSERT_EQ(defaults.exit_code, 0) << defaults.err;
  const auto config = scratch.path() / "tune.yaml";
  test::write_text(config, defaults.out);
  const auto out = scratch.path() / "design";
  const test::CommandResult d =
      test::run_afc("design '" + config.string() + "' --out '" + out.string() + "'", scratch);
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const test::CommandResult v =
      test::run_afc("verify '" + (out / "params.afc.json").string() + "'", scratch);
  ASSERT_EQ(v.exit_code, 0) << v.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(v.out, m, std::regex("holds up to alpha = ([-+0-9.eE]+)")))
      << v.out;
  EXPECT_NEAR(std::strtod(m[1].str().c_str(), nullptr), 1.0 - 1.0 / std::sqrt(2.0), 1e-9);
}

}  // namespace
}  // namespace afc
