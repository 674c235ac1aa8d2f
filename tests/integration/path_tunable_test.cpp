// Tunables named by their config path: any numeric field of the controller section.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "afc/io/atomic_file.hpp"
#include "afc/io/input_error.hpp"
#include "afc/tuning/gp_robust_fnn_tuning.hpp"
#include "config.hpp"
#include "integration/test_support.hpp"

namespace afc {
namespace {

std::string quick_tune() {
  return io::read_file(test::source_path("tests/data/quick_tune.yaml"));
}

std::string with_replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos)
    text.replace(at, from.size(), to);
  return text;
}

TEST(PathTunables, NamingAFieldByItsPathTunesExactlyAsItsShortName) {
  // learning_rate and pole_rate are reachable both ways: the two searches must agree bit for bit.
  const std::string named = quick_tune();
  std::string by_path =
      with_replaced(named, "{name: learning_rate,", "{name: controller.adaptation.learning_rate,");
  by_path =
      with_replaced(by_path, "{name: pole_rate,", "{name: controller.error_dynamics.pole_rate,");
  const cli::TuneConfig a = cli::parse_tune_config(named, "named.yaml");
  const cli::TuneConfig b = cli::parse_tune_config(by_path, "by_path.yaml");
  const tuning::TuningOutcome x = tuning::tune(a.problem), y = tuning::tune(b.problem);
  EXPECT_EQ(x.initial.cost, y.initial.cost);
  EXPECT_EQ(x.best.cost, y.best.cost);
  EXPECT_EQ(x.best_values, y.best_values);
  EXPECT_EQ(x.search.evaluations, y.search.evaluations);
}

TEST(PathTunables, AFieldWithoutAShortNameIsTunedAndLandsInTheDesign) {
  // Q(2,2) has no short name; the design solves the Lyapunov equation with the tuned value.
  const std::string text = with_replaced(
      quick_tune(), "    - {name: lyapunov_q11, min: 1.0, max: 1000.0, scale: log}",
      "    - {name: lyapunov_q11, min: 1.0, max: 1000.0, scale: log}\n"
      "    - {name: \"controller.lyapunov_q[1][1]\", min: 1.0, max: 100.0, scale: log}");
  const cli::TuneConfig config = cli::parse_tune_config(text, "q22.yaml");
  ASSERT_EQ(config.problem.parameters.back().name, "controller.lyapunov_q[1][1]");
  const tuning::TuningOutcome o = tuning::tune(config.problem);
  ASSERT_TRUE(o.best.valid) << o.best.failure;
  EXPECT_EQ(o.initial_values.back(), 10.0);
  EXPECT_EQ(o.best.design.params.lyapunov_q(1, 1), o.best_values.back());
  EXPECT_LE(o.best.cost, o.initial.cost);
}

TEST(PathTunables, AValueTheConfigWouldRefuseIsAnInvalidCandidateNotACrash) {
  const std::string text =
      with_replaced(quick_tune(), "    - {name: lyapunov_q11, min: 1.0, max: 1000.0, scale: log}",
                    "    - {name: lyapunov_q11, min: 1.0, max: 1000.0, scale: log}\n"
                    "    - {name: controller.adaptation.zeta, min: 1.0, max: 3.0}");
  const cli::TuneConfig config = cli::parse_tune_config(text, "zeta.yaml");
  std::vector<double> values;
  for (const auto& p : config.problem.parameters) {
    values.push_back(tuning::is_path_tunable(p.name)
                         ? config.problem.configured_path_value(p.name)
                         : tuning::tunable_value(config.problem.spec, p.name));
  }
  values.back() = 2.5;  // the config reader allows zeta in [1, 2] only
  const tuning::Evaluation e = tuning::evaluate(config.problem, values);
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.failure.find("controller.adaptation.zeta"), std::string::npos) << e.failure;
  EXPECT_EQ(e.cost, 2.0 * config.problem.weights.divergence_penalty);
}

TEST(PathTunables, BadPathsAreRefusedWithTheParameterNamed) {
  const auto refused = [](const std::string& entry, const std::string& reason) {
    const std::string text = with_replaced(
        quick_tune(), "    - {name: lyapunov_q11, min: 1.0, max: 1000.0, scale: log}", entry);
    try {
      cli::parse_tune_config(text, "bad.yaml");
      ADD_FAILURE() << entry << " was accepted";
    } catch (const io::InputError& e) {
      EXPECT_EQ(e.field(), "tuning.parameters[4].name") << e.what();
      EXPECT_NE(e.reason().find(reason), std::string::npos) << e.what();
    }
  };
  refused("    - {name: \"controller.memberships.inputs[0].width\", min: 0.1, max: 1.0}",
          "the config has no field controller.memberships.inputs[0].width");
  refused("    - {name: controller.scheme, min: 0.1, max: 1.0}", "is not a number");
  refused("    - {name: \"controller.memberships.inputs[x].min\", min: -1, max: 0}", "bad index");
  refused("    - {name: controller..zeta, min: 1, max: 2}", "empty key");
}

}  // namespace
}  // namespace afc
