// plant: {type: equations} through `afc tune` and `afc simulate`: the equation-defined inverted
// pendulum tunes to the cost the built-in model gives, the frozen file replays it, and bad
// equations are refused with the field and the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "commands.hpp"
#include "config.hpp"
#include "test_support.hpp"

namespace afc::cli {
namespace {

// Seed 000 eq. (51) with the constants of quick_tune.yaml, as a user writes it (the sign
// convention of seed 002 eq. (39)).
const char* kPendulumEquations = R"yaml(plant:
  type: equations
  order: 2
  states: [x1, x2]
  constants: {m: 0.1, mc: 1.0, l: 0.5, g: 9.8}
  f: "(g*sin(x1) - m*l*x2^2*cos(x1)*sin(x1)/(mc+m)) / (l*(4/3 - m*cos(x1)^2/(mc+m)))"
  g: "(cos(x1)/(mc+m)) / (l*(4/3 - m*cos(x1)^2/(mc+m)))"
)yaml";

// tests/data/quick_tune.yaml with its plant section replaced by `plant`.
std::string quick_tune_with_plant(const std::string& plant) {
  const std::string text = test::read_text(test::source_path("tests/data/quick_tune.yaml"));
  const std::size_t begin = text.find("plant:\n"), end = text.find("\nscenario:");
  return text.substr(0, begin) + plant + text.substr(end);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(EquationPlantConfig, TunesToTheCostOfTheBuiltInPendulumAndReplays) {
  test::ScratchDir dir("equations-tune");
  const auto config = dir.path() / "equations.yaml";
  test::write_text(config, quick_tune_with_plant(kPendulumEquations));
  std::ostringstream log;
  const TuneRun builtin = tune_to_directory(test::source_path("tests/data/quick_tune.yaml"),
                                            (dir.path() / "builtin").string(), log);
  const TuneRun equations =
      tune_to_directory(config.string(), (dir.path() / "equations").string(), log);

  // Same search on plants equal up to rounding: the same costs to rounding.
  const auto close = [](double a, double b) { return std::abs(a - b) <= 1e-10 * std::abs(b); };
  EXPECT_EQ(equations.outcome.search.evaluations, builtin.outcome.search.evaluations);
  EXPECT_PRED2(close, equations.outcome.initial.cost, builtin.outcome.initial.cost);
  EXPECT_PRED2(close, equations.outcome.best.cost, builtin.outcome.best.cost);
  ASSERT_EQ(equations.outcome.best_values.size(), builtin.outcome.best_values.size());
  for (std::size_t i = 0; i < builtin.outcome.best_values.size(); ++i)
    EXPECT_PRED2(close, equations.outcome.best_values[i], builtin.outcome.best_values[i]);

  // The frozen file carries the normalised equations, and its replay is the tuned run.
  const Replay replay = replay_frozen_file(equations.params_path, false);
  const nlohmann::json& plant = replay.frozen.scenario["plant"];
  EXPECT_EQ(plant["type"], "equations");
  EXPECT_EQ(plant["order"], 2);
  EXPECT_EQ(plant["states"], nlohmann::json::array({"x1", "x2"}));
  EXPECT_EQ(plant["constants"]["mc"], 1.0);
  EXPECT_EQ(plant["g"], "(cos(x1)/(mc+m)) / (l*(4/3 - m*cos(x1)^2/(mc+m)))");
  EXPECT_EQ(replay.cost, equations.outcome.best.nominal_cost);
  const test::CommandResult sim = test::run_afc("simulate '" + equations.params_path + "'", dir);
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
}

// The worked example stays a valid config (its tuning run is left to the user: a few seconds).
TEST(EquationPlantConfig, DuffingExampleLoads) {
  const TuneConfig config =
      load_tune_config(test::source_path("examples/custom_plant_equations/tune.yaml"));
  ASSERT_EQ(config.problem.plant->state_dimension(), 2);
  // x'' = -delta v - alpha x - beta x^3 + gamma cos(w t) + u at x = 1, v = 0.5, t = 2.
  const double x[] = {1.0, 0.5}, u = 0.25;
  design::PlantInput in;
  in.t = 2.0;
  in.u = &u;
  double dx[2];
  config.problem.plant->derivative(x, in, dx);
  EXPECT_EQ(dx[0], 0.5);
  EXPECT_NEAR(dx[1], -0.3 * 0.5 + 1.0 - 1.0 + 0.5 * std::cos(2.4) + 0.25, 1e-15);
  EXPECT_EQ(config.plant_json["states"], nlohmann::json::array({"x", "v"}));
}

TEST(EquationPlantConfig, BadEquationsAreRefusedWithFieldAndReason) {
  test::ScratchDir dir("equations-bad");
  const auto expect_error = [&](const std::string& text, const std::string& message) {
    const auto config = dir.path() / "bad.yaml";
    test::write_text(config, text);
    const test::CommandResult r = test::run_afc(
        "tune '" + config.string() + "' --out '" + (dir.path() / "out").string() + "'", dir);
    EXPECT_EQ(r.exit_code, 2) << message;
    // error: FILE[:LINE:COLUMN]: FIELD: reason (the line and column of the YAML node).
    EXPECT_EQ(r.err.rfind("error: " + config.string() + ":", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(": " + message), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.path() / "out" / "params.afc.json"));
  };
  const std::string good = quick_tune_with_plant(kPendulumEquations);
  expect_error(replaced(good, "g*sin(x1)", "g*sin(x3)"),
               "plant.f: unknown name 'x3' at position 8");
  expect_error(replaced(good, "mc: 1.0", "mc: .nan"), "plant.constants.mc: ");
  expect_error(replaced(good, "states: [x1, x2]", "states: [x1, t]"),
               "plant.states[1]: 't' is the time");
  expect_error(replaced(good, "(cos(x1)/(mc+m))", "(1/x2)"),
               "plant.g: evaluates to inf at the initial state");
  expect_error(replaced(good, "order: 2", "order: 2\n  gravity: 9.8"),
               "plant.gravity: unknown key");
  expect_error(replaced(good, "algorithm: LN_BOBYQA", "algorithm: ipopt"),
               "tuning.algorithm: ipopt differentiates through the plant");
  expect_error(replaced(good, "  parameters:", "  scenarios: {mass_scales: [0.8]}\n  parameters:"),
               "tuning.scenarios.mass_scales: only for plant type inverted_pendulum");
}

}  // namespace
}  // namespace afc::cli
