// `afc design --print-defaults --scheme NAME` for the four schemes frozen as given: a complete,
// commented afc-tune config whose controller section holds the seed example's parameters
// (examples/include/afc/examples/paper_parameters.hpp, the values the example's tuning target
// starts from) in the config's own forms: derived quantities left out (they are computed), initial
// weight matrices as one number or one row where every rule starts alike.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>

#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "afc/io/frozen_file.hpp"
#include "scheme_config.hpp"

namespace afc::cli {
namespace {

// The shortest of %.15g, %.16g, %.17g that reads back as `v`.
std::string exact(double v) {
  char buffer[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
    if (std::strtod(buffer, nullptr) == v)
      break;
  }
  std::string s = buffer;
  if (s.find_first_of(".eEn") == std::string::npos)
    s += ".0";
  return s;
}

// A matrix (list of rows) whose rows are all equal as that one row; one whose entries are all
// equal as that number; else unchanged. The config reads each form back to the full matrix.
nlohmann::json compact_matrix(const nlohmann::json& rows) {
  if (!rows.is_array() || rows.empty() || !rows[0].is_array())
    return rows;
  for (const auto& r : rows) {
    if (r != rows[0])
      return rows;
  }
  const nlohmann::json& row = rows[0];
  for (const auto& v : row) {
    if (v != row[0])
      return row;
  }
  return row.empty() ? rows : row[0];
}

// observer_it2_fnn's [w (2M), 1/2, 1/2] as the one number w.
nlohmann::json compact_network_theta(const nlohmann::json& theta) {
  if (!theta.is_array() || theta.size() < 3)
    return theta;
  const std::size_t n = theta.size();
  if (theta[n - 1] != 0.5 || theta[n - 2] != 0.5)
    return theta;
  for (std::size_t k = 0; k + 2 < n; ++k) {
    if (theta[k] != theta[0])
      return theta;
  }
  return theta[0];
}

// One key per line at `indent`, flow-style values, each after its comment (when one is given).
void write_mapping(std::ostringstream& y, const nlohmann::json& object, const std::string& indent,
                   const std::map<std::string, std::string>& comments) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    const auto comment = comments.find(it.key());
    if (comment != comments.end()) {
      std::istringstream lines(comment->second);
      std::string line;
      while (std::getline(lines, line))
        y << indent << "# " << line << "\n";
    }
    y << indent << it.key() << ": " << it.value().dump() << "\n";
  }
}

