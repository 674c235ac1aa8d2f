#include "afc/io/frozen_file.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>

#include "afc/io/atomic_file.hpp"
#include "afc/io/json_field.hpp"
#include "afc/io/sha256.hpp"
#include "afc/runtime/math/companion.hpp"

namespace afc::io {
namespace {

using runtime::AdaptationLaw;
using runtime::CompensatorForm;
using runtime::GaussianForm;
using runtime::GpRobustFnnParams;
using runtime::HInfinityTrackingParams;
using runtime::HybridPetriFnnParams;
using runtime::ImprovedProjectionMode;
using runtime::InputPartition;
using runtime::MimoRegularisedFuzzyParams;
using runtime::NominalPoint;
using runtime::ObservationErrorSignal;
using runtime::ObserverIt2FnnChannel;
using runtime::ObserverIt2FnnParams;
using runtime::PairPartition;
using runtime::ProjectionBand;
using runtime::UnfiredRuleNormalisation;

// Largest relative Lyapunov residual the loader accepts. A Bartels-Stewart solution sits near
// 1e-16; 1e-10 leaves room for any sound solver while catching an edited P, Q or kappa.
constexpr double kResidualTolerance = 1e-10;
// How closely a figure stated in a certificate must agree with the one recomputed on load,
// relative to the scale of the matrix it describes (symmetric eigenvalues are accurate to about
// machine epsilon times that scale; see abscissa_tolerance for the others).
constexpr double kStatedTolerance = 1e-6;
// More rules than this is a corrupted or hostile file, not a controller (and would overflow).
constexpr double kMaxRules = 1e7;

enum SchemeIndex : std::size_t {
  kGpRobustFnn = 0,
  kMimoRegularisedFuzzy = 1,
  kObserverIt2Fnn = 2,
  kHybridPetriFnn = 3,
  kHInfinityTracking = 4,
};

std::string format_number(double v) {
  std::ostringstream s;
  s << std::setprecision(12) << v;
  return s.str();
}

// ---------------------------------------------------------------------------------------------
// Shared pieces

std::optional<JsonField> optional_key(const JsonField& object, const std::string& key);

const char* form_name(GaussianForm form) {
  return form == GaussianForm::kUnitExponent ? "unit_exponent" : "half_exponent";
}

nlohmann::json partitions_json(const std::vector<InputPartition>& partitions) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& p : partitions) {
    nlohmann::json in = {{"centres", p.centres}, {"widths", p.widths}};
    if (p.shoulders)  // written only when set, so files without shoulders are unchanged
      in["shoulders"] = true;
    inputs.push_back(in);
  }
  return inputs;
}

nlohmann::json memberships_json(GaussianForm form, const std::vector<InputPartition>& partitions) {
  return {{"form", form_name(form)}, {"inputs", partitions_json(partitions)}};
}

GaussianForm read_form(const JsonField& f) {
  return f.choice({"unit_exponent", "half_exponent"}) == 0 ? GaussianForm::kUnitExponent
                                                           : GaussianForm::kHalfExponent;
}

// Every input of a memberships.inputs list: centres, widths (> 0, one per centre), optional
// shoulders (default false: the outer sets do not saturate).
std::vector<InputPartition> read_partitions(const JsonField& inputs) {
  std::vector<InputPartition> out;
  for (std::size_t j = 0; j < inputs.size(); ++j) {
    const JsonField in = inputs.element(j);
    in.require_only({"centres", "widths", "shoulders"});
    runtime::InputPartition part;
    part.centres = in.at("centres").numbers();
    part.widths = in.at("widths").numbers();
    if (part.centres.empty())
      in.at("centres").fail("needs at least one fuzzy set");
    if (part.widths.size() != part.centres.size()) {
      in.at("widths").fail("expected " + std::to_string(part.centres.size()) +
                           " widths, one per centre");
    }
    for (std::size_t k = 0; k < part.widths.size(); ++k) {
      if (!(part.widths[k] > 0.0))
        in.at("widths").element(k).fail("must be > 0");
    }
    if (auto shoulders = optional_key(in, "shoulders"))
      part.shoulders = shoulders->boolean();
    out.push_back(std::move(part));
  }
  return out;
}

// memberships {form, inputs} with exactly `count` inputs; `what` names them in the message.
std::vector<InputPartition> read_memberships(const JsonField& m, std::size_t count,
                                             const std::string& what, GaussianForm& form) {
  m.require_only({"form", "inputs"});
  form = read_form(m.at("form"));
  const JsonField inputs = m.at("inputs");
  if (inputs.size() != count) {
    inputs.fail("expected " + what + " = " + std::to_string(count) + " inputs, got " +
                std::to_string(inputs.size()));
  }
  return read_partitions(inputs);
}

// Product of the set counts, failing on absurd sizes.
std::size_t grid_rules(const std::vector<InputPartition>& partitions, const JsonField& where) {
  double rules = 1.0;
  for (const auto& p : partitions)
    rules *= static_cast<double>(p.centres.size());
  if (rules > kMaxRules)
    where.fail("the grid has more than 10^7 rules");
  return static_cast<std::size_t>(rules);
}

double in_range(const JsonField& f, double lower, double upper) {
  const double v = f.number();
  if (!(v >= lower && v <= upper))
    f.fail("must lie in [" + format_number(lower) + ", " + format_number(upper) + "], got " +
           format_number(v));
  return v;
}

long integer_in(const JsonField& f, long lower, long upper) {
  const long v = f.integer();
  if (v < lower || v > upper)
    f.fail("must lie in [" + std::to_string(lower) + ", " + std::to_string(upper) + "]");
  return v;
}

// A vector of `size` entries, each > 0 (`positive`) or >= 0.
Eigen::VectorXd signed_vector(const JsonField& f, Eigen::Index size, bool positive,
                              const std::string& why = "") {
  const Eigen::VectorXd v = f.vector(size);
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    if (positive ? !(v[k] > 0.0) : !(v[k] >= 0.0)) {
      f.element(static_cast<std::size_t>(k))
          .fail(std::string(positive ? "must be > 0" : "must be >= 0") + ", got " +
                format_number(v[k]) + why);
    }
  }
  return v;
}

// An optional key: absent means "not given", an explicit null (a NaN or infinity written by a
// careless writer) is an error, not a silent default.
std::optional<JsonField> optional_key(const JsonField& object, const std::string& key) {
  if (object.json().is_object() && object.json().contains(key) && object.json()[key].is_null())
    return object.at(key);  // fails with the null message
  return object.find(key);
}

// Writes `value` under `key` unless it is +infinity (the "none" of output and input limits). A
// NaN or -infinity is written (as null) so that loading it back fails instead of dropping it.
void put_limit(nlohmann::json& j, const char* key, double value) {
  if (!(value == std::numeric_limits<double>::infinity()))
    j[key] = value;
}

bool is_symmetric(const Eigen::MatrixXd& m) {
  return (m - m.transpose()).norm() <= 1e-12 * m.norm();
}

bool is_positive_definite(const Eigen::MatrixXd& m) {
  return Eigen::LLT<Eigen::MatrixXd>(m).info() == Eigen::Success;
}

double min_eigenvalue(const Eigen::MatrixXd& symmetric) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(symmetric, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .minCoeff();
}

// The stated figure f must agree with the recomputed `actual` to `tolerance` relative to `scale`.
void check_stated(const JsonField& f, double actual, double scale,
                  double tolerance = kStatedTolerance) {
  const double stated = f.number();
  if (!(std::abs(stated - actual) <= tolerance * std::max(std::abs(actual), scale))) {
    f.fail("states " + format_number(stated) + " but the stored parameters give " +
           format_number(actual));
  }
}

// Relative accuracy of the spectral abscissa of an n x n matrix: a root of multiplicity m moves by
// up to about (machine epsilon)^(1/m) times the matrix scale, and gains placed as (s + a)^n are
// common, so two sound eigensolvers may disagree that much (1.5e-8 for n = 2, 6e-6 for n = 3).
double abscissa_tolerance(const Eigen::MatrixXd& a) {
  const double n = static_cast<double>(std::max<Eigen::Index>(a.rows(), 1));
  return std::max(kStatedTolerance,
                  10.0 * std::pow(std::numeric_limits<double>::epsilon(), 1.0 / n));
}

// The stated spectral abscissa f of `a` against the recomputed one.
void check_stated_abscissa(const JsonField& f, const Eigen::MatrixXd& a, double actual) {
  check_stated(f, actual, a.norm(), abscissa_tolerance(a));
}

