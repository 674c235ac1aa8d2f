// afc-tune configs of the four schemes frozen as given (cli/src/scheme_config.hpp): the printed
// default config of each, read through the config route (derived Pc, Po, bt_p computed, initial
// weights filled), gives exactly the seed example's C++ parameters and certificate; a short tune
// with LN_BOBYQA, ipopt_fd or ceres_lm writes a file that afc verify accepts and afc simulate
// replays to the tuned cost, bit for bit; the error series ceres_lm fits samples the cost's
// integrands; bad inputs (ipopt among them) name the field with its line and column.
#include "scheme_config.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "afc/examples/paper_parameters.hpp"
#include "afc/io/atomic_file.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/io/input_error.hpp"
#include "commands.hpp"
#include "config.hpp"
#include "design_command.hpp"
#include "integration/test_support.hpp"

namespace afc::cli {
namespace {

// The seed example's parameters, frozen by the C++ route (what each example's target starts from).
io::FrozenFile seed_file(const std::string& scheme) {
  if (scheme == "mimo_regularised_fuzzy")
    return io::freeze(examples::seed004_params(150.0));
  if (scheme == "observer_it2_fnn")
    return io::freeze(examples::seed001_example2_params(), Eigen::MatrixXd::Identity(2, 2),
                      Eigen::MatrixXd::Identity(2, 2));
  if (scheme == "hybrid_petri_fnn")
    return io::freeze(examples::seed002_case1_params(0.3));
  runtime::HInfinityTrackingParams p = examples::seed003_params(0.1, 1e-3);
  p.fuzzy_neural = examples::seed003_fuzzy_neural(runtime::FuzzyNeuralLaw::kComposite);
  return io::freeze(p);
}

const char* const kSchemes[] = {"mimo_regularised_fuzzy", "observer_it2_fnn", "hybrid_petri_fnn",
                                "hinf_tracking"};

// The default config with a shorter scenario (the tests' budget).
std::string short_defaults(const std::string& scheme, const std::string& duration) {
  return std::regex_replace(default_scheme_config(scheme), std::regex("duration: [0-9.]+"),
                            "duration: " + duration);
}

std::string error_of(const std::string& text) {
  try {
    parse_tune_config(text, "bad.yaml");
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string with_first_replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos)
    text.replace(at, from.size(), to);
  return text;
}

TEST(SchemeConfig, PrintedDefaultsReadBackAsTheSeedExamplesParameters) {
  for (const char* scheme : kSchemes) {
    const TuneConfig config = parse_tune_config(default_scheme_config(scheme), "defaults.yaml");
    EXPECT_EQ(config.scheme, scheme);
    EXPECT_EQ(controller_part(config.scheme_start), controller_part(seed_file(scheme))) << scheme;
  }
}

TEST(SchemeConfig, ComputedLyapunovSolutionsSolveTheirEquations) {
  // Pc, Po and bt_p are not in the config: the certificate checks of a loaded file recompute them
  // (the file would not load otherwise), and bt_p = [1 0 1] P with Lambda^T P + P Lambda = -I.
  const TuneConfig observer =
      parse_tune_config(default_scheme_config("observer_it2_fnn"), "o.yaml");
  const auto& cert = std::get<io::ObserverIt2FnnCertificate>(observer.scheme_start.certificate);
  EXPECT_LT(cert.pc_relative_residual, 1e-12);
  EXPECT_LT(cert.po_relative_residual, 1e-12);
  EXPECT_EQ(cert.qc, Eigen::MatrixXd::Identity(2, 2));
  const TuneConfig hinf = parse_tune_config(default_scheme_config("hinf_tracking"), "h.yaml");
  const auto& p = std::get<runtime::HInfinityTrackingParams>(hinf.scheme_start.controller);
  const Eigen::Matrix3d lambda = (Eigen::Matrix3d() << -15, -75, -125, 1, 0, 0, 0, 1, 0).finished();
  // P from bt_p alone is not determined; check B^T P against the residual of the full P the
  // printed defaults imply: solve once more and compare B^T of it.
  const design::LyapunovResult lyap =
      design::solve_continuous_lyapunov(lambda, Eigen::Matrix3d::Identity());
  ASSERT_TRUE(lyap.ok());
  EXPECT_LT((lambda.transpose() * lyap.x + lyap.x * lambda + Eigen::Matrix3d::Identity()).norm(),
            1e-9);
  EXPECT_EQ(p.bt_p, (Eigen::RowVector3d(1, 0, 1) * lyap.x).transpose().eval());
}

TEST(SchemeConfig, EverySchemesDesignReplays) {
  const test::ScratchDir scratch("scheme-design");
  for (const char* scheme : kSchemes) {
    const auto path = scratch.path() / (std::string(scheme) + ".yaml");
    test::write_text(path, short_defaults(scheme, "0.2"));
    std::ostringstream log;
    const DesignRun d = design_to_directory(path.string(), (scratch.path() / scheme).string(), log);
    const Replay r = replay_frozen_file(d.params_path, false);
    EXPECT_EQ(r.frozen.scheme, scheme);
    EXPECT_GT(r.result.metrics.controller_samples, 0) << scheme;
    EXPECT_TRUE(std::isfinite(r.cost)) << scheme;
  }
}

TEST(SchemeConfig, HinfTrackingRunsOnAnEquationsPlantWithRelativeDegreesTwoAndOne) {
  // x = [theta, theta', psi] as equations: theta'' = f + u, psi' = theta (the surrogate without
  // its delay). Two outputs, so two references and two disturbance channels.
  const std::string hinf = short_defaults("hinf_tracking", "0.2");
  const std::size_t plant = hinf.find("# Seed 003's gyroscope"),
                    controller = hinf.find("controller:");
  const std::string text =
      hinf.substr(0, plant) +
      "plant:\n  type: equations\n  relative_degrees: [2, 1]\n  inputs: 1\n"
      "  states: [theta, theta_d, psi]\n"
      "  f: [\"sin(theta)*cos(theta)/(1 + cos(theta))^2 - sin(theta)/(1 + cos(theta))\", "
      "\"theta\"]\n  g: [[\"1\"], [\"0\"]]\n"
      "scenario:\n  duration: 0.2\n  plant_step: 1.0e-4\n  initial_state: [0.0, 0.0, 0.0]\n"
      "  references: [{shape: constant, offset: 125.0}, {shape: constant, offset: 0.0}]\n"
      "  disturbances: [{shape: sine, amplitude: 2.0, angular_frequency: 1.0}, "
      "{shape: constant}]\n  transient: 0.1\n\n" +
      hinf.substr(controller);
  const TuneConfig config = parse_tune_config(text, "hinf_equations.yaml");
  EXPECT_EQ(controller_part(config.scheme_start), controller_part(seed_file("hinf_tracking")));
  const auto target = make_config_target(config);
  const tuning::CaseRun run = target->run_case(target->initial_values(), 0, false);
  EXPECT_GT(run.metrics.controller_samples, 0);
  EXPECT_TRUE(std::isfinite(run.metrics.ise));
  // relative degrees [1, 2] put psi first: refused, naming the plant.
  const std::string swapped =
      with_first_replaced(text, "relative_degrees: [2, 1]", "relative_degrees: [1, 2]");
  EXPECT_NE(error_of(swapped).find("plant: hinf_tracking needs relative_degrees [2, 1]"),
            std::string::npos)
      << error_of(swapped);
}

// Tunes the printed hybrid_petri_fnn defaults (0.5 s scenario) with `algorithm` and a budget of
// `evaluations`, then checks what every back end must give: afc verify accepts the file, afc
// simulate replays it to the recorded tuned cost bit for bit, the tuned cost is at most the start
// cost, and the provenance and summary name the algorithm that ran. Returns the frozen file.
nlohmann::json tune_checked(const std::string& algorithm, int evaluations) {
  const test::ScratchDir scratch("scheme-tune-" + algorithm);
  const test::ScratchTune tune = test::tune_in_scratch(
      scratch, test::with_max_evaluations(
                   with_first_replaced(short_defaults("hybrid_petri_fnn", "0.5"),
                                       "algorithm: LN_BOBYQA", "algorithm: " + algorithm),
                   evaluations));
  EXPECT_EQ(tune.result.exit_code, 0) << tune.result.err;
  const auto& out = tune.out;
  const auto params = out / "params.afc.json";
  const test::CommandResult v = test::run_afc("verify '" + params.string() + "'", scratch);
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  const nlohmann::json frozen = nlohmann::json::parse(test::read_text(params));
  const nlohmann::json& provenance = frozen.at("provenance");
  const double tuned = provenance.at("tuned_cost").get<double>();
  EXPECT_LE(tuned, provenance.at("start_cost").get<double>());
  EXPECT_EQ(replay_frozen_file(params.string(), false).cost, tuned);
  const test::CommandResult s = test::run_afc("simulate '" + params.string() + "'", scratch);
  EXPECT_EQ(s.exit_code, 0) << s.err;
  char printed[64];
  std::snprintf(printed, sizeof printed, "%.17g", tuned);
  EXPECT_NE(s.out.find(printed), std::string::npos) << s.out << "\nwanted " << printed;
  EXPECT_EQ(provenance.at("stages").size(), 1u);
  EXPECT_EQ(provenance.at("stages")[0].at("algorithm"), algorithm);
  EXPECT_NE(test::read_text(out / "summary.txt").find("stage 1: " + algorithm + ", "),
            std::string::npos);
  return frozen;
}

TEST(SchemeConfig, ShortTuneVerifiesAndReplaysToTheTunedCost) {
  tune_checked("LN_BOBYQA", 6);
}

TEST(SchemeConfig, IpoptFdTuneVerifiesAndReplaysToTheTunedCost) {
  // Ipopt counts its finite-difference probes: 2 n = 4 per gradient, inside the budget.
  const nlohmann::json frozen = tune_checked("ipopt_fd", 11);
  const nlohmann::json& stage = frozen.at("provenance").at("stages")[0];
  EXPECT_LE(stage.at("evaluations").get<int>(), 11);
  EXPECT_GT(stage.at("evaluations").get<int>(), 1);
}

TEST(SchemeConfig, CeresLmTuneVerifiesAndReplaysToTheTunedCost) {
  const nlohmann::json frozen = tune_checked("ceres_lm", 11);
  EXPECT_GT(frozen.at("provenance").at("stages")[0].at("evaluations").get<int>(), 1);
}

TEST(SchemeConfig, ErrorSeriesSamplesTheCostsIntegrands) {
  // What ceres_lm fits: spacing * sum e^2 is a Riemann sum of the ISE the cost prices (for
  // hinf_tracking that of psi - psi_m, not of the trace's r - theta) and spacing * sum u^2 one of
  // the control energy, on the trace's grid (every 10th controller sample).
  for (const char* scheme : kSchemes) {
    const TuneConfig config = parse_tune_config(default_scheme_config(scheme), "series.yaml");
    const auto target = make_config_target(config);
    const tuning::CaseRun run = target->run_case(target->initial_values(), 0, true);
    const tuning::ErrorSeries& s = run.series;
    ASSERT_FALSE(s.errors.empty()) << scheme;
    EXPECT_EQ(s.spacing, 10 * run.sample_time) << scheme;
    // One error per tracked output and one input per plant input at every trace row.
    const std::size_t rows = run.trace.rows.size();
    const auto inputs = static_cast<std::size_t>(config.problem.plant->input_dimension());
    EXPECT_EQ(s.errors.size(), rows * (std::string(scheme) == "hybrid_petri_fnn" ||
                                               std::string(scheme) == "hinf_tracking"
                                           ? 1u
                                           : 2u))
        << scheme;
    EXPECT_EQ(s.inputs.size(), rows * inputs) << scheme;
    double ise = 0.0, energy = 0.0;
    for (double e : s.errors)
      ise += s.spacing * e * e;
    for (double u : s.inputs)
      energy += s.spacing * u * u;
    // Measured: within 3 % (ise) and 8 % (energy) on the defaults; the trace's r - theta of
    // hinf_tracking would be off by orders of magnitude.
    EXPECT_NEAR(ise, run.metrics.ise, 0.05 * run.metrics.ise) << scheme;
    EXPECT_NEAR(energy, run.metrics.control_energy, 0.1 * run.metrics.control_energy) << scheme;
  }
}

TEST(SchemeConfig, PrintDefaultsTakesTheScheme) {
  const test::ScratchDir scratch("scheme-print");
  const test::CommandResult r =
      test::run_afc("design --print-defaults --scheme observer_it2_fnn", scratch);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, default_scheme_config("observer_it2_fnn"));
  const test::CommandResult bad = test::run_afc("design --print-defaults --scheme nope", scratch);
  EXPECT_EQ(bad.exit_code, 2);
}

TEST(SchemeConfig, BadInputsNameTheFieldWithItsPlace) {
  const std::string observer = default_scheme_config("observer_it2_fnn");
  const std::string with_pc =
      with_first_replaced(observer, "  lyapunov_q: {controller: 1.0, observer: 1.0}\n",
                          "  lyapunov_q: {controller: 1.0, observer: 1.0}\n"
                          "  Pc: [[1.0, 0.0], [0.0, 1.0]]\n");
  EXPECT_NE(error_of(with_pc).find("controller.Pc: is computed by afc from kc and "
                                   "lyapunov_q.controller"),
            std::string::npos)
      << error_of(with_pc);
  EXPECT_NE(error_of(with_pc).find("bad.yaml:"), std::string::npos);

  const std::string mimo = default_scheme_config("mimo_regularised_fuzzy");
  const std::string wrong_theta =
      with_first_replaced(mimo, "theta_f0: 0.0", "theta_f0: [0.0, 0.0, 0.0]");
  EXPECT_NE(error_of(wrong_theta).find("controller.theta_f0: expected one number, one row of 2"),
            std::string::npos)
      << error_of(wrong_theta);
  const std::string unknown = with_first_replaced(mimo, "  eta_0:", "  eta_00: 1.0\n  eta_0:");
  EXPECT_NE(error_of(unknown).find("controller.eta_00"), std::string::npos) << error_of(unknown);

  // hinf_tracking's fixed state layout on a two-state plant.
  const std::string hinf = default_scheme_config("hinf_tracking");
  const std::size_t plant = hinf.find("plant:\n"), scenario = hinf.find("# r_m = 125");
  const std::string on_pendulum =
      hinf.substr(0, plant) +
      "plant: {type: inverted_pendulum, cart_mass: 1.0, pole_mass: 0.1, half_length: 0.5}\n\n" +
      hinf.substr(scenario);
  EXPECT_NE(error_of(on_pendulum).find("plant: hinf_tracking controls x = [theta, theta', psi]"),
            std::string::npos)
      << error_of(on_pendulum);

  // ipopt's exact gradient is gp_robust_fnn's; the message names the alternative.
  const std::string ipopt = with_first_replaced(mimo, "algorithm: LN_BOBYQA", "algorithm: ipopt");
  EXPECT_NE(error_of(ipopt).find("tuning.algorithm: ipopt needs the exact gradient of the "
                                 "simulated cost, which afc computes for gp_robust_fnn only"),
            std::string::npos)
      << error_of(ipopt);
  EXPECT_NE(error_of(ipopt).find("scheme mimo_regularised_fuzzy is tuned by ipopt_fd (Ipopt with "
                                 "central-difference gradients)"),
            std::string::npos)
      << error_of(ipopt);
  for (const char* accepted : {"ipopt_fd", "ceres_lm"}) {
    const std::string text =
        with_first_replaced(mimo, "algorithm: LN_BOBYQA", std::string("algorithm: ") + accepted);
    EXPECT_EQ(error_of(text), "(no error)") << accepted;
  }
  // ceres_lm fits one run's error series: not with further cases.
  const std::string lm_cases = with_first_replaced(
      with_first_replaced(mimo, "algorithm: LN_BOBYQA", "algorithm: ceres_lm"), "  parameters:\n",
      "  scenarios: {cases: [{name: heavy, plant: {me: 2.4}}]}\n  parameters:\n");
  EXPECT_NE(error_of(lm_cases).find("tuning.algorithm: ceres_lm fits the nominal case's error "
                                    "series; it does not price tuning.scenarios"),
            std::string::npos)
      << error_of(lm_cases);
  const std::string short_name =
      with_first_replaced(mimo, "{name: controller.eta_f,", "{name: learning_rate,");
  EXPECT_NE(error_of(short_name).find("tunes fields of the controller section by their path"),
            std::string::npos)
      << error_of(short_name);
}

TEST(SchemeConfig, ARefusedCandidateIsAnInvalidCandidateNotACrash) {
  // lambda must stay > 0; a candidate at -1 is priced as invalid by the target.
  const TuneConfig config =
      parse_tune_config(short_defaults("mimo_regularised_fuzzy", "0.01"), "m.yaml");
  const auto target = make_config_target(config);
  std::vector<double> values = target->initial_values();
  values[0] = -1.0;
  EXPECT_THROW(target->run_case(values, 0, false), std::invalid_argument);
  const tuning::TargetEvaluation e =
      tuning::evaluate_target(*target, config_target_tuning(config), values, true);
  EXPECT_FALSE(e.valid);
  EXPECT_NE(e.failure.find("controller.lambda"), std::string::npos) << e.failure;
}

TEST(SchemeConfig, ScenarioCasesAreTheTargetsFurtherCases) {
  // Case 1 (the arm with a heavier end effector) runs exactly as a config whose own plant is it.
  const std::string base = short_defaults("mimo_regularised_fuzzy", "0.05");
  const std::string with_case = with_first_replaced(
      base, "  parameters:\n",
      "  scenarios: {cases: [{name: heavy, plant: {me: 2.4}}], aggregate: worst}\n"
      "  parameters:\n");
  const TuneConfig config = parse_tune_config(with_case, "cases.yaml");
  const auto target = make_config_target(config);
  ASSERT_EQ(target->case_names(), (std::vector<std::string>{"nominal", "heavy"}));
  const TuneConfig heavy = parse_tune_config(
      with_first_replaced(base, "  preset: seed004\n", "  preset: seed004\n  me: 2.4\n"),
      "heavy.yaml");
  const auto alone = make_config_target(heavy);
  const std::vector<double> start = target->initial_values();
  EXPECT_EQ(target->run_case(start, 1, false).metrics.ise,
            alone->run_case(start, 0, false).metrics.ise);
  EXPECT_NE(target->run_case(start, 0, false).metrics.ise,
            target->run_case(start, 1, false).metrics.ise);
  EXPECT_EQ(config_target_tuning(config).aggregation, tuning::Aggregation::kWorst);
}

TEST(SchemeConfig, OneTunableMayDriveSeveralFields) {
  std::string text = short_defaults("mimo_regularised_fuzzy", "0.01");
  text = with_first_replaced(
      text,
      "    - {name: \"controller.lambda[0]\", min: 5.0, max: 60.0, scale: log}\n"
      "    - {name: \"controller.lambda[1]\", min: 5.0, max: 60.0, scale: log}\n",
      "    - {name: lambda, paths: [\"controller.lambda[0]\", "
      "\"controller.lambda[1]\"], min: 5.0, max: 60.0, scale: log}\n");
  const TuneConfig config = parse_tune_config(text, "tied.yaml");
  const auto target = make_config_target(config);
  ASSERT_EQ(target->parameters().size(), 2u);
  EXPECT_EQ(target->initial_values()[0], 25.0);
  const io::FrozenFile f = target->freeze({30.0, target->initial_values()[1]});
  const auto& p = std::get<runtime::MimoRegularisedFuzzyParams>(f.controller);
  EXPECT_EQ(p.lambda, Eigen::Vector2d(30.0, 30.0));
  // Tied fields must start equal.
  const std::string unequal =
      with_first_replaced(text, "lambda: [25.0,25.0]", "lambda: [25.0,20.0]");
  EXPECT_NE(error_of(unequal).find("tied fields must start at one value"), std::string::npos)
      << error_of(unequal);
}

}  // namespace
}  // namespace afc::cli