const std::map<std::string, std::string>& controller_comments() {
  static const std::map<std::string, std::string> c = {
      {"memberships",
       "The Gaussian sets: form unit_exponent exp(-((x - c) / w)^2) or half_exponent\n"
       "exp(-((x - c) / w)^2 / 2); one {centres, widths, shoulders} per input (required)."},
      {"lambda", "Sliding-surface slopes s_i = e_i' + lambda_i e_i, one per output, > 0."},
      {"k0", "Reaching-law gains s' = -K_0 s, one per output, > 0."},
      {"theta_f0",
       "Initial consequents of f: one number (every entry), one row (every rule) or the full\n"
       "matrix (one row per rule)."},
      {"theta_g0",
       "Initial consequents of g (row: theta_g11, theta_g12, ..., one column per (i, j)): one\n"
       "number, one row (every rule) or the full matrix."},
      {"theta_d0", "Initial consequents of the direct law: one number, one row or in full."},
      {"eta_f", "Learning rate of theta_f (>= 0)."},
      {"eta_g", "Learning rate of theta_g (>= 0)."},
      {"eta_0", "Learning rate of the robust term (>= 0)."},
      {"delta0", "Initial bound estimate of the robust term (>= 0)."},
      {"eps0", "Regularisation of the inverse of G_hat (> 0)."},
      {"epsbar_f", "Bounds of f's approximation error, one per output (>= 0)."},
      {"epsbar_g", "Bounds of g's approximation error, p x p (>= 0)."},
      {"guard", "||s||^2 below which the robust term is 0 (> 0)."},
      {"input_bound", "u_M of the tanh input bound (omit for none)."},
      {"kc", "Controller gains (companion, last row -kc^T; Hurwitz)."},
      {"ko", "Observer gains (A - ko C^T: first column -ko; Hurwitz)."},
      {"channels",
       "One per subsystem: the ST2FNNs of f and g (pair sets {centre_p, centre_q, narrow,\n"
       "wide}, inputs indexing z = [x_hat (p n), u_prev (p)], theta = [w_r, w_l, q_r, q_l] or\n"
       "one number w for w everywhere with q = 1/2); g_sets [] with known_g when g is known."},
      {"gamma_f", "Learning rate of the f estimate (>= 0)."},
      {"gamma_g", "Learning rate of the g estimate (>= 0)."},
      {"gamma_ef", "Learning rate of f's error bound (>= 0)."},
      {"gamma_eg", "Learning rate of g's error bound (>= 0)."},
      {"gamma_d", "Learning rate of the disturbance bound (>= 0)."},
      {"eps",
       "observer_it2_fnn: the compensator's small constant (> 0); hinf_tracking: the\n"
       "delay-term constants eps_j, one per delay term (> 0)."},
      {"bound_cap", "Largest value of the bound estimates (>= 0)."},
      {"weight_f_limit", "Projection box [-W, W] of the f weights (> 0)."},
      {"weight_g_min", "Lower end of the g weights' box (> 0: g_hat > 0)."},
      {"weight_g_max", "Upper end of the g weights' box (>= weight_g_min)."},
      {"compensator", "literal, exact or robust."},
      {"smoothing", "0: sgn(s); > 0: tanh(s / smoothing)."},
      {"error_signal", "oracle (x - x_hat) or output_only."},
      {"normalisation", "masked_renormalised, masked_full_denominator or unmasked."},
      {"k_a", "Dynamic threshold of the Petri tokens (0 turns them off)."},
      {"k_b", "Dynamic threshold slope."},
      {"initial_estimate", "x_hat(0), p n values."},
      {"alpha", "Weight of the indirect law in [0, 1]."},
      {"band_f", "Projection band {radius m, zeta in [1, 2]} of theta_f."},
      {"band_g", "Projection band of theta_g."},
      {"band_d", "Projection band of theta_d."},
      {"projection", "recommended or paper_literal."},
      {"mu", "Shifted gain of (8)-(9), > eps_g."},
      {"eps_g", "|det G_hat| below which k_G = 1 (> 0)."},
      {"rho", "Robust gains u_s = rho sat(e_o / varpi)."},
      {"varpi", "Boundary layers of the robust term."},
      {"feedback", "Error feedback F on e_bar = [e_theta', e_theta, e_psi]."},
      {"gamma", "Adaptation gain Gamma of the delay terms, r x r, symmetric positive definite."},
      {"reference_model",
       "psi_m''' + a2 psi_m'' + a1 psi_m' + a0 psi_m = b0 r_m (Hurwitz), theta_m = psi_m'."},
      {"fuzzy_neural",
       "The fuzzy-neural part of (55): enabled, memberships (3 inputs theta', theta, psi), law\n"
       "composite or gradient, c_hat(0) = initial_weight, P1(0) = initial_gain I, alpha0, k0,\n"
       "filter_rate, b_hat (!= 0)."},
  };
  return c;
}

// The controller section of `file` in the config's forms (scheme_config.hpp).
nlohmann::json config_controller(const io::FrozenFile& file) {
  nlohmann::json c = io::to_json(file).at("controller");
  for (const char* key : {"theta_f0", "theta_g0", "theta_d0"}) {
    if (c.contains(key))
      c[key] = compact_matrix(c[key]);
  }
  if (file.scheme == "observer_it2_fnn") {
    c.erase("Pc");
    c.erase("Po");
    for (auto& ch : c["channels"]) {
      ch["theta_f0"] = compact_network_theta(ch["theta_f0"]);
      ch["theta_g0"] = compact_network_theta(ch["theta_g0"]);
    }
  }
  if (file.scheme == "hinf_tracking")
    c.erase("bt_p");
  return c;
}

struct SchemeDefaults {
  std::string seed;      ///< which seed example's parameters
  std::string plant;     ///< the plant section (with its comments)
  std::string scenario;  ///< the scenario section
  std::string extra;     ///< controller keys the config adds (lyapunov_q), with comments
  std::string tuning;    ///< the tuning section
  io::FrozenFile file;
};