// A stated relative residual: a number in [0, kResidualTolerance].
void check_stated_residual(const JsonField& f) {
  const double stated = f.number();
  if (!(stated >= 0.0 && stated <= kResidualTolerance))
    f.fail("must lie in [0, " + format_number(kResidualTolerance) + "], got " +
           format_number(stated));
}

// Runs a scheme's validate() and turns its std::invalid_argument("field: reason") into
// InputError(source, "controller.field", reason).
template <typename Validate>
void run_validation(const std::string& source, Validate&& validate) {
  try {
    validate();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const std::size_t colon = what.find(": ");
    if (colon == std::string::npos)
      throw InputError(source, "controller", what);
    const std::string field = what.substr(0, colon);
    throw InputError(source, field == "sample_time" ? field : "controller." + field,
                     what.substr(colon + 2));
  }
}

// A certificate the reader computes instead of reading it (read_controller_object): Q_c, Q_o of
// observer_it2_fnn with the JSON and field they are reported under.
struct ComputedCertificate {
  Eigen::MatrixXd qc, qo;
  nlohmann::json qc_json, qo_json;
  std::string qc_field, qo_field;
};

// ---------------------------------------------------------------------------------------------
// gp_robust_fnn (seed 000)

const char* law_name(AdaptationLaw law) {
  return law == AdaptationLaw::kGradient ? "gradient" : "generalized_projection";
}

const char* nominal_name(NominalPoint p) {
  switch (p) {
    case NominalPoint::kAffine:
      return "affine";
    case NominalPoint::kPreviousSample:
      return "previous_sample";
    case NominalPoint::kPreviousInput:
      return "previous_input";
    case NominalPoint::kFixed:
      return "fixed";
  }
  return "affine";
}

nlohmann::json controller_json(const GpRobustFnnParams& c) {
  nlohmann::json nominal = {{"policy", nominal_name(c.nominal_point)}};
  if (c.nominal_point == NominalPoint::kFixed) {
    nominal["x0"] = to_json_array(c.fixed_x0);
    nominal["u0"] = c.fixed_u0;
  }
  nlohmann::json j = {
      {"memberships", memberships_json(c.membership_form, c.partitions)},
      {"kappa", to_json_array(c.kappa)},
      {"P", to_json_rows(c.lyapunov_p)},
      {"Q", to_json_rows(c.lyapunov_q)},
      {"initial_consequents", to_json_rows(c.initial_consequents)},
      {"adaptation",
       {{"law", law_name(c.law)},
        {"learning_rate", c.learning_rate},
        {"zeta", c.zeta},
        {"radii", to_json_array(c.radii)},
        {"clip_to_outer_radius", c.clip_to_outer_radius}}},
      {"robust", {{"switching_gain", c.switching_gain}, {"boundary_layer", c.boundary_layer}}},
      {"b_hat", {{"floor", c.b_hat_floor}, {"projection", c.b_hat_projection}}},
      {"nominal_point", nominal},
  };
  if (std::isfinite(c.output_limit))
    j["output_limit"] = c.output_limit;
  return j;
}

nlohmann::json certificate_json(const Certificate& c) {
  return {{"equation", c.equation},
          {"relative_residual", c.relative_residual},
          {"p_min_eigenvalue", c.p_min_eigenvalue},
          {"q_min_eigenvalue", c.q_min_eigenvalue},
          {"lambda_max_real_part", c.lambda_max_real_part}};
}

nlohmann::json dimensions_json(const GpRobustFnnParams& c) {
  return {{"order", c.order},
          {"inputs", c.partitions.size()},
          {"rules", c.rule_count()},
          {"consequent_outputs", c.order + 2}};
}

GpRobustFnnParams read_controller(const JsonField& root, int order, double sample_time) {
  const JsonField c = root.at("controller");
  c.require_only({"memberships", "kappa", "P", "Q", "initial_consequents", "adaptation", "robust",
                  "b_hat", "nominal_point", "output_limit"});
  GpRobustFnnParams p;
  p.order = order;
  p.sample_time = sample_time;
  const Eigen::Index n = order;

  const JsonField m = c.at("memberships");
  m.require_only({"form", "inputs"});
  p.membership_form = read_form(m.at("form"));
  const JsonField inputs = m.at("inputs");
  if (inputs.size() != static_cast<std::size_t>(n + 1)) {
    inputs.fail("expected n + 1 = " + std::to_string(n + 1) + " inputs (x_0 and u_0), got " +
                std::to_string(inputs.size()));
  }
  p.partitions = read_partitions(inputs);

  p.kappa = c.at("kappa").vector(n);
  p.lyapunov_p = c.at("P").matrix(n, n);
  p.lyapunov_q = c.at("Q").matrix(n, n);
  p.initial_consequents =
      c.at("initial_consequents").matrix(static_cast<std::ptrdiff_t>(p.rule_count()), n + 2);

  const JsonField a = c.at("adaptation");
  a.require_only({"law", "learning_rate", "zeta", "radii", "clip_to_outer_radius"});
  p.law = a.at("law").choice({"gradient", "generalized_projection"}) == 0
              ? AdaptationLaw::kGradient
              : AdaptationLaw::kGeneralizedProjection;
  p.learning_rate = a.at("learning_rate").positive();
  p.zeta = a.at("zeta").number();
  if (!(p.zeta >= 1.0 && p.zeta <= 2.0))
    a.at("zeta").fail("must lie in [1, 2]");
  p.radii = a.at("radii").vector(n + 2);
  for (Eigen::Index k = 0; k < n + 2; ++k) {
    if (!(p.radii[k] > 0.0))
      a.at("radii").element(static_cast<std::size_t>(k)).fail("must be > 0");
  }
  p.clip_to_outer_radius = a.at("clip_to_outer_radius").boolean();

  const JsonField r = c.at("robust");
  r.require_only({"switching_gain", "boundary_layer"});
  p.switching_gain = r.at("switching_gain").number_at_least(0.0);
  p.boundary_layer = r.at("boundary_layer").number_at_least(0.0);

  const JsonField b = c.at("b_hat");
  b.require_only({"floor", "projection"});
  p.b_hat_floor = b.at("floor").positive();
  p.b_hat_projection = b.at("projection").boolean();

  const JsonField np = c.at("nominal_point");
  np.require_only({"policy", "x0", "u0"});
  static const NominalPoint kPolicies[] = {NominalPoint::kAffine, NominalPoint::kPreviousSample,
                                           NominalPoint::kPreviousInput, NominalPoint::kFixed};
  p.nominal_point =
      kPolicies[np.at("policy").choice({"affine", "previous_sample", "previous_input", "fixed"})];
  if (p.nominal_point == NominalPoint::kFixed) {
    p.fixed_x0 = np.at("x0").vector(n);
    p.fixed_u0 = np.at("u0").number();
  }
  if (auto limit = c.find("output_limit"))
    p.output_limit = limit->positive();
  return p;
}

// Recomputes the certificate from the stored matrices instead of trusting the stored numbers.
void verify_certificate(const JsonField& root, const GpRobustFnnParams& p) {
  const JsonField c = root.at("controller");
  const double asymmetry = (p.lyapunov_p - p.lyapunov_p.transpose()).norm();
  if (asymmetry > 1e-12 * p.lyapunov_p.norm())
    c.at("P").fail("is not symmetric");
  if (Eigen::LLT<Eigen::MatrixXd>(p.lyapunov_p).info() != Eigen::Success) {
    c.at("P").fail("is not positive definite");
  }
  if ((p.lyapunov_q - p.lyapunov_q.transpose()).norm() > 1e-12 * p.lyapunov_q.norm() ||
      Eigen::LLT<Eigen::MatrixXd>(p.lyapunov_q).info() != Eigen::Success) {
    c.at("Q").fail("must be symmetric positive definite");
  }
  const double residual = lyapunov_relative_residual(p.kappa, p.lyapunov_p, p.lyapunov_q);
  if (!(residual <= kResidualTolerance)) {
    std::ostringstream s;
    s << "does not solve Lambda^T P + P Lambda + Q = 0 for the stored kappa and Q (relative "
         "residual "
      << residual << " > " << kResidualTolerance << ")";
    c.at("P").fail(s.str());
  }
  // The figures the certificate states must be the ones the stored parameters give: a stale or
  // edited certificate is rejected by name, as for every other scheme.
  const JsonField stated = root.at("certificate");
  if (stated.at("equation").string() != Certificate{}.equation)
    stated.at("equation").fail("must be '" + Certificate{}.equation + "'");
  check_stated_residual(stated.at("relative_residual"));
  check_stated(stated.at("p_min_eigenvalue"), min_eigenvalue(p.lyapunov_p), p.lyapunov_p.norm());
  check_stated(stated.at("q_min_eigenvalue"), min_eigenvalue(p.lyapunov_q), p.lyapunov_q.norm());
  const Eigen::MatrixXd lambda = runtime::companion_matrix(p.kappa);
  check_stated_abscissa(stated.at("lambda_max_real_part"), lambda, spectral_abscissa(lambda));
}

