// afc design: the design step without the search, and the commented defaults config.
#include "design_command.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "afc/examples/tuning_targets.hpp"
#include "afc/io/frozen_file.hpp"
#include "config.hpp"
#include "test_support.hpp"

namespace afc::cli {
namespace {

// Each field of the defaults config has a comment line right above it (fields of one signal or
// of one policy share theirs, and are not listed here).
TEST(DesignDefaults, EveryFieldHasACommentLine) {
  const std::string text = default_tune_config();
  for (const char* key : {"format:",
                          "cart_mass:",
                          "gravity:",
                          "duration:",
                          "plant_step:",
                          "transient:",
                          "divergence_bound:",
                          "measurement_noise:",
                          "sample_time:",
                          "pole_rate:",
                          "gain_design:",
                          "lyapunov_q:",
                          "form:",
                          "inputs:",
                          "initial_consequents:",
                          "law:",
                          "learning_rate:",
                          "zeta:",
                          "radii:",
                          "clip_to_outer_radius:",
                          "switching_gain:",
                          "boundary_layer:",
                          "floor:",
                          "projection:",
                          "policy:",
                          "output_limit:",
                          "algorithm:",
                          "max_evaluations:",
                          "max_seconds:",
                          "initial_step:",
                          "ise_weight:",
                          "effort_weight:",
                          "divergence_penalty:",
                          "max_abs_u:",
                          "max_gain_floor_fraction:",
                          "min_p_eigenvalue:",
                          "min_lmi_decay_rate:",
                          "parameters:",
                          "mass_scales:",
                          "cases:",
                          "aggregate:",
                          "cvar_alpha:",
                          "threads:"}) {
    const std::size_t at = text.find(std::string(" ") + key);
    const std::size_t at_start = text.rfind(std::string("\n") + key);
    ASSERT_TRUE(at != std::string::npos || at_start != std::string::npos) << key;
    const std::size_t key_at = at != std::string::npos ? at : at_start;
    const std::size_t line_start = text.rfind('\n', key_at);
    const std::size_t previous_start = text.rfind('\n', line_start - 1);
    const std::string before = text.substr(previous_start + 1, line_start - previous_start - 1);
    EXPECT_NE(before.find('#'), std::string::npos) << key << " has no comment line: " << before;
  }
}

// The printed config loads, and each optional field it holds is the reader's own default.
TEST(DesignDefaults, LoadsAsAValidConfigWithTheDefaults) {
  const std::string text = default_tune_config();
  TuneConfig config;
  ASSERT_NO_THROW(config = parse_tune_config(text, "defaults.yaml")) << text;
  const tuning::CostWeights cost;
  EXPECT_EQ(config.problem.weights.divergence_penalty, cost.divergence_penalty);
  EXPECT_EQ(config.problem.weights.effort, cost.effort);
  EXPECT_EQ(config.problem.weights.max_gain_floor_fraction, cost.max_gain_floor_fraction);
  EXPECT_TRUE(std::isinf(config.problem.weights.max_abs_u));
  const design::Scenario scenario;
  EXPECT_EQ(config.problem.scenario.transient, scenario.transient);
  EXPECT_EQ(config.problem.scenario.divergence_bound, scenario.divergence_bound);
  EXPECT_TRUE(config.problem.scenario.disturbances.empty());
  EXPECT_TRUE(std::isinf(config.problem.spec.base.output_limit));
  EXPECT_EQ(config.problem.spec.gain_design, design::GainDesign::kRepeatedPole);
  const tuning::SearchOptions search;
  EXPECT_EQ(config.problem.search.initial_step, search.initial_step);
  EXPECT_TRUE(std::isinf(config.problem.search.max_seconds));
  EXPECT_TRUE(config.problem.variations.empty());
  EXPECT_EQ(config.problem.threads, 1);
}

// afc design on the defaults: kappa of (s + 1)^2 = s^2 + 2 s + 1 and the P that solves
// Lambda^T P + P Lambda + Q = 0 for Lambda = [0 1; -1 -2], Q = 10 I, which is [15 5; 5 5]
// (by hand: the (1,1), (1,2), (2,2) entries give -2 p12 + 10 = 0, p11 - 2 p12 - p22 = 0,
// 2 p12 - 4 p22 + 10 = 0).
TEST(DesignCommand, FreezesTheConfiguredDesign) {
  test::ScratchDir dir("design");
  const auto config = dir.path() / "defaults.yaml";
  test::write_text(config, default_tune_config());
  const auto out = dir.path() / "out";
  const test::CommandResult r =
      test::run_afc("design '" + config.string() + "' --out '" + out.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("gains kappa"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("poles of Lambda"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lambda_min(P)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("relative residual"), std::string::npos) << r.out;

  const io::FrozenFile f = io::load_frozen_file((out / "params.afc.json").string());
  const auto& c = io::parameters<runtime::GpRobustFnnParams>(f);
  EXPECT_NEAR(c.kappa[0], 1.0, 1e-12);
  EXPECT_NEAR(c.kappa[1], 2.0, 1e-12);
  Eigen::Matrix2d p_expected;
  p_expected << 15.0, 5.0, 5.0, 5.0;
  EXPECT_LT((c.lyapunov_p - p_expected).norm(), 1e-12);
  const auto& certificate = std::get<io::Certificate>(f.certificate);
  EXPECT_NEAR(certificate.p_min_eigenvalue, 10.0 - std::sqrt(50.0), 1e-12);  // of [15 5; 5 5]
  EXPECT_LT(certificate.relative_residual, 1e-15);
  EXPECT_EQ(f.provenance.at("tool"), "afc design");

  // The frozen design replays with afc simulate (it carries the config's scenario).
  const test::CommandResult replay =
      test::run_afc("simulate '" + (out / "params.afc.json").string() + "'", dir);
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;
}

// A seed example's tune file: the paper's starting values are frozen through its target, i.e.
// the file holds exactly what target->freeze(initial_values()) gives.
TEST(DesignCommand, FreezesTheSeedExamplesPaperValues) {
  test::ScratchDir dir("design-example");
  const auto out = dir.path() / "out";
  const test::CommandResult r =
      test::run_afc("design '" + test::source_path("examples/seed003_gyroscope/tune.yaml") +
                        "' --out '" + out.string() + "'",
                    dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const io::FrozenFile f = io::load_frozen_file((out / "params.afc.json").string());
  const auto target = examples::find_tuning_example("seed003_gyroscope").make_target();
  nlohmann::json expected = io::to_json(target->freeze(target->initial_values()));
  nlohmann::json got = io::to_json(f);
  for (auto* j : {&expected, &got}) {
    j->erase("provenance");
    j->erase("scenario");
    j->erase("checksum");
  }
  EXPECT_EQ(got, expected);
  EXPECT_EQ(f.scheme, target->scheme());
}

TEST(DesignCommand, BadInputIsRefusedWithNothingWritten) {
  test::ScratchDir dir("design-bad");
  const auto config = dir.path() / "bad.yaml";
  std::string text = default_tune_config();
  const std::string find = "    zeta: 2\n";
  ASSERT_NE(text.find(find), std::string::npos) << text;
  text.replace(text.find(find), find.size(), "    zeta: 3\n");
  test::write_text(config, text);
  const auto out = dir.path() / "out";
  const test::CommandResult r =
      test::run_afc("design '" + config.string() + "' --out '" + out.string() + "'", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("controller.adaptation.zeta: must lie in [1, 2]"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const test::CommandResult none = test::run_afc("design", dir);
  EXPECT_EQ(none.exit_code, 2) << none.err;
}

}  // namespace
}  // namespace afc::cli