SchemeDefaults defaults_of(const std::string& scheme) {
  SchemeDefaults d;
  const std::string cost =
      "  # The cost: ise_weight ISE + effort_weight mean u^2, plus penalties (docs/config.md).\n"
      "  cost: {ise_weight: 1.0, effort_weight: 0.0}\n";
  if (scheme == "mimo_regularised_fuzzy") {
    d.seed =
        "seed 004, examples::seed004_params(150)\n# (the start of the seed004_two_link_robot "
        "target)";
    d.file = io::freeze(examples::seed004_params(150.0));
    d.plant =
        "# Seed 004's two-link arm (built in; preset seed004, x = [q1, q1', q2, q2']).\n"
        "plant:\n"
        "  type: planar_arm\n"
        "  preset: seed004\n";
    d.scenario =
        "scenario:\n"
        "  duration: 1.0\n"
        "  plant_step: 1.0e-4\n"
        "  initial_state: [0.5, 0.0, 0.25, 0.0]\n"
        "  references:\n"
        "    - {shape: sine, amplitude: 1.0, angular_frequency: 1.0}\n"
        "    - {shape: sine, amplitude: 1.0, angular_frequency: 1.0}\n"
        "  transient: 1.0\n";
    d.tuning = "tuning:\n  algorithm: LN_BOBYQA\n  max_evaluations: 30\n" + cost +
               "  parameters:\n"
               "    - {name: \"controller.lambda[0]\", min: 5.0, max: 60.0, scale: log}\n"
               "    - {name: \"controller.lambda[1]\", min: 5.0, max: 60.0, scale: log}\n"
               "    - {name: controller.eta_f, min: 0.05, max: 5.0, scale: log}\n";
  } else if (scheme == "observer_it2_fnn") {
    d.seed =
        "seed 001 Example 2, examples::seed001_example2_params()\n"
        "# (the start of the seed001_two_link_robot target)";
    d.file = io::freeze(examples::seed001_example2_params(), Eigen::MatrixXd::Identity(2, 2),
                        Eigen::MatrixXd::Identity(2, 2));
    d.plant =
        "# Seed 001 Example 2's two-link arm (built in; preset seed001: l_ce = 0.6).\n"
        "plant:\n"
        "  type: planar_arm\n"
        "  preset: seed001\n";
    d.extra =
        "  # Q_c and Q_o of A_c^T P_c + P_c A_c + Q_c = 0 and A_o^T P_o + P_o A_o + Q_o = 0: a\n"
        "  # number q (q I) or an n x n matrix each. afc solves Pc and Po from kc, ko and these\n"
        "  # (writing Pc or Po here is an error); the certificate records Q_c and Q_o.\n"
        "  lyapunov_q: {controller: 1.0, observer: 1.0}\n";
    d.scenario =
        "scenario:\n"
        "  duration: 2.0\n"
        "  plant_step: 1.0e-3\n"
        "  initial_state: [0.0, 0.0, 0.0, 0.0]\n"
        "  references:\n"
        "    - {shape: sine, amplitude: 1.0, angular_frequency: 1.0}\n"
        "    - {shape: sine, amplitude: 1.0, angular_frequency: 1.0}\n"
        "  transient: 1.0\n";
    d.tuning = "tuning:\n  algorithm: LN_BOBYQA\n  max_evaluations: 30\n" + cost +
               "  parameters:\n"
               "    - {name: controller.gamma_f, min: 1.0, max: 100.0, scale: log}\n"
               "    - {name: controller.gamma_g, min: 1.0, max: 100.0, scale: log}\n";
  } else if (scheme == "hybrid_petri_fnn") {
    d.seed =
        "seed 002 case 1, examples::seed002_case1_params(0.3)\n"
        "# (the start of the seed002_pendulum target)";
    d.file = io::freeze(examples::seed002_case1_params(0.3));
    const design::InvertedPendulumParams p;
    d.plant =
        "# The cart-pole of seeds 000 and 002 (built in).\n"
        "plant:\n"
        "  type: inverted_pendulum\n"
        "  cart_mass: " +
        exact(p.cart_mass) + "\n  pole_mass: " + exact(p.pole_mass) +
        "\n  half_length: " + exact(p.half_length) + "\n  gravity: " + exact(p.gravity) + "\n";
    d.scenario =
        "scenario:\n"
        "  duration: 4.0\n"
        "  plant_step: 1.0e-3\n"
        "  initial_state: [0.2, 0.0]\n"
        "  reference:\n"
        "    shape: sum\n"
        "    terms:\n"
        "      - {shape: sine, amplitude: 0.1, angular_frequency: 0.5}\n"
        "      - {shape: sine, amplitude: 0.1, angular_frequency: 1.0, phase: "
        "1.5707963267948966}\n"
        "  transient: 1.0\n";
    d.tuning = "tuning:\n  algorithm: LN_BOBYQA\n  max_evaluations: 30\n" + cost +
               "  parameters:\n"
               "    - {name: controller.alpha, min: 0.0, max: 1.0}\n"
               "    - {name: \"controller.rho[0]\", min: 0.5, max: 100.0, scale: log}\n";
  } else if (scheme == "hinf_tracking") {
    d.seed =
        "seed 003, examples::seed003_params(0.1, 1e-3) with\n"
        "# seed003_fuzzy_neural(composite) (the start of the seed003_gyroscope target)";
    runtime::HInfinityTrackingParams p = examples::seed003_params(0.1, 1e-3);
    p.fuzzy_neural = examples::seed003_fuzzy_neural(runtime::FuzzyNeuralLaw::kComposite);
    d.file = io::freeze(p);
    d.plant =
        "# Seed 003's gyroscope surrogate (built in; x = [theta, theta', psi], the delayed-state\n"
        "# disturbance with h = 0.02 s).\n"
        "plant:\n"
        "  type: gyroscope_surrogate\n";
    d.extra =
        "  # Q of Lambda^T P + P Lambda + Q = 0 for the error dynamics Lambda = [-feedback; 1 0 "
        "0;\n"
        "  # 0 1 0] of e_bar = [e_theta', e_theta, e_psi]: a number q (q I) or a 3 x 3 matrix.\n"
        "  # afc computes bt_p = B^T P with B = [1 0 1]^T (seed 003 specs 3.5; writing bt_p here\n"
        "  # is an error).\n"
        "  lyapunov_q: 1.0\n";
    d.scenario =
        "# r_m = 125 is the input of the controller's reference model (psi_m -> 1); the cost\n"
        "# measures psi - psi_m (docs/config.md). w = 2 sin t as in seed 003.\n"
        "scenario:\n"
        "  duration: 1.0\n"
        "  plant_step: 1.0e-4\n"
        "  initial_state: [0.0, 0.0, 0.0]\n"
        "  reference: {shape: constant, offset: 125.0}\n"
        "  disturbance: {shape: sine, amplitude: 2.0, angular_frequency: 1.0}\n"
        "  transient: 0.5\n";
    d.tuning = "tuning:\n  algorithm: LN_BOBYQA\n  max_evaluations: 20\n" +
               std::string(
                   "  # The cost: ise_weight ISE + effort_weight mean u^2, plus penalties.\n"
                   "  cost: {ise_weight: 10000.0, effort_weight: 0.001}\n") +
               "  parameters:\n"
               "    - {name: controller.rho, min: 0.02, max: 1.0, scale: log}\n";
  } else {
    throw std::invalid_argument("--scheme: no defaults for '" + scheme + "'");
  }
  return d;
}

}  // namespace

