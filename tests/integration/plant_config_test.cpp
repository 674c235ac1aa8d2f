// The plant types of afc-tune configs are the design library's plants (bit for bit), their
// normalised JSON reads back to the same plant, and tuning.scenarios.cases are the base plant and
// scenario with keys replaced.
#include "plant_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "afc/design/examples/parameter_drift.hpp"
#include "afc/design/plants/coupled_pendulums.hpp"
#include "afc/design/plants/flexible_joint.hpp"
#include "afc/design/plants/gyroscope.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/plants/robots.hpp"
#include "afc/io/frozen_file.hpp"
#include "commands.hpp"
#include "config.hpp"
#include "scenario_cases.hpp"
#include "test_support.hpp"

namespace afc::cli {
namespace {

using nlohmann::json;

std::shared_ptr<const design::Plant> from_config(const json& section) {
  return read_plant(io::JsonField(section, "test", "plant"));
}

// x' of both plants at a few states, times, inputs, disturbances and delayed states: equal
// doubles, not merely close ones.
void expect_same_dynamics(const design::Plant& a, const design::Plant& b) {
  ASSERT_EQ(a.state_dimension(), b.state_dimension());
  ASSERT_EQ(a.input_dimension(), b.input_dimension());
  ASSERT_EQ(a.disturbance_dimension(), b.disturbance_dimension());
  ASSERT_EQ(a.delays(), b.delays());
  const int n = a.state_dimension();
  for (int trial = 0; trial < 4; ++trial) {
    std::vector<double> x(static_cast<std::size_t>(n)), past(x.size()), u(4), d(4);
    for (int i = 0; i < n; ++i) {
      x[static_cast<std::size_t>(i)] = 0.3 * std::sin(1.7 * i + 2.3 * trial) + 0.05 * trial;
      past[static_cast<std::size_t>(i)] = 0.2 * std::cos(0.9 * i + 1.1 * trial);
    }
    for (std::size_t j = 0; j < u.size(); ++j) {
      u[j] = 1.5 * std::cos(0.7 * static_cast<double>(j) + trial);
      d[j] = 0.1 * std::sin(1.3 * static_cast<double>(j) - trial);
    }
    const double* delayed[] = {past.data()};
    design::PlantInput in;
    in.t = 0.37 * trial;
    in.u = u.data();
    in.d = trial % 2 == 0 ? d.data() : nullptr;
    in.delayed = a.delays().empty() ? nullptr : delayed;
    std::vector<double> da(x.size()), db(x.size());
    a.derivative(x.data(), in, da.data());
    b.derivative(x.data(), in, db.data());
    for (int i = 0; i < n; ++i)
      EXPECT_EQ(da[static_cast<std::size_t>(i)], db[static_cast<std::size_t>(i)])
          << "state " << i << ", trial " << trial;
  }
}

// plant_to_json writes every key; reading it again gives the same plant and the same JSON.
void expect_round_trip(const json& section) {
  const json normalised = plant_to_json(io::JsonField(section, "test", "plant"));
  expect_same_dynamics(*from_config(section), *from_config(normalised));
  EXPECT_EQ(plant_to_json(io::JsonField(normalised, "test", "plant")), normalised);
}

TEST(PlantConfig, DefaultsAndPresetsAreThePapersParams) {
  expect_same_dynamics(*from_config({{"type", "inverted_pendulum"}}),
                       design::InvertedPendulum(design::InvertedPendulumParams{}));
  expect_same_dynamics(*from_config({{"type", "planar_arm"}}),
                       design::PlanarArm(design::PlanarArmParams::seed004()));
  expect_same_dynamics(*from_config({{"type", "planar_arm"}, {"preset", "seed004"}}),
                       design::PlanarArm(design::PlanarArmParams::seed004()));
  expect_same_dynamics(*from_config({{"type", "planar_arm"}, {"preset", "seed001"}}),
                       design::PlanarArm(design::PlanarArmParams::seed001()));
  expect_same_dynamics(*from_config({{"type", "uniform_rod_arm"}}),
                       design::UniformRodArm(design::UniformRodArmParams{}));
  expect_same_dynamics(*from_config({{"type", "fixed_spring_pendulums"}}),
                       design::FixedSpringPendulums(design::FixedSpringPendulumsParams{}));
  expect_same_dynamics(*from_config({{"type", "moving_spring_pendulums"}}),
                       design::MovingSpringPendulums(design::MovingSpringPendulumsParams{}));
  expect_same_dynamics(*from_config({{"type", "flexible_joint"}}),
                       design::FlexibleJointRobot(design::FlexibleJointParams{}));
  expect_same_dynamics(*from_config({{"type", "flexible_joint_companion"}}),
                       design::FlexibleJointCompanion(design::FlexibleJointParams{}));
  expect_same_dynamics(*from_config({{"type", "gyroscope"}}),
                       design::Gyroscope(design::GyroscopeParams{}));
  expect_same_dynamics(*from_config({{"type", "gyroscope_surrogate"}}),
                       design::GyroscopeSurrogate(design::GyroscopeParams{}));
  expect_same_dynamics(*from_config({{"type", "parameter_drift"}}),
                       design::ParameterDriftPlant(design::ParameterDriftPlantParams{}));
  // The preset's values are the Params preset's: seed 001's arm differs from seed 004's in lce.
  const json seed001 = plant_to_json(
      io::JsonField(json{{"type", "planar_arm"}, {"preset", "seed001"}}, "test", "plant"));
  EXPECT_EQ(seed001.at("lce").get<double>(), design::PlanarArmParams::seed001().lce);
  EXPECT_EQ(seed001.at("delta_e").get<double>(), design::PlanarArmParams::seed001().delta_e);
  EXPECT_FALSE(seed001.contains("preset"));
}

// Every key set to its own value, so that a key read into the wrong member would show.
TEST(PlantConfig, EveryKeyReachesItsParameter) {
  {
    design::InvertedPendulumParams p{1.3, 0.17, 0.45, 9.6};
    const json j = {{"type", "inverted_pendulum"},
                    {"cart_mass", 1.3},
                    {"pole_mass", 0.17},
                    {"half_length", 0.45},
                    {"gravity", 9.6}};
    expect_same_dynamics(*from_config(j), design::InvertedPendulum(p));
    expect_round_trip(j);
  }
  {
    design::PlanarArmParams p;
    p.m1 = 1.3, p.me = 2.1, p.l1 = 0.9, p.lc1 = 0.45, p.lce = 0.55, p.i1 = 0.13, p.ie = 0.27;
    p.delta_e = 0.4;
    const json j = {{"type", "planar_arm"}, {"m1", 1.3},   {"me", 2.1},  {"l1", 0.9},
                    {"lc1", 0.45},          {"lce", 0.55}, {"i1", 0.13}, {"ie", 0.27},
                    {"delta_e", 0.4}};
    expect_same_dynamics(*from_config(j), design::PlanarArm(p));
    expect_round_trip(j);
    // A preset with one key replaced.
    design::PlanarArmParams heavier = design::PlanarArmParams::seed001();
    heavier.me = 2.5;
    const json k = {{"type", "planar_arm"}, {"preset", "seed001"}, {"me", 2.5}};
    expect_same_dynamics(*from_config(k), design::PlanarArm(heavier));
    expect_round_trip(k);
  }
  {
    design::UniformRodArmParams p{0.6, 0.45, 1.1, 0.7, 9.7};
    const json j = {{"type", "uniform_rod_arm"},
                    {"m1", 0.6},
                    {"m2", 0.45},
                    {"l1", 1.1},
                    {"l2", 0.7},
                    {"gravity", 9.7}};
    expect_same_dynamics(*from_config(j), design::UniformRodArm(p));
    expect_round_trip(j);
  }
  {
    design::FixedSpringPendulumsParams p{1.2, 4.5, 0.25, 0.9, 1.4, 9.7};
    const json j = {{"type", "fixed_spring_pendulums"},
                    {"m", 1.2},
                    {"cart_mass", 4.5},
                    {"a", 0.25},
                    {"l", 0.9},
                    {"k", 1.4},
                    {"gravity", 9.7}};
    expect_same_dynamics(*from_config(j), design::FixedSpringPendulums(p));
    expect_round_trip(j);
  }
  {
    design::MovingSpringPendulumsParams p;
    p.m = 9.0, p.cart_mass = 11.0, p.l = 1.2, p.c = 0.45, p.w = 4.0, p.w1 = 2.5, p.w2 = 3.5;
    p.spacing = 2.2, p.k = 0.8, p.gravity = 9.7;
    const json j = {{"type", "moving_spring_pendulums"},
                    {"m", 9.0},
                    {"cart_mass", 11.0},
                    {"l", 1.2},
                    {"c", 0.45},
                    {"w", 4.0},
                    {"w1", 2.5},
                    {"w2", 3.5},
                    {"spacing", 2.2},
                    {"k", 0.8},
                    {"gravity", 9.7}};
    expect_same_dynamics(*from_config(j), design::MovingSpringPendulums(p));
    expect_round_trip(j);
  }
  {
    design::FlexibleJointParams p{1.1, 0.9, 1.2, 0.8, 1.3, 9.7};
    json j = {{"type", "flexible_joint"},
              {"link_inertia", 1.1},
              {"motor_inertia", 0.9},
              {"mass", 1.2},
              {"length", 0.8},
              {"stiffness", 1.3},
              {"gravity", 9.7}};
    expect_same_dynamics(*from_config(j), design::FlexibleJointRobot(p));
    expect_round_trip(j);
    j["type"] = "flexible_joint_companion";
    expect_same_dynamics(*from_config(j), design::FlexibleJointCompanion(p));
    expect_round_trip(j);
  }
  {
    design::GyroscopeParams p{1.1, 2.2, 1.3, 0.9, 0.03};
    json j = {{"type", "gyroscope"}, {"j", 1.1},  {"i", 2.2},
              {"e1", 1.3},           {"e2", 0.9}, {"delay", 0.03}};
    expect_same_dynamics(*from_config(j), design::Gyroscope(p));
    EXPECT_EQ(from_config(j)->delays(), std::vector<double>{0.03});
    expect_round_trip(j);
    j["type"] = "gyroscope_surrogate";
    expect_same_dynamics(*from_config(j), design::GyroscopeSurrogate(p));
    expect_round_trip(j);
  }
  {
    const json j = {{"type", "parameter_drift"}, {"a1", 1.5}, {"a2", -0.5}};
    expect_same_dynamics(*from_config(j), design::ParameterDriftPlant({1.5, -0.5}));
    expect_round_trip(j);
  }
}

// The plant of seed 000 Example 1 is the loop's plant: with u = -a_hat x (eq. (27)) and the
// paper's d on both channels its x' is the loop's. The loop sums (a x_2 - a_hat x_2) + d, the
// plant (a x_2 + d) + u, so they agree to rounding (a few ulps), not to the bit.
TEST(PlantConfig, ParameterDriftPlantIsTheLoopsPlant) {
  design::ParameterDriftLoop loop;
  Eigen::VectorXd s(4), ds(4);
  s << 0.75, -1.25, 0.5, 0.375;
  loop(0.0, s, ds);
  const auto plant = from_config({{"type", "parameter_drift"}});
  const double d0 = design::ParameterDriftLoop::disturbance(0.0);
  const double u[] = {-s[2] * s[1], -s[3] * s[0]}, d[] = {d0, d0};
  design::PlantInput in;
  in.u = u;
  in.d = d;
  double dx[2];
  plant->derivative(s.data(), in, dx);
  const double ulps = 4.0 * std::numeric_limits<double>::epsilon();
  EXPECT_NEAR(dx[0], ds[0], ulps * 2.0);
  EXPECT_NEAR(dx[1], ds[1], ulps * 2.0);
  EXPECT_NE(dx[0], dx[1]);  // a_hat differs per channel: the two inputs are not mixed up
}

// A frozen file's plant block (the normalised form of the two original types) still reads, and
// normalises to itself.
TEST(PlantConfig, FrozenFilesPlantBlocksReadAsBefore) {
  const json pendulum = {{"type", "inverted_pendulum"},
                         {"cart_mass", 1.0},
                         {"pole_mass", 0.1},
                         {"half_length", 0.5},
                         {"gravity", 9.8}};
  EXPECT_EQ(plant_to_json(io::JsonField(pendulum, "test", "plant")), pendulum);
  expect_same_dynamics(
      *from_config(pendulum),
      design::InvertedPendulum(design::InvertedPendulumParams{1.0, 0.1, 0.5, 9.8}));
  const json equations = {{"type", "equations"},       {"order", 1},   {"states", {"x1"}},
                          {"constants", {{"a", 2.0}}}, {"f", "-a*x1"}, {"g", "1"}};
  EXPECT_EQ(plant_to_json(io::JsonField(equations, "test", "plant")), equations);
}

// --- tuning.scenarios.cases ------------------------------------------------------------------

std::string base_config() {
  return test::read_text(test::source_path("tests/bad_input/base/tune.yaml"));
}

std::string with_first_occurrence_replaced(std::string text, const std::string& find,
                                           const std::string& with) {
  const auto at = text.find(find);
  EXPECT_NE(at, std::string::npos) << find;
  return text.replace(at, find.size(), with);
}

TuneConfig parse(const std::string& text) {
  return parse_tune_config(text, "t.yaml");
}

// The error text of a config that must be refused.
std::string refusal(const std::string& text) {
  try {
    parse(text);
  } catch (const io::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

const std::vector<double> kStart = {1.0, 10.0};  // pole_rate, learning_rate of the base config

TEST(ScenarioCases, ACaseIsTheBaseWithItsKeysReplaced) {
  const std::string text =
      base_config() +
      "  scenarios:\n"
      "    cases:\n"
      "      - {name: heavy, plant: {pole_mass: 0.2}}\n"
      "      - name: tilted\n"
      "        initial_state: [0.2, 0.1]\n"
      "        reference: {shape: sine, amplitude: 0.05, angular_frequency: 2.0}\n"
      "        disturbance: {shape: constant, offset: 0.5}\n";
  const TuneConfig config = parse(text);
  ASSERT_EQ(config.problem.variations.size(), 2u);
  EXPECT_EQ(config.problem.variations[0].name, "heavy");
  EXPECT_EQ(config.problem.variations[1].name, "tilted");
  const tuning::Evaluation cases = tuning::evaluate(config.problem, kStart);
  ASSERT_TRUE(cases.valid);
  ASSERT_EQ(cases.case_costs.size(), 3u);

  // The same plant and scenarios written as the base of configs without cases.
  const TuneConfig heavy =
      parse(with_first_occurrence_replaced(base_config(), "pole_mass: 0.1", "pole_mass: 0.2"));
  std::string tilted_text = with_first_occurrence_replaced(
      base_config(), "initial_state: [0.10471975511965977, 0.0]", "initial_state: [0.2, 0.1]");
  tilted_text = with_first_occurrence_replaced(
      tilted_text,
      "reference: {shape: sine, amplitude: 0.10471975511965977, "
      "angular_frequency: 1.0}",
      "reference: {shape: sine, amplitude: 0.05, angular_frequency: 2.0}");
  tilted_text = with_first_occurrence_replaced(
      tilted_text, "disturbance: {shape: sine, amplitude: 0.3, angular_frequency: 10.0}",
      "disturbance: {shape: constant, offset: 0.5}");
  const TuneConfig tilted = parse(tilted_text);
  const tuning::Evaluation a = tuning::evaluate(heavy.problem, kStart);
  const tuning::Evaluation b = tuning::evaluate(tilted.problem, kStart);
  EXPECT_EQ(cases.case_costs[1], a.nominal_cost);  // bit-identical simulations
  EXPECT_EQ(cases.case_costs[2], b.nominal_cost);
  EXPECT_EQ(cases.case_costs[0],
            tuning::evaluate(parse(base_config()).problem, kStart).nominal_cost);
  EXPECT_NE(cases.case_costs[1], cases.case_costs[0]);  // the cases do differ from the nominal

  // `disturbance: ~` removes the base's disturbance: the base without its disturbance line.
  const TuneConfig calm =
      parse(base_config() + "  scenarios:\n    cases:\n      - {name: calm, disturbance: ~}\n");
  const TuneConfig undisturbed = parse(with_first_occurrence_replaced(
      base_config(), "  disturbance: {shape: sine, amplitude: 0.3, angular_frequency: 10.0}\n",
      ""));
  ASSERT_TRUE(calm.problem.variations.at(0).scenario.disturbances.empty());
  EXPECT_EQ(tuning::evaluate(calm.problem, kStart).case_costs.at(1),
            tuning::evaluate(undisturbed.problem, kStart).nominal_cost);

  // The recorded cases are the normalised sections of the equivalent bases.
  ASSERT_EQ(config.cases_json.size(), 2u);
  EXPECT_EQ(config.cases_json[0].at("plant"), heavy.plant_json);
  EXPECT_EQ(config.cases_json[1].at("simulation"), tilted.scenario_json);
  EXPECT_EQ(config.cases_json[1].at("plant"), config.plant_json);
}

TEST(ScenarioCases, MassScalesKeepTheirNamesAndPlants) {
  const TuneConfig config = parse(base_config() +
                                  "  scenarios:\n    mass_scales: [0.8, 1.25]\n    cases:\n"
                                  "      - {name: light_pole, plant: {pole_mass: 0.05}}\n");
  ASSERT_EQ(config.problem.variations.size(), 3u);
  EXPECT_EQ(config.problem.variations[0].name, "masses_x0.8");
  EXPECT_EQ(config.problem.variations[1].name, "masses_x1.25");
  EXPECT_EQ(config.problem.variations[2].name, "light_pole");
  const auto& scaled =
      static_cast<const design::InvertedPendulum&>(*config.problem.variations[1].plant);
  EXPECT_EQ(scaled.params().cart_mass, 1.0 * 1.25);
  EXPECT_EQ(scaled.params().pole_mass, 0.1 * 1.25);
  EXPECT_EQ(config.cases_json[1].at("plant").at("pole_mass").get<double>(), 0.1 * 1.25);
}

TEST(ScenarioCases, EquationPlantCasesOverrideConstants) {
  const std::string plant =
      "plant:\n"
      "  type: equations\n"
      "  order: 2\n"
      "  constants: {m: 0.1, mc: 1.0, l: 0.5, g: 9.8}\n"
      "  f: \"(g*sin(x1) - m*l*x2^2*cos(x1)*sin(x1)/(mc+m)) / (l*(4/3 - m*cos(x1)^2/(mc+m)))\"\n"
      "  g: \"(cos(x1)/(mc+m)) / (l*(4/3 - m*cos(x1)^2/(mc+m)))\"\n";
  const std::string pendulum =
      "plant:\n  type: inverted_pendulum\n  cart_mass: 1.0\n  pole_mass: 0.1\n  half_length: "
      "0.5\n  gravity: 9.8\n";
  const std::string base = with_first_occurrence_replaced(base_config(), pendulum, plant);
  const TuneConfig config = parse(
      base + "  scenarios:\n    cases:\n      - {name: heavy, plant: {constants: {m: 0.2}}}\n");
  const TuneConfig heavy = parse(with_first_occurrence_replaced(base, "m: 0.1,", "m: 0.2,"));
  EXPECT_EQ(tuning::evaluate(config.problem, kStart).case_costs.at(1),
            tuning::evaluate(heavy.problem, kStart).nominal_cost);
  EXPECT_EQ(config.cases_json[0].at("plant"), heavy.plant_json);
  EXPECT_NE(refusal(base + "  scenarios:\n    cases:\n      - {name: a, plant: {f: \"x1\"}}\n")
                .find("t.yaml:56:27: tuning.scenarios.cases[0].plant.f: a case of an equations "
                      "plant overrides constants only"),
            std::string::npos)
      << refusal(base + "  scenarios:\n    cases:\n      - {name: a, plant: {f: \"x1\"}}\n");
  EXPECT_NE(
      refusal(base + "  scenarios:\n    cases:\n      - {name: a, plant: {constants: {q: 1}}}\n")
          .find("tuning.scenarios.cases[0].plant.constants.q: the base plant has no "
                "constant 'q'"),
      std::string::npos);
}

// afc tune records the cases: names and costs in the frozen file, each variation's plant and
// scenario, and the names in summary.txt.
TEST(ScenarioCases, TheFrozenFileAndSummaryNameTheCases) {
  test::ScratchDir dir("scenario-cases");
  const std::string path = (dir.path() / "tune.yaml").string();
  test::write_text(path, base_config() +
                             "  scenarios:\n    cases:\n"
                             "      - {name: heavy, plant: {pole_mass: 0.2}}\n");
  std::ostringstream log;
  const TuneRun run = tune_to_directory(path, (dir.path() / "out").string(), log, false);
  const json& provenance = run.frozen.provenance;
  const json& cases = provenance.at("scenario_cases");
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].at("name"), "nominal");
  EXPECT_EQ(cases[1].at("name"), "heavy");
  EXPECT_EQ(cases[0].at("cost").get<double>(), provenance.at("scenario_costs")[0].get<double>());
  EXPECT_EQ(cases[1].at("cost").get<double>(), provenance.at("scenario_costs")[1].get<double>());
  EXPECT_EQ(cases[1].at("plant").at("pole_mass").get<double>(), 0.2);
  EXPECT_TRUE(cases[1].contains("simulation"));
  // The file on disk holds the same (it loads and carries them).
  const io::FrozenFile saved = io::load_frozen_file(run.params_path);
  EXPECT_EQ(saved.provenance.at("scenario_cases"), cases);
  const std::string summary = test::read_text(dir.path() / "out" / "summary.txt");
  EXPECT_NE(summary.find("cases: nominal heavy"), std::string::npos) << summary;
}

// A paper plant other than the pendulum through afc tune and afc simulate: seed 001's flexible
// joint in companion coordinates (order 4) tunes with gp_robust_fnn, and the frozen file's
// normalised plant block replays the tuned run.
TEST(PlantConfig, FlexibleJointCompanionTunesAndReplays) {
  std::string text = base_config();
  const std::string pendulum =
      "  type: inverted_pendulum\n  cart_mass: 1.0\n  pole_mass: 0.1\n  half_length: 0.5\n  "
      "gravity: 9.8\n";
  text = with_first_occurrence_replaced(text, pendulum,
                                        "  type: flexible_joint_companion\n  stiffness: 1.5\n");
  text = with_first_occurrence_replaced(text, "initial_state: [0.10471975511965977, 0.0]",
                                        "initial_state: [0.1, 0.0, 0.0, 0.0]");
  text = with_first_occurrence_replaced(
      text, "lyapunov_q: [[10.0, 0.0], [0.0, 10.0]]",
      "lyapunov_q: [[10, 0, 0, 0], [0, 10, 0, 0], [0, 0, 10, 0], [0, 0, 0, 10]]");
  text = with_first_occurrence_replaced(
      text, "      - {min: -50.0, max: 50.0, sets: 2}\n",
      "      - {min: -1.0, max: 1.0, sets: 2}\n      - {min: -1.0, max: 1.0, sets: 2}\n"
      "      - {min: -50.0, max: 50.0, sets: 2}\n");
  text = with_first_occurrence_replaced(text, "radii: [30.0, 30.0, 30.0, 15.0]",
                                        "radii: [30, 30, 30, 30, 30, 15]");
  test::ScratchDir dir("flexible-joint");
  const std::string path = (dir.path() / "tune.yaml").string();
  test::write_text(path, text);
  std::ostringstream log;
  const TuneRun run = tune_to_directory(path, (dir.path() / "out").string(), log, false);
  const json& plant = run.frozen.scenario.at("plant");
  EXPECT_EQ(plant.at("type"), "flexible_joint_companion");
  EXPECT_EQ(plant.at("stiffness").get<double>(), 1.5);
  EXPECT_EQ(plant.at("motor_inertia").get<double>(), design::FlexibleJointParams{}.motor_inertia);
  const Replay replay = replay_frozen_file(run.params_path, false);
  EXPECT_EQ(replay.cost, run.outcome.best.nominal_cost);
  EXPECT_FALSE(replay.result.metrics.diverged);
}

// The variations reader is the schemes' too: for seed 003's delayed plant a case changes the
// delay, and a delay shorter than the plant step is refused under the case's path.
TEST(ScenarioCases, DelayedPlantCasesKeepTheDelayCheck) {
  const json plant = {{"type", "gyroscope_surrogate"}};
  const json scenario = {
      {"duration", 0.1},
      {"plant_step", 1e-3},
      {"initial_state", {0.1, 0.0, 0.0}},
      {"reference", {{"shape", "sine"}, {"amplitude", 0.1}, {"angular_frequency", 1.0}}}};
  const io::JsonField plant_field(plant, "t.json", "plant"),
      scenario_field(scenario, "t.json", "scenario");
  tuning::TuningCase nominal{"nominal", read_plant(plant_field), read_scenario(scenario_field)};
  nominal.scenario.sample_time = 1e-3;
  const json late = {{"cases", {{{"name", "late"}, {"plant", {{"delay", 0.05}}}}}}};
  json recorded;
  const std::vector<tuning::TuningCase> cases =
      read_variations(io::JsonField(late, "t.json", "tuning.scenarios"), plant_field,
                      scenario_field, nominal, recorded);
  ASSERT_EQ(cases.size(), 1u);
  EXPECT_EQ(cases[0].plant->delays(), std::vector<double>{0.05});
  EXPECT_EQ(recorded[0].at("plant").at("delay").get<double>(), 0.05);
  expect_same_dynamics(*cases[0].plant, design::GyroscopeSurrogate({1.0, 2.0, 1.0, 1.0, 0.05}));
  const json short_delay = {{"cases", {{{"name", "quick"}, {"plant", {{"delay", 5e-4}}}}}}};
  try {
    read_variations(io::JsonField(short_delay, "t.json", "tuning.scenarios"), plant_field,
                    scenario_field, nominal, recorded);
    ADD_FAILURE() << "a delay below the plant step was accepted";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.field(), "tuning.scenarios.cases[0].plant_step");
    EXPECT_EQ(e.reason(), "must not exceed the plant's smallest delay");
  }
}

// Refused inputs name the field and where it is written (line:column of t.yaml).
TEST(ScenarioCases, BadPlantsAndCasesAreRefusedWithTheirPlace) {
  const std::string base = base_config();
  const auto expect_error = [](const std::string& text, const std::string& message) {
    const std::string what = refusal(text);
    EXPECT_NE(what.find(message), std::string::npos) << what;
  };
  // The base file's plant section starts on line 8; tuning ends on line 53.
  expect_error(
      with_first_occurrence_replaced(base, "type: inverted_pendulum", "type: inverted_pendulm"),
      "t.yaml:9:3: plant.type: unknown plant type 'inverted_pendulm' (known: "
      "inverted_pendulum, planar_arm, uniform_rod_arm, fixed_spring_pendulums, "
      "moving_spring_pendulums, flexible_joint, flexible_joint_companion, gyroscope, "
      "gyroscope_surrogate, parameter_drift, equations)");
  expect_error(with_first_occurrence_replaced(base, "pole_mass: 0.1", "pole_mass: -0.1"),
               "t.yaml:11:3: plant.pole_mass: must be > 0");
  expect_error(with_first_occurrence_replaced(base, "pole_mass: 0.1", "pole_mas: 0.1"),
               "t.yaml:11:3: plant.pole_mas: unknown key for plant type inverted_pendulum "
               "(expected one of: type, preset, cart_mass, pole_mass, half_length, gravity)");
  expect_error(with_first_occurrence_replaced(base, "  gravity: 9.8\n",
                                              "  gravity: 9.8\n  preset: seed001\n"),
               "t.yaml:14:3: plant.preset: unknown preset 'seed001' of plant type "
               "inverted_pendulum (known: seed000)");
  const std::string cases = base + "  scenarios:\n    cases:\n";  // the cases start on line 56
  expect_error(cases + "      - {name: a, plant: {pole_mass: -0.2}}\n",
               "t.yaml:56:27: tuning.scenarios.cases[0].plant.pole_mass: must be > 0");
  expect_error(cases + "      - {name: a, plant: {m1: 1.0}}\n",
               "t.yaml:56:27: tuning.scenarios.cases[0].plant.m1: plant type inverted_pendulum "
               "has no key 'm1' (its keys: preset, cart_mass, pole_mass, half_length, gravity)");
  expect_error(cases + "      - {name: a, plant: {type: planar_arm}}\n",
               "t.yaml:56:27: tuning.scenarios.cases[0].plant.type: a case keeps the base "
               "plant's type (inverted_pendulum)");
  expect_error(cases + "      - {name: a}\n      - {name: b, initial_state: [0.1, 0.0, 0.0]}\n",
               "t.yaml:57:19: tuning.scenarios.cases[1].initial_state: expected 2 values");
  expect_error(cases + "      - {name: a, durration: 1.0}\n",
               "t.yaml:56:19: tuning.scenarios.cases[0].durration: unknown key (expected one of: "
               "name, plant, initial_state, reference, references, disturbance, disturbances, "
               "measurement_noise)");
  expect_error(cases + "      - {name: a}\n      - {name: a}\n",
               "t.yaml:57:10: tuning.scenarios.cases[1].name: the case name 'a' is given twice");
  expect_error(cases + "      - {name: nominal}\n",
               "tuning.scenarios.cases[0].name: 'nominal' names the base plant and scenario");
  // A plant gp_robust_fnn cannot control.
  expect_error(
      with_first_occurrence_replaced(base, "type: inverted_pendulum",
                                     "type: planar_arm\n  m1: 1.0"),
      "t.yaml:11:3: plant.cart_mass: unknown key for plant type planar_arm (expected one of: type, "
      "preset, m1, me, l1, lc1, lce, i1, ie, delta_e)");
  const std::string pendulum =
      "  type: inverted_pendulum\n  cart_mass: 1.0\n  pole_mass: 0.1\n  half_length: 0.5\n  "
      "gravity: 9.8\n";
  expect_error(with_first_occurrence_replaced(base, pendulum, "  type: planar_arm\n"),
               "t.yaml:8:1: plant: gp_robust_fnn controls a companion-form plant with one input "
               "and one output");
}

}  // namespace
}  // namespace afc::cli