Certificate read_certificate(const JsonField& root) {
  const JsonField c = root.at("certificate");
  c.require_only({"equation", "relative_residual", "p_min_eigenvalue", "q_min_eigenvalue",
                  "lambda_max_real_part"});
  Certificate out;
  out.equation = c.at("equation").string();
  out.relative_residual = c.at("relative_residual").number_at_least(0.0);
  out.p_min_eigenvalue = c.at("p_min_eigenvalue").positive();
  out.q_min_eigenvalue = c.at("q_min_eigenvalue").positive();
  out.lambda_max_real_part = c.at("lambda_max_real_part").number();
  if (!(out.lambda_max_real_part < 0.0))
    c.at("lambda_max_real_part").fail("Lambda is not Hurwitz");
  return out;
}

void parse_gp_robust_fnn(const JsonField& root, double sample_time, FrozenFile& out) {
  const JsonField dims = root.at("dimensions");
  dims.require_only({"order", "inputs", "rules", "consequent_outputs"});
  const long order = dims.at("order").integer();
  if (order < 1 || order > 64)
    dims.at("order").fail("must lie in [1, 64]");
  GpRobustFnnParams c = read_controller(root, static_cast<int>(order), sample_time);
  if (dims.at("inputs").integer() != static_cast<long>(c.partitions.size())) {
    dims.at("inputs").fail("does not match controller.memberships.inputs");
  }
  if (dims.at("rules").integer() != static_cast<long>(c.rule_count())) {
    dims.at("rules").fail("does not match the product of the fuzzy-set counts");
  }
  if (dims.at("consequent_outputs").integer() != order + 2) {
    dims.at("consequent_outputs").fail("must be order + 2");
  }
  verify_certificate(root, c);
  out.certificate = read_certificate(root);
  try {
    runtime::GpRobustFnnController<double>::validate(c);
  } catch (const std::invalid_argument& e) {
    throw InputError(root.file(), "controller", e.what());
  }
  out.controller = std::move(c);
}

// ---------------------------------------------------------------------------------------------
// mimo_regularised_fuzzy (seed 004)

nlohmann::json controller_json(const MimoRegularisedFuzzyParams& c) {
  nlohmann::json j = {
      {"memberships", memberships_json(c.membership_form, c.partitions)},
      {"lambda", to_json_array(c.lambda)},
      {"k0", to_json_array(c.k0)},
      {"theta_f0", to_json_rows(c.theta_f0)},
      {"theta_g0", to_json_rows(c.theta_g0)},
      {"eta_f", c.eta_f},
      {"eta_g", c.eta_g},
      {"eta_0", c.eta_0},
      {"delta0", c.delta0},
      {"eps0", c.eps0},
      {"epsbar_f", to_json_array(c.epsbar_f)},
      {"epsbar_g", to_json_rows(c.epsbar_g)},
      {"guard", c.guard},
  };
  put_limit(j, "input_bound", c.input_bound);
  return j;
}

nlohmann::json dimensions_json(const MimoRegularisedFuzzyParams& c) {
  std::size_t h = 1;
  for (const auto& p : c.partitions)
    h *= p.centres.size();
  return {{"outputs", c.outputs}, {"inputs", c.partitions.size()}, {"rules", h}};
}

nlohmann::json certificate_json(const MimoRegularisedFuzzyCertificate& c) {
  return {{"lambda_min", c.lambda_min}, {"k0_min", c.k0_min}};
}

void parse_mimo_regularised_fuzzy(const JsonField& root, double sample_time, FrozenFile& out,
                                  const ComputedCertificate* computed = nullptr) {
  const JsonField dims = root.at("dimensions");
  dims.require_only({"outputs", "inputs", "rules"});
  MimoRegularisedFuzzyParams p;
  p.outputs = static_cast<int>(integer_in(dims.at("outputs"), 1, 8));
  p.sample_time = sample_time;
  const Eigen::Index n = p.outputs;

  const JsonField c = root.at("controller");
  c.require_only({"memberships", "lambda", "k0", "theta_f0", "theta_g0", "eta_f", "eta_g", "eta_0",
                  "delta0", "eps0", "epsbar_f", "epsbar_g", "guard", "input_bound"});
  p.partitions = read_memberships(c.at("memberships"), static_cast<std::size_t>(2 * n),
                                  "2 p (one per state q_i, q_i')", p.membership_form);
  const std::size_t h = grid_rules(p.partitions, c.at("memberships").at("inputs"));
  if (dims.at("inputs").integer() != static_cast<long>(p.partitions.size()))
    dims.at("inputs").fail("does not match controller.memberships.inputs");
  if (dims.at("rules").integer() != static_cast<long>(h))
    dims.at("rules").fail("does not match the product of the fuzzy-set counts");

  p.lambda = signed_vector(c.at("lambda"), n, true, " (s = e' + lambda e must be stable)");
  p.k0 = signed_vector(c.at("k0"), n, true, " (the reaching law s' = -K_0 s must be stable)");
  const auto rows = static_cast<std::ptrdiff_t>(h);
  p.theta_f0 = c.at("theta_f0").matrix(rows, n);
  p.theta_g0 = c.at("theta_g0").matrix(rows, n * n);
  p.eta_f = c.at("eta_f").number_at_least(0.0);
  p.eta_g = c.at("eta_g").number_at_least(0.0);
  p.eta_0 = c.at("eta_0").number_at_least(0.0);
  p.delta0 = c.at("delta0").number_at_least(0.0);
  p.eps0 = c.at("eps0").positive();
  p.epsbar_f = signed_vector(c.at("epsbar_f"), n, false);
  p.epsbar_g = c.at("epsbar_g").matrix(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!(p.epsbar_g(i, j) >= 0.0)) {
        c.at("epsbar_g")
            .element(static_cast<std::size_t>(i))
            .element(static_cast<std::size_t>(j))
            .fail("must be >= 0, got " + format_number(p.epsbar_g(i, j)));
      }
    }
  }
  p.guard = c.at("guard").positive();
  if (auto bound = optional_key(c, "input_bound"))
    p.input_bound = bound->positive();

  // Certificate: recomputed, and the stated figures must agree.
  const MimoRegularisedFuzzyCertificate actual = certify(p);
  if (computed) {
    run_validation(root.file(),
                   [&] { runtime::MimoRegularisedFuzzyController<double>::validate(p); });
    out.controller = std::move(p);
    out.certificate = actual;
    return;
  }
  const JsonField cert = root.at("certificate");
  cert.require_only({"lambda_min", "k0_min"});
  check_stated(cert.at("lambda_min"), actual.lambda_min, 0.0);
  check_stated(cert.at("k0_min"), actual.k0_min, 0.0);

  run_validation(root.file(),
                 [&] { runtime::MimoRegularisedFuzzyController<double>::validate(p); });
  MimoRegularisedFuzzyCertificate stated;
  stated.lambda_min = cert.at("lambda_min").number();
  stated.k0_min = cert.at("k0_min").number();
  out.controller = std::move(p);
  out.certificate = stated;
}

// ---------------------------------------------------------------------------------------------
// observer_it2_fnn (seed 001)

const char* compensator_name(CompensatorForm f) {
  switch (f) {
    case CompensatorForm::kLiteral:
      return "literal";
    case CompensatorForm::kExact:
      return "exact";
    case CompensatorForm::kRobust:
      return "robust";
  }
  return "exact";
}

nlohmann::json pair_sets_json(const std::vector<PairPartition>& sets) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& s : sets) {
    out.push_back({{"centre_p", s.centre_p},
                   {"centre_q", s.centre_q},
                   {"narrow", s.narrow},
                   {"wide", s.wide}});
  }
  return out;
}

