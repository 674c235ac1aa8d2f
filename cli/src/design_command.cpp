#include "design_command.hpp"

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "afc/design/gp_robust_fnn_design.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/examples/tuning_targets.hpp"
#include "afc/io/atomic_file.hpp"
#include "afc/io/input_error.hpp"
#include "afc/runtime/math/companion.hpp"
#include "afc/tuning/gp_robust_fnn_tuning.hpp"
#include "config.hpp"
#include "example_tune_command.hpp"
#include "number_text.hpp"

#ifndef AFC_VERSION
#define AFC_VERSION "unknown"
#endif

namespace afc::cli {
namespace {

using number_text::shortest_exact;

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::string vector_text(const Eigen::VectorXd& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i)
    out += (i ? ", " : "") + shortest_exact(v[i]);
  return out + "]";
}

std::string matrix_text(const Eigen::MatrixXd& m, const std::string& indent) {
  std::string out;
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    out += indent + vector_text(m.row(r).transpose()) + "\n";
  return out;
}

std::string poles_text(const Eigen::VectorXd& kappa) {
  const Eigen::VectorXcd poles =
      Eigen::EigenSolver<Eigen::MatrixXd>(runtime::companion_matrix(kappa)).eigenvalues();
  std::string out;
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    out += i ? ", " : "";
    out += shortest_exact(poles[i].real());
    if (poles[i].imag() != 0.0)
      out +=
          (poles[i].imag() > 0 ? " + " : " - ") + shortest_exact(std::abs(poles[i].imag())) + "i";
  }
  return out;
}

std::string gp_robust_fnn_summary(const TuneConfig& config, const design::GpRobustFnnDesign& d) {
  const runtime::GpRobustFnnParams& c = d.params;
  const io::Certificate& k = d.certificate;
  std::ostringstream s;
  s << "afc design: " << config.name << " (" << config.path << ")\n"
    << "scheme gp_robust_fnn, order " << c.order << ", " << c.partitions.size() << " inputs, "
    << c.rule_count() << " rules, sample time " << shortest_exact(c.sample_time) << " s\n"
    << "gains kappa (companion last row -kappa): " << vector_text(c.kappa) << "\n"
    << "poles of Lambda: " << poles_text(c.kappa) << "\n"
    << "Q:\n"
    << matrix_text(c.lyapunov_q, "  ") << "P (Lambda^T P + P Lambda + Q = 0):\n"
    << matrix_text(c.lyapunov_p, "  ") << "lambda_min(P): " << shortest_exact(k.p_min_eigenvalue)
    << "\nlambda_min(Q): " << shortest_exact(k.q_min_eigenvalue)
    << "\nspectral abscissa of Lambda: " << shortest_exact(k.lambda_max_real_part)
    << "\nrelative residual ||Lambda^T P + P Lambda + Q||_F / (2 ||Lambda||_F ||P||_F + "
       "||Q||_F): "
    << shortest_exact(k.relative_residual) << "\n";
  return s.str();
}

std::string example_summary(const ExampleTuneConfig& config, const examples::TuningExample& example,
                            const tuning::TuningTarget& target, const io::FrozenFile& frozen) {
  std::ostringstream s;
  s << "afc design: " << config.example << " (" << config.path << ")\n"
    << example.paper << "\n"
    << "scheme " << frozen.scheme << ", the paper's values:\n";
  const std::vector<tuning::TunableParameter> parameters = target.parameters();
  const std::vector<double> values = target.initial_values();
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    char row[160];
    std::snprintf(row, sizeof row, "  %-25s %s\n", parameters[i].name.c_str(),
                  shortest_exact(values[i]).c_str());
    s << row;
  }
  s << "certificate (checked again when the file is loaded):\n";
  const nlohmann::json certificate = io::to_json(frozen).at("certificate");
  for (auto it = certificate.begin(); it != certificate.end(); ++it)
    s << "  " << it.key() << ": " << it.value().dump() << "\n";
  return s.str();
}