std::string default_scheme_config(const std::string& scheme) {
  const SchemeDefaults d = defaults_of(scheme);
  const nlohmann::json frozen = io::to_json(d.file);
  std::ostringstream y;
  y << "# afc-tune config for scheme " << scheme << " (afc design --print-defaults --scheme "
    << scheme
    << ";\n"
       "# docs/config.md). The controller holds the parameters of\n"
       "# "
    << d.seed
    << ".\n"
       "# Its keys are those of a frozen file's controller object, less what afc computes.\n"
       "format: afc-tune\n"
       "version: 1\n"
       "name: "
    << scheme
    << "_defaults\n"
       "\n"
    << d.plant << "\n"
    << "# The closed-loop simulation every candidate is priced on (docs/config.md).\n"
    << d.scenario << "\n"
    << "controller:\n"
       "  # The scheme (required).\n"
       "  scheme: "
    << scheme
    << "\n"
       "  # Controller period [s], a multiple of scenario.plant_step (required).\n"
       "  sample_time: "
    << exact(frozen.at("sample_time").get<double>()) << "\n"
    << d.extra;
  write_mapping(y, config_controller(d.file), "  ", controller_comments());
  y << "\n"
       "# The search: one stage over path tunables of the controller section (any numeric\n"
       "# field, e.g. controller.lambda[0]). algorithm: a derivative-free NLopt algorithm\n"
       "# (LN_*, GN_*; afc list), ipopt_fd (Ipopt, central-difference gradients) or ceres_lm\n"
       "# (Levenberg-Marquardt on the nominal run's tracking errors; no scenarios).\n"
    << d.tuning;
  return y.str();
}

}  // namespace afc::cli