nlohmann::json controller_json(const ObserverIt2FnnParams& c) {
  nlohmann::json channels = nlohmann::json::array();
  for (const auto& ch : c.channels) {
    channels.push_back({{"f_sets", pair_sets_json(ch.f_sets)},
                        {"f_inputs", ch.f_inputs},
                        {"theta_f0", to_json_array(ch.theta_f0)},
                        {"g_sets", pair_sets_json(ch.g_sets)},
                        {"g_inputs", ch.g_inputs},
                        {"theta_g0", to_json_array(ch.theta_g0)},
                        {"known_g", ch.known_g}});
  }
  nlohmann::json j = {
      {"kc", to_json_array(c.kc)},
      {"ko", to_json_array(c.ko)},
      {"Pc", to_json_rows(c.pc)},
      {"Po", to_json_rows(c.po)},
      {"channels", channels},
      {"gamma_f", c.gamma_f},
      {"gamma_g", c.gamma_g},
      {"gamma_ef", c.gamma_ef},
      {"gamma_eg", c.gamma_eg},
      {"gamma_d", c.gamma_d},
      {"eps", c.eps},
      {"bound_cap", c.bound_cap},
      {"weight_f_limit", c.weight_f_limit},
      {"weight_g_min", c.weight_g_min},
      {"weight_g_max", c.weight_g_max},
      {"compensator", compensator_name(c.compensator)},
      {"smoothing", c.smoothing},
      {"error_signal",
       c.error_signal == ObservationErrorSignal::kOracle ? "oracle" : "output_only"},
  };
  put_limit(j, "output_limit", c.output_limit);
  return j;
}

nlohmann::json dimensions_json(const ObserverIt2FnnParams& c) {
  return {{"subsystems", c.subsystems}, {"order", c.order}};
}

nlohmann::json certificate_json(const ObserverIt2FnnCertificate& c) {
  return {{"Qc", to_json_rows(c.qc)},
          {"Qo", to_json_rows(c.qo)},
          {"pc_relative_residual", c.pc_relative_residual},
          {"po_relative_residual", c.po_relative_residual},
          {"pc_min_eigenvalue", c.pc_min_eigenvalue},
          {"po_min_eigenvalue", c.po_min_eigenvalue},
          {"ac_max_real_part", c.ac_max_real_part},
          {"ao_max_real_part", c.ao_max_real_part}};
}

// The sets of one ST2FNN: each {centre_p, centre_q ([] for a one-input set), narrow, wide} with
// 0 < narrow <= wide. Returns the sets; `arity` and `rules` receive their input and rule counts.
std::vector<PairPartition> read_pair_sets(const JsonField& list, std::size_t& arity,
                                          std::size_t& rules) {
  std::vector<PairPartition> out;
  arity = 0;
  double product = 1.0;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const JsonField s = list.element(k);
    s.require_only({"centre_p", "centre_q", "narrow", "wide"});
    PairPartition set;
    set.centre_p = s.at("centre_p").numbers();
    set.centre_q = s.at("centre_q").numbers();
    set.narrow = s.at("narrow").numbers();
    set.wide = s.at("wide").numbers();
    const std::size_t m = set.centre_p.size();
    if (m == 0)
      s.at("centre_p").fail("needs at least one fuzzy set");
    if (!set.centre_q.empty() && set.centre_q.size() != m) {
      s.at("centre_q")
          .fail("expected " + std::to_string(m) +
                " centres like centre_p (or [] for a one-input set)");
    }
    if (set.narrow.size() != m)
      s.at("narrow").fail("expected " + std::to_string(m) + " widths, one per centre");
    if (set.wide.size() != m)
      s.at("wide").fail("expected " + std::to_string(m) + " widths, one per centre");
    for (std::size_t j = 0; j < m; ++j) {
      if (!(set.narrow[j] > 0.0))
        s.at("narrow").element(j).fail("must be > 0, got " + format_number(set.narrow[j]));
      if (!(set.wide[j] >= set.narrow[j])) {
        s.at("wide").element(j).fail("must be >= narrow[" + std::to_string(j) +
                                     "] = " + format_number(set.narrow[j]) + ", got " +
                                     format_number(set.wide[j]));
      }
    }
    arity += set.arity();
    product *= static_cast<double>(m);
    out.push_back(std::move(set));
  }
  if (product > kMaxRules)
    list.fail("the network has more than 10^7 rules");
  rules = static_cast<std::size_t>(product);
  return out;
}

// One ST2FNN of a channel (prefix "f" or "g"): sets, input indices, initial parameters
// [w_r (M), w_l (M), q_r, q_l] with the weights inside [lower, upper] and the q's in [0, 1].
void read_network(const JsonField& ch, const std::string& prefix, int signals, double lower,
                  double upper, std::vector<PairPartition>& sets, std::vector<int>& inputs,
                  Eigen::VectorXd& theta) {
  const JsonField set_list = ch.at(prefix + "_sets");
  std::size_t arity = 0, rules = 0;
  sets = read_pair_sets(set_list, arity, rules);
  if (sets.empty())
    set_list.fail("needs at least one membership set");
  const JsonField in = ch.at(prefix + "_inputs");
  const std::vector<long> indices = in.integers();
  if (indices.size() != arity) {
    in.fail("expected " + std::to_string(arity) + " signal indices, one per set input, got " +
            std::to_string(indices.size()));
  }
  inputs.clear();
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (indices[k] < 0 || indices[k] >= signals) {
      in.element(k).fail("must index z = [x_hat (p n), u_prev (p)], i.e. lie in [0, " +
                         std::to_string(signals - 1) + "]");
    }
    inputs.push_back(static_cast<int>(indices[k]));
  }
  const JsonField t = ch.at("theta_" + prefix + "0");
  theta = t.vector(static_cast<std::ptrdiff_t>(2 * rules + 2));
  const auto weights = static_cast<Eigen::Index>(2 * rules);
  for (Eigen::Index k = 0; k < theta.size(); ++k) {
    const bool weight = k < weights;
    const double lo = weight ? lower : 0.0, hi = weight ? upper : 1.0;
    if (!(theta[k] >= lo && theta[k] <= hi)) {
      t.element(static_cast<std::size_t>(k))
          .fail(std::string(weight ? "weight" : "q") + " must lie in [" + format_number(lo) + ", " +
                format_number(hi) + "], got " + format_number(theta[k]) +
                (weight ? " (the projection box)" : ""));
    }
  }
}

// Recomputes A^T P + P A + Q = 0: P, Q symmetric positive definite and the residual small.
void verify_lyapunov(const JsonField& p_field, const JsonField& q_field, const Eigen::MatrixXd& a,
                     const Eigen::MatrixXd& p, const Eigen::MatrixXd& q,
                     const std::string& equation) {
  if (!is_symmetric(p))
    p_field.fail("is not symmetric");
  if (!is_positive_definite(p))
    p_field.fail("is not positive definite");
  if (!is_symmetric(q) || !is_positive_definite(q))
    q_field.fail("must be symmetric positive definite");
  const double residual = lyapunov_relative_residual_of(a, p, q);
  if (!(residual <= kResidualTolerance)) {
    std::ostringstream s;
    s << "does not solve " << equation << " for the stored gains and " << q_field.path()
      << " (relative residual " << residual << " > " << kResidualTolerance << ")";
    p_field.fail(s.str());
  }
}