void check_output_directory(const std::string& out_dir) {
  if (std::filesystem::exists(out_dir) && !std::filesystem::is_directory(out_dir))
    throw io::InputError(out_dir, "--out", "exists and is not a directory");
}

}  // namespace

DesignRun design_to_directory(const std::string& config_path, const std::string& out_dir,
                              std::ostream& log) {
  const std::string text = io::read_file(config_path);
  DesignRun run;
  if (is_example_tune_config(text)) {
    const ExampleTuneConfig config = parse_example_tune_config(text, config_path);
    check_output_directory(out_dir);
    const examples::TuningExample& example = examples::find_tuning_example(config.example);
    const std::unique_ptr<tuning::TuningTarget> target = example.make_target();
    run.frozen = target->freeze(target->initial_values());
    run.frozen.provenance = {{"tool", "afc design"},
                             {"afc_version", AFC_VERSION},
                             {"created", utc_now()},
                             {"example", config.example},
                             {"paper", example.paper},
                             {"config_sha256", config.sha256},
                             {"values", "the paper's (not tuned)"}};
    run.frozen.scenario = {{"example", config.example}, {"case", target->case_names().front()}};
    run.summary = example_summary(config, example, *target, run.frozen);
  } else if (const TuneConfig config = parse_tune_config(text, config_path);
             config.scheme != "gp_robust_fnn") {
    // The controller as configured, with its derived parts computed (scheme_config.hpp).
    check_output_directory(out_dir);
    run.frozen = config.scheme_start;
    run.frozen.provenance = {{"tool", "afc design"},
                             {"afc_version", AFC_VERSION},
                             {"created", utc_now()},
                             {"config", config.path},
                             {"config_sha256", config.sha256},
                             {"name", config.name},
                             {"values", "as configured (not tuned)"}};
    run.frozen.scenario = {{"plant", config.plant_json},
                           {"simulation", config.scenario_json},
                           {"cost", cost_to_json(config.problem.weights)}};
    std::ostringstream s;
    s << "afc design: " << config.name << " (" << config.path << ")\n"
      << "scheme " << config.scheme << ", as configured; certificate (checked again when the "
      << "file is loaded):\n";
    const nlohmann::json certificate = io::to_json(run.frozen).at("certificate");
    for (auto it = certificate.begin(); it != certificate.end(); ++it)
      s << "  " << it.key() << ": " << it.value().dump() << "\n";
    run.summary = s.str();
  } else {
    check_output_directory(out_dir);
    // parse_tune_config has already designed the starting controller once (it must be sound);
    // this is the same deterministic design.
    const design::GpRobustFnnDesign d = design::design_gp_robust_fnn(config.problem.spec);
    run.frozen.controller = d.params;
    run.frozen.certificate = d.certificate;
    run.frozen.provenance = {{"tool", "afc design"},
                             {"afc_version", AFC_VERSION},
                             {"created", utc_now()},
                             {"config", config.path},
                             {"config_sha256", config.sha256},
                             {"example", config.name},
                             {"consequent_seed", config.problem.spec.seed},
                             {"values", "as configured (not tuned)"}};
    // The same scenario block as afc tune writes, so that afc simulate replays the design.
    run.frozen.scenario = {{"plant", config.plant_json},
                           {"simulation", config.scenario_json},
                           {"cost", cost_to_json(config.problem.weights)}};
    run.summary = gp_robust_fnn_summary(config, d);
  }
  std::filesystem::create_directories(out_dir);
  run.params_path = (std::filesystem::path(out_dir) / "params.afc.json").string();
  io::save_frozen_file(run.params_path, run.frozen);
  log << run.summary << "wrote " << run.params_path << "\n";
  return run;
}