void parse_observer_it2_fnn(const JsonField& root, double sample_time, FrozenFile& out,
                            const ComputedCertificate* computed = nullptr) {
  const JsonField dims = root.at("dimensions");
  dims.require_only({"subsystems", "order"});
  ObserverIt2FnnParams p;
  p.subsystems = static_cast<int>(integer_in(dims.at("subsystems"), 1, 8));
  p.order = static_cast<int>(integer_in(dims.at("order"), 1, 8));
  p.sample_time = sample_time;
  const Eigen::Index n = p.order;

  const JsonField c = root.at("controller");
  c.require_only({"kc", "ko", "Pc", "Po", "channels", "gamma_f", "gamma_g", "gamma_ef", "gamma_eg",
                  "gamma_d", "eps", "bound_cap", "weight_f_limit", "weight_g_min", "weight_g_max",
                  "compensator", "smoothing", "error_signal", "output_limit"});
  p.kc = c.at("kc").vector(n);
  p.ko = c.at("ko").vector(n);
  p.pc = c.at("Pc").matrix(n, n);
  p.po = c.at("Po").matrix(n, n);
  p.gamma_f = c.at("gamma_f").number_at_least(0.0);
  p.gamma_g = c.at("gamma_g").number_at_least(0.0);
  p.gamma_ef = c.at("gamma_ef").number_at_least(0.0);
  p.gamma_eg = c.at("gamma_eg").number_at_least(0.0);
  p.gamma_d = c.at("gamma_d").number_at_least(0.0);
  p.eps = c.at("eps").positive();
  p.bound_cap = c.at("bound_cap").number_at_least(0.0);
  p.weight_f_limit = c.at("weight_f_limit").positive();
  p.weight_g_min = c.at("weight_g_min").positive();
  p.weight_g_max = c.at("weight_g_max").number();
  if (!(p.weight_g_max >= p.weight_g_min)) {
    c.at("weight_g_max")
        .fail("must be >= weight_g_min = " + format_number(p.weight_g_min) + ", got " +
              format_number(p.weight_g_max));
  }
  static const CompensatorForm kForms[] = {CompensatorForm::kLiteral, CompensatorForm::kExact,
                                           CompensatorForm::kRobust};
  p.compensator = kForms[c.at("compensator").choice({"literal", "exact", "robust"})];
  p.smoothing = c.at("smoothing").number_at_least(0.0);
  p.error_signal = c.at("error_signal").choice({"oracle", "output_only"}) == 0
                       ? ObservationErrorSignal::kOracle
                       : ObservationErrorSignal::kOutputOnly;
  if (auto limit = optional_key(c, "output_limit"))
    p.output_limit = limit->positive();

  const JsonField channels = c.at("channels");
  if (channels.size() != static_cast<std::size_t>(p.subsystems)) {
    channels.fail("expected p = " + std::to_string(p.subsystems) +
                  " channels (one per subsystem), got " + std::to_string(channels.size()));
  }
  const int signals = p.subsystems * (p.order + 1);
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const JsonField ch = channels.element(i);
    ch.require_only(
        {"f_sets", "f_inputs", "theta_f0", "g_sets", "g_inputs", "theta_g0", "known_g"});
    ObserverIt2FnnChannel channel;
    read_network(ch, "f", signals, -p.weight_f_limit, p.weight_f_limit, channel.f_sets,
                 channel.f_inputs, channel.theta_f0);
    channel.known_g = ch.at("known_g").number();
    if (ch.at("g_sets").size() == 0) {
      // g known: u = g^{-1} [...]
      if (ch.at("g_inputs").size() != 0)
        ch.at("g_inputs").fail("must be empty when g is known (g_sets is empty)");
      if (ch.at("theta_g0").size() != 0)
        ch.at("theta_g0").fail("must be empty when g is known (g_sets is empty)");
      if (!(channel.known_g != 0.0))
        ch.at("known_g").fail("must be non-zero when g is known (g_sets is empty)");
    } else {
      read_network(ch, "g", signals, p.weight_g_min, p.weight_g_max, channel.g_sets,
                   channel.g_inputs, channel.theta_g0);
    }
    p.channels.push_back(std::move(channel));
  }

  // Certificate: both Lyapunov equations recomputed from the stored gains, P's and Q's.
  if (computed) {
    // Pc and Po were solved by the caller for its Q's; the same checks apply to them.
    const JsonField qc_field(computed->qc_json, root.file(), computed->qc_field);
    const JsonField qo_field(computed->qo_json, root.file(), computed->qo_field);
    verify_lyapunov(c.at("Pc"), qc_field, runtime::companion_matrix(p.kc), p.pc, computed->qc,
                    "Ac^T Pc + Pc Ac + Qc = 0");
    verify_lyapunov(c.at("Po"), qo_field, observer_matrix(p.ko), p.po, computed->qo,
                    "Ao^T Po + Po Ao + Qo = 0");
    run_validation(root.file(), [&] { runtime::ObserverIt2FnnController<double>::validate(p); });
    out.certificate = certify(p, computed->qc, computed->qo);
    out.controller = std::move(p);
    return;
  }
  const JsonField cert = root.at("certificate");
  cert.require_only({"Qc", "Qo", "pc_relative_residual", "po_relative_residual",
                     "pc_min_eigenvalue", "po_min_eigenvalue", "ac_max_real_part",
                     "ao_max_real_part"});
  const Eigen::MatrixXd qc = cert.at("Qc").matrix(n, n), qo = cert.at("Qo").matrix(n, n);
  verify_lyapunov(c.at("Pc"), cert.at("Qc"), runtime::companion_matrix(p.kc), p.pc, qc,
                  "Ac^T Pc + Pc Ac + Qc = 0");
  verify_lyapunov(c.at("Po"), cert.at("Qo"), observer_matrix(p.ko), p.po, qo,
                  "Ao^T Po + Po Ao + Qo = 0");
  const ObserverIt2FnnCertificate actual = certify(p, qc, qo);
  check_stated_residual(cert.at("pc_relative_residual"));
  check_stated_residual(cert.at("po_relative_residual"));
  check_stated(cert.at("pc_min_eigenvalue"), actual.pc_min_eigenvalue, p.pc.norm());
  check_stated(cert.at("po_min_eigenvalue"), actual.po_min_eigenvalue, p.po.norm());
  check_stated_abscissa(cert.at("ac_max_real_part"), runtime::companion_matrix(p.kc),
                        actual.ac_max_real_part);
  check_stated_abscissa(cert.at("ao_max_real_part"), observer_matrix(p.ko),
                        actual.ao_max_real_part);

  run_validation(root.file(), [&] { runtime::ObserverIt2FnnController<double>::validate(p); });
  ObserverIt2FnnCertificate stated = actual;
  stated.pc_relative_residual = cert.at("pc_relative_residual").number();
  stated.po_relative_residual = cert.at("po_relative_residual").number();
  stated.pc_min_eigenvalue = cert.at("pc_min_eigenvalue").number();
  stated.po_min_eigenvalue = cert.at("po_min_eigenvalue").number();
  stated.ac_max_real_part = cert.at("ac_max_real_part").number();
  stated.ao_max_real_part = cert.at("ao_max_real_part").number();
  out.controller = std::move(p);
  out.certificate = stated;
}

// ---------------------------------------------------------------------------------------------
// hybrid_petri_fnn (seed 002)

const char* normalisation_name(UnfiredRuleNormalisation n) {
  switch (n) {
    case UnfiredRuleNormalisation::kMaskedRenormalised:
      return "masked_renormalised";
    case UnfiredRuleNormalisation::kMaskedFullDenominator:
      return "masked_full_denominator";
    case UnfiredRuleNormalisation::kUnmasked:
      return "unmasked";
  }
  return "masked_renormalised";
}

nlohmann::json band_json(const ProjectionBand& b) {
  return {{"radius", b.radius}, {"zeta", b.zeta}};
}

std::size_t hybrid_rules(const HybridPetriFnnParams& c) {
  std::size_t h = 1;
  for (const auto& p : c.partitions)
    h *= p.centres.size();
  return h;
}

nlohmann::json controller_json(const HybridPetriFnnParams& c) {
  nlohmann::json j = {
      {"memberships", memberships_json(c.membership_form, c.partitions)},
      {"normalisation", normalisation_name(c.normalisation)},
      {"k_a", c.k_a},
      {"k_b", c.k_b},
      {"kc", to_json_array(c.kc)},
      {"ko", to_json_array(c.ko)},
      {"initial_estimate", to_json_array(c.initial_estimate)},
      {"alpha", c.alpha},
      {"gamma_f", c.gamma_f},
      {"gamma_g", c.gamma_g},
      {"gamma_d", c.gamma_d},
      {"band_f", band_json(c.band_f)},
      {"band_g", band_json(c.band_g)},
      {"band_d", band_json(c.band_d)},
      {"projection",
       c.projection == ImprovedProjectionMode::kRecommended ? "recommended" : "paper_literal"},
      {"mu", c.mu},
      {"eps_g", c.eps_g},
      {"rho", to_json_array(c.rho)},
      {"varpi", to_json_array(c.varpi)},
      {"theta_f0", to_json_rows(c.theta_f0)},
      {"theta_g0", to_json_rows(c.theta_g0)},
      {"theta_d0", to_json_rows(c.theta_d0)},
  };
  put_limit(j, "output_limit", c.output_limit);
  return j;
}

nlohmann::json dimensions_json(const HybridPetriFnnParams& c) {
  return {{"outputs", c.outputs},
          {"order", c.order},
          {"inputs", c.partitions.size()},
          {"rules", hybrid_rules(c)}};
}

nlohmann::json certificate_json(const HybridPetriFnnCertificate& c) {
  return {{"controller_max_real_part", c.controller_max_real_part},
          {"observer_max_real_part", c.observer_max_real_part}};
}

ProjectionBand read_band(const JsonField& f) {
  f.require_only({"radius", "zeta"});
  ProjectionBand b;
  b.radius = f.at("radius").positive();
  b.zeta = in_range(f.at("zeta"), 1.0, 2.0);
  return b;
}