std::string default_tune_config() {
  // Defaults are read from the structs the config fills, so this text cannot drift from them.
  const design::InvertedPendulumParams plant;
  const design::Scenario scenario;
  const design::Signal signal;
  const design::GpRobustFnnSpec spec;
  const runtime::GpRobustFnnParams& c = spec.base;
  const tuning::TuningProblem problem;
  const tuning::SearchOptions& search = problem.search;
  const tuning::CostWeights cost;
  const auto x = [](double v) { return shortest_exact(v); };
  const auto yes_no = [](bool b) { return std::string(b ? "true" : "false"); };
  std::ostringstream y;
  y << "# afc-tune config with every field (afc design --print-defaults; docs/config.md).\n"
       "# Optional fields are at their defaults (~ means \"none\"); required fields hold the\n"
       "# values of seed 000, Example 2 (examples/seed000_pendulum/tune.yaml).\n"
       "# The file format and its version (required).\n"
       "format: afc-tune\n"
       "version: 1\n"
       "# A name for reports and the frozen file's provenance (required).\n"
       "name: defaults\n"
       "\n"
       "# The plant the controller is designed and tuned for.\n"
       "plant:\n"
       "  # The cart-pole of seed 000 eq. (51) (required). Other types: equations, and the\n"
       "  # papers' planar_arm, uniform_rod_arm, fixed_spring_pendulums, moving_spring_pendulums,\n"
       "  # flexible_joint(_companion), gyroscope(_surrogate), parameter_drift, each key\n"
       "  # defaulting to the paper's value or a `preset` (afc list, docs/config.md).\n"
       "  type: inverted_pendulum\n"
       "  # Cart mass M [kg] (optional; seed 000's value).\n"
       "  cart_mass: "
    << x(plant.cart_mass)
    << "\n"
       "  # Pole mass m [kg] (optional; seed 000's value).\n"
       "  pole_mass: "
    << x(plant.pole_mass)
    << "\n"
       "  # Half the pole length l [m] (optional; seed 000's value).\n"
       "  half_length: "
    << x(plant.half_length)
    << "\n"
       "  # Gravity g [m/s^2] (optional).\n"
       "  gravity: "
    << x(plant.gravity)
    << "\n"
       "\n"
       "# The closed-loop simulation every candidate is priced on.\n"
       "scenario:\n"
       "  # Simulated time [s] (required).\n"
       "  duration: 10.0\n"
       "  # Fixed RK4 step of the plant [s]; controller.sample_time must be a multiple "
       "(required).\n"
       "  plant_step: "
    << x(scenario.plant_step)
    << "\n"
       "  # The plant's state at t = 0, one value per state (required).\n"
       "  initial_state: [0.10471975511965977, 0.0]\n"
       "  # The reference r(t) (required; or `references`, a list with one signal per output).\n"
       "  # shape: constant, sine, square, exponential or sum (of `terms`); value\n"
       "  # offset + amplitude * shape(angular_frequency t + phase); `rate` for exponential only.\n"
       "  reference:\n"
       "    shape: sine\n"
       "    amplitude: 0.10471975511965977\n"
       "    angular_frequency: "
    << x(signal.angular_frequency)
    << "\n"
       "    phase: "
    << x(signal.phase)
    << "\n"
       "    offset: "
    << x(signal.offset)
    << "\n"
       "    # Random shapes (uniform, gaussian) only: the generator's seed and how long a draw is\n"
       "    # held [s].\n"
       "    seed: "
    << signal.seed
    << "\n"
       "    hold: "
    << x(signal.hold)
    << "\n"
       "  # A disturbance added to the plant's input, a signal as above (optional; or\n"
       "  # `disturbances`, one per input channel).\n"
       "  disturbance: ~\n"
       "  # Noise added to what the controller measures, one signal per state (optional).\n"
       "  measurement_noise: ~\n"
       "  # max |e| is measured from this time on [s] (optional).\n"
       "  transient: "
    << x(scenario.transient)
    << "\n"
       "  # A run stops as diverged when any |x_i| exceeds this (optional).\n"
       "  divergence_bound: "
    << x(scenario.divergence_bound)
    << "\n"
       "\n"
       "# The controller's design choices: the starting point of the tuning.\n"
       "controller:\n"
       "  # The scheme (required; afc-tune designs gp_robust_fnn, seed 000).\n"
       "  scheme: gp_robust_fnn\n"
       "  # Controller period T_s [s], a multiple of scenario.plant_step (required).\n"
       "  sample_time: "
    << x(c.sample_time)
    << "\n"
       "  # Step 1: the error dynamics Lambda (companion form, last row -kappa).\n"
       "  error_dynamics:\n"
       "    # An n-fold pole at -pole_rate gives kappa (required).\n"
       "    pole_rate: "
    << x(spec.pole_rate)
    << "\n"
       "    # repeated_pole (the paper's), or lmi: the smallest-gain LMI feedback with decay rate\n"
       "    # pole_rate (optional).\n"
       "    gain_design: "
    << (spec.gain_design == design::GainDesign::kRepeatedPole ? "repeated_pole" : "lmi")
    << "\n"
       "  # Step 2: Q > 0 of Lambda^T P + P Lambda + Q = 0, n x n (required).\n"
       "  lyapunov_q: [[10.0, 0.0], [0.0, 10.0]]\n"
       "  # Step 3: the fuzzy sets.\n"
       "  memberships:\n"
       "    # Gaussians exp(-((x - c) / w)^2) (unit_exponent) or exp(-((x - c) / w)^2 / 2)\n"
       "    # (half_exponent) (required).\n"
       "    form: "
    << (c.membership_form == runtime::GaussianForm::kUnitExponent ? "unit_exponent"
                                                                  : "half_exponent")
    << "\n"
       "    # n + 1 grids, x_01..x_0n then u_0: `sets` evenly spaced Gaussians on [min, max] in\n"
       "    # [1, 64]; width ~ = one spacing (required; width optional).\n"
       "    inputs:\n"
       "      - {min: -0.5235987755982988, max: 0.5235987755982988, sets: 5, width: ~}\n"
       "      - {min: -0.5235987755982988, max: 0.5235987755982988, sets: 5, width: ~}\n"
       "      - {min: -50.0, max: 50.0, sets: 5, width: ~}\n"
       "  # Step 4: theta(0) entries uniform in `range`, the gain block's in `gain_range`, drawn\n"
       "  # with `seed` (required).\n"
       "  initial_consequents: {seed: 2001, range: [-2.0, 2.0], gain_range: [0.8, 1.0]}\n"
       "  # The adaptation law of the consequents.\n"
       "  adaptation:\n"
       "    # generalized_projection (the paper's) or gradient (required).\n"
       "    law: "
    << (c.law == runtime::AdaptationLaw::kGeneralizedProjection ? "generalized_projection"
                                                                : "gradient")
    << "\n"
       "    # The learning rate gamma > 0 (required).\n"
       "    learning_rate: "
    << x(c.learning_rate)
    << "\n"
       "    # The projection band factor zeta in [1, 2] (required).\n"
       "    zeta: "
    << x(c.zeta)
    << "\n"
       "    # The radii m_theta_k > 0, k = 0..n+1 (required).\n"
       "    radii: [30.0, 30.0, 30.0, 15.0]\n"
       "    # Rescale theta_k to ||theta_k|| <= zeta m_k after each step (optional).\n"
       "    clip_to_outer_radius: "
    << yes_no(c.clip_to_outer_radius)
    << "\n"
       "  # The variable-structure term y_f sgn(e_delta), or y_f sat(e_delta / phi) for phi > 0.\n"
       "  robust:\n"
       "    # y_f >= 0 (required).\n"
       "    switching_gain: "
    << x(c.switching_gain)
    << "\n"
       "    # phi >= 0 (optional).\n"
       "    boundary_layer: "
    << x(c.boundary_layer)
    << "\n"
       "  # The estimate b_hat of the input gain.\n"
       "  b_hat:\n"
       "    # b_min > 0, the floor used in the division (required).\n"
       "    floor: "
    << x(c.b_hat_floor)
    << "\n"
       "    # Also project theta_{n+1} onto w^T theta >= b_min (optional).\n"
       "    projection: "
    << yes_no(c.b_hat_projection)
    << "\n"
       "  # The point the fuzzy system is expanded about.\n"
       "  nominal_point:\n"
       "    # affine, previous_sample, previous_input, or fixed (then x0, n values, and u0)\n"
       "    # (required).\n"
       "    policy: affine\n"
       "    x0: ~\n"
       "    u0: ~\n"
       "  # Hard clip |u| <= output_limit (optional; ~ = no clip).\n"
       "  output_limit: ~\n"
       "\n"
       "# What the optimiser moves, how it is priced and the budget.\n"
       "tuning:\n"
       "  # A derivative-free NLopt algorithm (LN_*, GN_*; afc list), ipopt, ipopt_fd or ceres_lm\n"
       "  # (required).\n"
       "  algorithm: "
    << search.algorithm
    << "\n"
       "  # The evaluation budget, in [1, 1000000] (required).\n"
       "  max_evaluations: "
    << search.max_evaluations
    << "\n"
       "  # A wall-time budget [s] over all sessions of a resumed run (optional; ~ = none).\n"
       "  max_seconds: ~\n"
       "  # The seed of stochastic algorithms (optional).\n"
       "  seed: "
    << search.seed
    << "\n"
       "  # The first step, in the normalised [0, 1] coordinates (optional).\n"
       "  initial_step: "
    << x(search.initial_step)
    << "\n"
       "  # cost = ise_weight ISE + effort_weight (int u^2 dt) / duration, with hard constraints.\n"
       "  cost:\n"
       "    # The weight of the integral of e^2 (required).\n"
       "    ise_weight: "
    << x(cost.ise)
    << "\n"
       "    # The weight of the mean control power (optional).\n"
       "    effort_weight: "
    << x(cost.effort)
    << "\n"
       "    # The cost scale of diverged or infeasible runs (optional).\n"
       "    divergence_penalty: "
    << x(cost.divergence_penalty)
    << "\n"
       "    # Constraint max |u| <= max_abs_u (optional; ~ = none).\n"
       "    max_abs_u: ~\n"
       "    # Constraint: at most this share of samples with b_hat at its floor, in [0, 1]\n"
       "    # (optional).\n"
       "    max_gain_floor_fraction: "
    << x(cost.max_gain_floor_fraction)
    << "\n"
       "    # Certificate margin: lambda_min(P) at least this (optional; 0 = none).\n"
       "    min_p_eigenvalue: "
    << x(cost.min_p_eigenvalue)
    << "\n"
       "    # LMI certificate of this decay rate for Lambda (optional; 0 = none).\n"
       "    min_lmi_decay_rate: "
    << x(cost.min_lmi_decay_rate)
    << "\n"
       "  # The tuned parameters, each searched on [min, max], linear or log scale; the\n"
       "  # controller's values above must lie inside (required, at least one).\n"
       "  parameters:\n"
       "    - {name: pole_rate, min: 0.5, max: 10.0, scale: log}\n"
       "    - {name: learning_rate, min: 1.0, max: 200.0, scale: linear}\n"
       "  # More cases than the nominal one (optional).\n"
       "  scenarios:\n"
       "    # One more case per factor: cart and pole masses scaled (optional; ~ = none).\n"
       "    mass_scales: ~\n"
       "    # More cases, each the base plant and scenario with keys replaced: a list of\n"
       "    # {name, plant: {pole_mass: 0.2}, initial_state, reference, disturbance,\n"
       "    # measurement_noise} (optional; ~ = none; docs/config.md).\n"
       "    cases: ~\n"
       "    # mean, worst, or cvar (the mean of the worst cvar_alpha share) (optional).\n"
       "    aggregate: "
    << (problem.aggregation == tuning::Aggregation::kMean    ? "mean"
        : problem.aggregation == tuning::Aggregation::kWorst ? "worst"
                                                             : "cvar")
    << "\n"
       "    # The share of cases cvar averages, in (0, 1] (optional).\n"
       "    cvar_alpha: "
    << x(problem.cvar_alpha)
    << "\n"
       "    # Threads the cases run on, in [1, 256]; the result does not depend on it "
       "(optional).\n"
       "    threads: "
    << problem.threads << "\n";
  return y.str();
}

}  // namespace afc::cli