// Every column of an initial consequent block starts inside the ball of radius zeta m.
void check_in_band(const JsonField& f, const Eigen::MatrixXd& theta, const ProjectionBand& band,
                   const std::string& band_name) {
  for (Eigen::Index k = 0; k < theta.cols(); ++k) {
    const double norm = theta.col(k).norm();
    if (norm > band.zeta * band.radius * (1.0 + 1e-12)) {
      f.fail("column " + std::to_string(k) + " has norm " + format_number(norm) +
             " > zeta * radius = " + format_number(band.zeta * band.radius) + " of " + band_name);
    }
  }
}

void parse_hybrid_petri_fnn(const JsonField& root, double sample_time, FrozenFile& out,
                            const ComputedCertificate* computed = nullptr) {
  const JsonField dims = root.at("dimensions");
  dims.require_only({"outputs", "order", "inputs", "rules"});
  HybridPetriFnnParams p;
  p.outputs = static_cast<int>(integer_in(dims.at("outputs"), 1, 8));
  p.order = static_cast<int>(integer_in(dims.at("order"), 1, 8));
  p.sample_time = sample_time;
  const Eigen::Index np = p.outputs, n = p.order;

  const JsonField c = root.at("controller");
  c.require_only({"memberships",
                  "normalisation",
                  "k_a",
                  "k_b",
                  "kc",
                  "ko",
                  "initial_estimate",
                  "alpha",
                  "gamma_f",
                  "gamma_g",
                  "gamma_d",
                  "band_f",
                  "band_g",
                  "band_d",
                  "projection",
                  "mu",
                  "eps_g",
                  "rho",
                  "varpi",
                  "theta_f0",
                  "theta_g0",
                  "theta_d0",
                  "output_limit"});
  p.partitions = read_memberships(c.at("memberships"), static_cast<std::size_t>(np * n),
                                  "p n (one per estimated state)", p.membership_form);
  for (std::size_t j = 0; j < p.partitions.size(); ++j) {
    if (p.partitions[j].shoulders) {
      c.at("memberships")
          .at("inputs")
          .element(j)
          .at("shoulders")
          .fail(
              "the Petri basis of hybrid_petri_fnn has no saturating outer sets (it would ignore "
              "this)");
    }
  }
  const std::size_t h = grid_rules(p.partitions, c.at("memberships").at("inputs"));
  if (dims.at("inputs").integer() != static_cast<long>(p.partitions.size()))
    dims.at("inputs").fail("does not match controller.memberships.inputs");
  if (dims.at("rules").integer() != static_cast<long>(h))
    dims.at("rules").fail("does not match the product of the fuzzy-set counts");

  static const UnfiredRuleNormalisation kModes[] = {
      UnfiredRuleNormalisation::kMaskedRenormalised,
      UnfiredRuleNormalisation::kMaskedFullDenominator, UnfiredRuleNormalisation::kUnmasked};
  p.normalisation =
      kModes[c.at("normalisation")
                 .choice({"masked_renormalised", "masked_full_denominator", "unmasked"})];
  p.k_a = c.at("k_a").number_at_least(0.0);
  p.k_b = c.at("k_b").number_at_least(0.0);
  p.kc = c.at("kc").vector(n);
  p.ko = c.at("ko").vector(n);
  p.initial_estimate = c.at("initial_estimate").vector(np * n);
  p.alpha = in_range(c.at("alpha"), 0.0, 1.0);
  p.gamma_f = c.at("gamma_f").number_at_least(0.0);
  p.gamma_g = c.at("gamma_g").number_at_least(0.0);
  p.gamma_d = c.at("gamma_d").number_at_least(0.0);
  p.band_f = read_band(c.at("band_f"));
  p.band_g = read_band(c.at("band_g"));
  p.band_d = read_band(c.at("band_d"));
  p.projection = c.at("projection").choice({"recommended", "paper_literal"}) == 0
                     ? ImprovedProjectionMode::kRecommended
                     : ImprovedProjectionMode::kPaperLiteral;
  p.eps_g = c.at("eps_g").positive();
  p.mu = c.at("mu").number();
  if (!(p.mu > p.eps_g)) {
    c.at("mu").fail("must be > eps_g = " + format_number(p.eps_g) +
                    " (keeps the shifted gain away from 0), got " + format_number(p.mu));
  }
  p.rho = signed_vector(c.at("rho"), np, false);
  p.varpi = signed_vector(c.at("varpi"), np, false);
  const auto rows = static_cast<std::ptrdiff_t>(h);
  p.theta_f0 = c.at("theta_f0").matrix(rows, np);
  p.theta_g0 = c.at("theta_g0").matrix(rows, np * np);
  p.theta_d0 = c.at("theta_d0").matrix(rows, np);
  check_in_band(c.at("theta_f0"), p.theta_f0, p.band_f, "band_f");
  check_in_band(c.at("theta_g0"), p.theta_g0, p.band_g, "band_g");
  check_in_band(c.at("theta_d0"), p.theta_d0, p.band_d, "band_d");
  if (auto limit = optional_key(c, "output_limit"))
    p.output_limit = limit->positive();

  // Certificate: both gain matrices Hurwitz, recomputed from kc and ko.
  const HybridPetriFnnCertificate actual = certify(p);
  if (!(actual.controller_max_real_part < 0.0)) {
    c.at("kc").fail("companion(kc) is not Hurwitz (largest real part of its eigenvalues " +
                    format_number(actual.controller_max_real_part) + ")");
  }
  if (!(actual.observer_max_real_part < 0.0)) {
    c.at("ko").fail(
        "the observer matrix A - ko C^T is not Hurwitz (largest real part of its "
        "eigenvalues " +
        format_number(actual.observer_max_real_part) + ")");
  }
  if (computed) {
    run_validation(root.file(), [&] { runtime::HybridPetriFnnController<double>::validate(p); });
    out.controller = std::move(p);
    out.certificate = actual;
    return;
  }
  const JsonField cert = root.at("certificate");
  cert.require_only({"controller_max_real_part", "observer_max_real_part"});
  check_stated_abscissa(cert.at("controller_max_real_part"), runtime::companion_matrix(p.kc),
                        actual.controller_max_real_part);
  check_stated_abscissa(cert.at("observer_max_real_part"), observer_matrix(p.ko),
                        actual.observer_max_real_part);

  run_validation(root.file(), [&] { runtime::HybridPetriFnnController<double>::validate(p); });
  HybridPetriFnnCertificate stated;
  stated.controller_max_real_part = cert.at("controller_max_real_part").number();
  stated.observer_max_real_part = cert.at("observer_max_real_part").number();
  out.controller = std::move(p);
  out.certificate = stated;
}

// ---------------------------------------------------------------------------------------------
// hinf_tracking (seed 003)

std::size_t fuzzy_neural_rules(const runtime::FuzzyNeuralPart& f) {
  if (!f.enabled)
    return 0;
  std::size_t h = 1;
  for (const auto& p : f.partitions)
    h *= p.centres.size();
  return h;
}

nlohmann::json controller_json(const HInfinityTrackingParams& c) {
  const runtime::FuzzyNeuralPart& f = c.fuzzy_neural;
  return {
      {"feedback", to_json_array(c.feedback)},
      {"bt_p", to_json_array(c.bt_p)},
      {"rho", c.rho},
      {"eps", to_json_array(c.eps)},
      {"gamma", to_json_rows(c.gamma)},
      {"reference_model", {{"a2", c.a2}, {"a1", c.a1}, {"a0", c.a0}, {"b0", c.b0}}},
      {"fuzzy_neural",
       {{"enabled", f.enabled},
        {"memberships", memberships_json(f.membership_form, f.partitions)},
        {"law", f.law == runtime::FuzzyNeuralLaw::kComposite ? "composite" : "gradient"},
        {"initial_weight", f.initial_weight},
        {"initial_gain", f.initial_gain},
        {"alpha0", f.alpha0},
        {"k0", f.k0},
        {"filter_rate", f.filter_rate},
        {"b_hat", f.b_hat}}},
  };
}

nlohmann::json dimensions_json(const HInfinityTrackingParams& c) {
  return {
      {"states", 3}, {"delay_terms", c.eps.size()}, {"rules", fuzzy_neural_rules(c.fuzzy_neural)}};
}

nlohmann::json certificate_json(const HInfinityTrackingCertificate& c) {
  return {{"reference_model_max_real_part", c.reference_model_max_real_part}};
}

Eigen::MatrixXd reference_model_matrix(const HInfinityTrackingParams& p) {
  return runtime::companion_matrix(Eigen::Vector3d(p.a0, p.a1, p.a2));
}

runtime::FuzzyNeuralPart read_fuzzy_neural(const JsonField& f) {
  f.require_only({"enabled", "memberships", "law", "initial_weight", "initial_gain", "alpha0", "k0",
                  "filter_rate", "b_hat"});
  runtime::FuzzyNeuralPart out;
  out.enabled = f.at("enabled").boolean();
  const JsonField m = f.at("memberships");
  m.require_only({"form", "inputs"});
  out.membership_form = read_form(m.at("form"));
  const JsonField inputs = m.at("inputs");
  if (out.enabled && inputs.size() != 3) {
    inputs.fail("expected 3 inputs (theta', theta, psi) when enabled, got " +
                std::to_string(inputs.size()));
  }
  out.partitions = read_partitions(inputs);
  if (out.enabled && grid_rules(out.partitions, inputs) > 4096)
    inputs.fail("more than 4096 rules (P1 would be larger than 12288^2)");
  out.law = f.at("law").choice({"composite", "gradient"}) == 0 ? runtime::FuzzyNeuralLaw::kComposite
                                                               : runtime::FuzzyNeuralLaw::kGradient;
  out.initial_weight = f.at("initial_weight").number();
  out.initial_gain = f.at("initial_gain").positive();
  out.alpha0 = f.at("alpha0").number_at_least(0.0);
  out.k0 = f.at("k0").positive();
  out.filter_rate = f.at("filter_rate").positive();
  out.b_hat = f.at("b_hat").number();
  if (!(out.b_hat != 0.0))
    f.at("b_hat").fail("must be non-zero (tau is divided by it)");
  return out;
}

void parse_hinf_tracking(const JsonField& root, double sample_time, FrozenFile& out,
                         const ComputedCertificate* computed = nullptr) {
  const JsonField dims = root.at("dimensions");
  dims.require_only({"states", "delay_terms", "rules"});
  if (dims.at("states").integer() != 3)
    dims.at("states").fail("must be 3 (x = [theta, theta', psi])");
  const Eigen::Index r = integer_in(dims.at("delay_terms"), 1, 64);
  HInfinityTrackingParams p;
  p.sample_time = sample_time;

  const JsonField c = root.at("controller");
  c.require_only({"feedback", "bt_p", "rho", "eps", "gamma", "reference_model", "fuzzy_neural"});
  p.feedback = c.at("feedback").vector(3);
  p.bt_p = c.at("bt_p").vector(3);
  p.rho = c.at("rho").positive();
  p.eps = signed_vector(c.at("eps"), r, true);
  p.gamma = c.at("gamma").matrix(r, r);
  if (!is_symmetric(p.gamma) || !is_positive_definite(p.gamma))
    c.at("gamma").fail("must be symmetric positive definite");
  const JsonField m = c.at("reference_model");
  m.require_only({"a2", "a1", "a0", "b0"});
  p.a2 = m.at("a2").number();
  p.a1 = m.at("a1").number();
  p.a0 = m.at("a0").number();
  p.b0 = m.at("b0").number();
  p.fuzzy_neural = read_fuzzy_neural(c.at("fuzzy_neural"));
  if (dims.at("rules").integer() != static_cast<long>(fuzzy_neural_rules(p.fuzzy_neural))) {
    dims.at("rules").fail("does not match the fuzzy-neural part (its rule count, 0 when disabled)");
  }

  // Certificate: the reference model's roots, recomputed (and Routh-Hurwitz, as the scheme checks).
  const HInfinityTrackingCertificate actual = certify(p);
  if (!(actual.reference_model_max_real_part < 0.0) ||
      !(p.a2 > 0.0 && p.a1 > 0.0 && p.a0 > 0.0 && p.a2 * p.a1 > p.a0)) {
    m.fail("s^3 + a2 s^2 + a1 s + a0 is not Hurwitz (largest real part of its roots " +
           format_number(actual.reference_model_max_real_part) + ")");
  }
  if (computed) {
    run_validation(root.file(), [&] { runtime::HInfinityTrackingController::validate(p); });
    out.controller = std::move(p);
    out.certificate = actual;
    return;
  }
  const JsonField cert = root.at("certificate");
  cert.require_only({"reference_model_max_real_part"});
  check_stated_abscissa(cert.at("reference_model_max_real_part"), reference_model_matrix(p),
                        actual.reference_model_max_real_part);

  run_validation(root.file(), [&] { runtime::HInfinityTrackingController::validate(p); });
  HInfinityTrackingCertificate stated;
  stated.reference_model_max_real_part = cert.at("reference_model_max_real_part").number();
  out.controller = std::move(p);
  out.certificate = stated;
}

// ---------------------------------------------------------------------------------------------

std::size_t scheme_index(const std::string& name) {
  for (std::size_t i = 0; i < std::size(kSchemeNames); ++i) {
    if (name == kSchemeNames[i])
      return i;
  }
  return std::size(kSchemeNames);
}

std::string known_schemes() {
  std::string out;
  for (const char* name : kSchemeNames)
    out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

// `scheme`, `controller` and `certificate` of an in-memory file must agree.
void check_consistent(const FrozenFile& file) {
  const std::size_t index = scheme_index(file.scheme);
  if (index == std::size(kSchemeNames)) {
    throw InputError("", "scheme",
                     "unknown scheme '" + file.scheme + "' (known: " + known_schemes() + ")");
  }
  if (index != file.controller.index()) {
    throw InputError("", "scheme",
                     "'" + file.scheme + "' does not match the parameters held ('" +
                         scheme_name(file.controller) + "')");
  }
  if (file.certificate.index() != file.controller.index()) {
    throw InputError("", "certificate",
                     std::string("holds the certificate of '") +
                         kSchemeNames[file.certificate.index()] + "', not of '" + file.scheme +
                         "'");
  }
}

}  // namespace

double lyapunov_relative_residual(const Eigen::VectorXd& kappa, const Eigen::MatrixXd& p,
                                  const Eigen::MatrixXd& q) {
  return lyapunov_relative_residual_of(runtime::companion_matrix(kappa), p, q);
}

double lyapunov_relative_residual_of(const Eigen::MatrixXd& a, const Eigen::MatrixXd& p,
                                     const Eigen::MatrixXd& q) {
  const Eigen::MatrixXd r = a.transpose() * p + p * a + q;
  return r.norm() / (2.0 * a.norm() * p.norm() + q.norm());
}

Eigen::MatrixXd observer_matrix(const Eigen::VectorXd& ko) {
  const Eigen::Index n = ko.size();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i)
    a(i, i + 1) = 1.0;
  a.col(0) -= ko;
  return a;
}

double spectral_abscissa(const Eigen::MatrixXd& a) {
  if (a.size() == 0 || !a.allFinite())
    return std::numeric_limits<double>::quiet_NaN();
  Eigen::EigenSolver<Eigen::MatrixXd> solver(a, false);
  if (solver.info() != Eigen::Success)
    return std::numeric_limits<double>::quiet_NaN();
  return solver.eigenvalues().real().maxCoeff();
}

MimoRegularisedFuzzyCertificate certify(const runtime::MimoRegularisedFuzzyParams& p) {
  MimoRegularisedFuzzyCertificate c;
  c.lambda_min = p.lambda.size() > 0 ? p.lambda.minCoeff() : 0.0;
  c.k0_min = p.k0.size() > 0 ? p.k0.minCoeff() : 0.0;
  return c;
}

ObserverIt2FnnCertificate certify(const runtime::ObserverIt2FnnParams& p, const Eigen::MatrixXd& qc,
                                  const Eigen::MatrixXd& qo) {
  ObserverIt2FnnCertificate c;
  c.qc = qc;
  c.qo = qo;
  const Eigen::MatrixXd ac = runtime::companion_matrix(p.kc), ao = observer_matrix(p.ko);
  c.pc_relative_residual = lyapunov_relative_residual_of(ac, p.pc, qc);
  c.po_relative_residual = lyapunov_relative_residual_of(ao, p.po, qo);
  c.pc_min_eigenvalue = min_eigenvalue(p.pc);
  c.po_min_eigenvalue = min_eigenvalue(p.po);
  c.ac_max_real_part = spectral_abscissa(ac);
  c.ao_max_real_part = spectral_abscissa(ao);
  return c;
}

HybridPetriFnnCertificate certify(const runtime::HybridPetriFnnParams& p) {
  HybridPetriFnnCertificate c;
  c.controller_max_real_part = spectral_abscissa(runtime::companion_matrix(p.kc));
  c.observer_max_real_part = spectral_abscissa(observer_matrix(p.ko));
  return c;
}

HInfinityTrackingCertificate certify(const runtime::HInfinityTrackingParams& p) {
  HInfinityTrackingCertificate c;
  c.reference_model_max_real_part = spectral_abscissa(reference_model_matrix(p));
  return c;
}

namespace {

template <typename Params, typename... Q>
FrozenFile freeze_scheme(const Params& p, const Q&... q) {
  FrozenFile f;
  f.controller = p;
  f.scheme = scheme_name(f.controller);
  f.certificate = certify(p, q...);
  return f;
}

}  // namespace

FrozenFile freeze(const runtime::MimoRegularisedFuzzyParams& p) {
  return freeze_scheme(p);
}
FrozenFile freeze(const runtime::ObserverIt2FnnParams& p, const Eigen::MatrixXd& qc,
                  const Eigen::MatrixXd& qo) {
  return freeze_scheme(p, qc, qo);
}
FrozenFile freeze(const runtime::HybridPetriFnnParams& p) {
  return freeze_scheme(p);
}
FrozenFile freeze(const runtime::HInfinityTrackingParams& p) {
  return freeze_scheme(p);
}

std::string canonical_text(const nlohmann::json& value) {
  return value.dump();
}

nlohmann::json to_json(const FrozenFile& file) {
  check_consistent(file);
  nlohmann::json controller, dimensions, certificate;
  double sample_time = 0.0;
  std::visit(
      [&](const auto& c) {
        controller = controller_json(c);
        dimensions = dimensions_json(c);
        sample_time = c.sample_time;
      },
      file.controller);
  std::visit([&](const auto& c) { certificate = certificate_json(c); }, file.certificate);
  nlohmann::json j = {
      {"format", kFrozenFormat},    {"version", kFrozenVersion},     {"scheme", file.scheme},
      {"sample_time", sample_time}, {"dimensions", dimensions},      {"controller", controller},
      {"certificate", certificate}, {"provenance", file.provenance}, {"scenario", file.scenario},
  };
  j["checksum"] = "sha256:" + sha256_hex(canonical_text(j));
  return j;
}

std::string serialise(const FrozenFile& file) {
  return to_json(file).dump(2) + "\n";
}

FrozenFile parse(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // syntax, and numbers out of range (1e999)
    throw InputError(source, "", std::string("not valid JSON: ") + e.what());
  }
  const JsonField root(j, source);
  if (!j.is_object())
    root.fail("expected a JSON object");
  root.require_only({"format", "version", "scheme", "sample_time", "dimensions", "controller",
                     "certificate", "provenance", "scenario", "checksum"});
  if (root.at("format").string() != kFrozenFormat) {
    root.at("format").fail(std::string("expected \"") + kFrozenFormat + "\"");
  }
  const long version = root.at("version").integer();
  if (version != kFrozenVersion) {
    root.at("version").fail("version " + std::to_string(version) +
                            " is not supported (this afc "
                            "reads version " +
                            std::to_string(kFrozenVersion) + ")");
  }
  // The checksum is checked before any value is interpreted: a corrupted file is reported as
  // such, not as whatever field the corruption happened to hit.
  const std::string stated = root.at("checksum").string();
  nlohmann::json rest = j;
  rest.erase("checksum");
  const std::string actual = "sha256:" + sha256_hex(canonical_text(rest));
  if (stated != actual) {
    root.at("checksum")
        .fail("mismatch: the file states " + stated + " but its contents hash to " + actual +
              " (the file was edited or corrupted)");
  }

  FrozenFile out;
  out.scheme = root.at("scheme").string();
  const std::size_t index = scheme_index(out.scheme);
  if (index == std::size(kSchemeNames)) {
    root.at("scheme").fail("unknown scheme '" + out.scheme + "' (known: " + known_schemes() + ")");
  }
  const double sample_time = root.at("sample_time").positive();
  switch (index) {
    case kGpRobustFnn:
      parse_gp_robust_fnn(root, sample_time, out);
      break;
    case kMimoRegularisedFuzzy:
      parse_mimo_regularised_fuzzy(root, sample_time, out);
      break;
    case kObserverIt2Fnn:
      parse_observer_it2_fnn(root, sample_time, out);
      break;
    case kHybridPetriFnn:
      parse_hybrid_petri_fnn(root, sample_time, out);
      break;
    case kHInfinityTracking:
      parse_hinf_tracking(root, sample_time, out);
      break;
  }
  const JsonField provenance = root.at("provenance");
  if (!provenance.json().is_object())
    provenance.fail("expected a mapping");
  out.provenance = provenance.json();
  const JsonField scenario = root.at("scenario");
  if (!scenario.json().is_object())
    scenario.fail("expected a mapping");
  out.scenario = scenario.json();
  return out;
}

runtime::Controller make_controller(const FrozenFile& file) {
  if (scheme_index(file.scheme) == std::size(kSchemeNames))
    throw InputError("", "scheme", "unknown scheme '" + file.scheme + "'");
  check_consistent(file);
  using runtime::Controller;
  using runtime::ControllerShape;
  switch (file.controller.index()) {
    case kGpRobustFnn: {
      const auto& p = std::get<GpRobustFnnParams>(file.controller);
      const int n = p.order;
      return Controller::from_siso(file.scheme, runtime::GpRobustFnnController<double>(p),
                                   ControllerShape{n, n + 1, 1});
    }
    case kMimoRegularisedFuzzy: {
      const auto& p = std::get<MimoRegularisedFuzzyParams>(file.controller);
      return Controller::from_mimo(file.scheme, runtime::MimoRegularisedFuzzyController<double>(p),
                                   ControllerShape{2 * p.outputs, 3 * p.outputs, p.outputs});
    }
    case kObserverIt2Fnn: {
      const auto& p = std::get<ObserverIt2FnnParams>(file.controller);
      return Controller::from_mimo(
          file.scheme, runtime::ObserverIt2FnnController<double>(p),
          ControllerShape{p.subsystems * p.order, p.subsystems * (p.order + 1), p.subsystems});
    }
    case kHybridPetriFnn: {
      const auto& p = std::get<HybridPetriFnnParams>(file.controller);
      return Controller::from_mimo(
          file.scheme, runtime::HybridPetriFnnController<double>(p),
          ControllerShape{p.outputs * p.order, p.outputs * (p.order + 1), p.outputs});
    }
    case kHInfinityTracking: {
      const auto& p = std::get<HInfinityTrackingParams>(file.controller);
      return Controller::from_mimo(file.scheme, runtime::HInfinityTrackingController(p),
                                   ControllerShape{3, 1, 1});
    }
  }
  throw InputError("", "scheme", "unknown scheme '" + file.scheme + "'");
}

FrozenFile read_controller_object(const std::string& scheme, const JsonField& dimensions,
                                  const JsonField& controller, double sample_time,
                                  const LyapunovRightHandSides& observer_q) {
  const std::size_t index = scheme_index(scheme);
  if (index == std::size(kSchemeNames) || index == kGpRobustFnn) {
    throw InputError(
        controller.file(), controller.path(),
        "read_controller_object reads the four schemes frozen as given, not '" + scheme + "'");
  }
  // The parsers read root.dimensions and root.controller: give them a root holding both, so that
  // their messages name the fields as the caller's tree does.
  nlohmann::json root_json = {{"dimensions", dimensions.json()}, {"controller", controller.json()}};
  const JsonField root(root_json, controller.file());
  ComputedCertificate computed;
  computed.qc = observer_q.qc;
  computed.qo = observer_q.qo;
  computed.qc_json = io::to_json_rows(observer_q.qc);
  computed.qo_json = io::to_json_rows(observer_q.qo);
  computed.qc_field = observer_q.qc_field;
  computed.qo_field = observer_q.qo_field;
  FrozenFile out;
  out.scheme = scheme;
  switch (index) {
    case kMimoRegularisedFuzzy:
      parse_mimo_regularised_fuzzy(root, sample_time, out, &computed);
      break;
    case kObserverIt2Fnn:
      parse_observer_it2_fnn(root, sample_time, out, &computed);
      break;
    case kHybridPetriFnn:
      parse_hybrid_petri_fnn(root, sample_time, out, &computed);
      break;
    case kHInfinityTracking:
      parse_hinf_tracking(root, sample_time, out, &computed);
      break;
  }
  return out;
}

FrozenFile load_frozen_file(const std::string& path) {
  return parse(read_file(path), path);
}

void save_frozen_file(const std::string& path, const FrozenFile& file) {
  const std::string text = serialise(file);
  parse(text, path);  // never write a file that would not load back
  write_file_atomically(path, text);
}

}  // namespace afc::io
