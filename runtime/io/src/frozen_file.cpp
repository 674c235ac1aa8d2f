#include "afc/io/frozen_file.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>

#include "afc/io/atomic_file.hpp"
#include "afc/io/json_field.hpp"
#include "afc/io/sha256.hpp"
#include "afc/runtime/math/companion.hpp"

namespace afc::io {
namespace {

using runtime::AdaptationLaw;
using runtime::GaussianForm;
using runtime::GpRobustFnnParams;
using runtime::NominalPoint;

// Largest relative Lyapunov residual the loader accepts. A Bartels-Stewart solution sits near
// 1e-16; 1e-10 leaves room for any sound solver while catching an edited P, Q or kappa.
constexpr double kResidualTolerance = 1e-10;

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
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& p : c.partitions)
    inputs.push_back({{"centres", p.centres}, {"widths", p.widths}});
  nlohmann::json nominal = {{"policy", nominal_name(c.nominal_point)}};
  if (c.nominal_point == NominalPoint::kFixed) {
    nominal["x0"] = to_json_array(c.fixed_x0);
    nominal["u0"] = c.fixed_u0;
  }
  nlohmann::json j = {
      {"memberships",
       {{"form",
         c.membership_form == GaussianForm::kUnitExponent ? "unit_exponent" : "half_exponent"},
        {"inputs", inputs}}},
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
  p.membership_form = m.at("form").choice({"unit_exponent", "half_exponent"}) == 0
                          ? GaussianForm::kUnitExponent
                          : GaussianForm::kHalfExponent;
  const JsonField inputs = m.at("inputs");
  if (inputs.size() != static_cast<std::size_t>(n + 1)) {
    inputs.fail("expected n + 1 = " + std::to_string(n + 1) + " inputs (x_0 and u_0), got " +
                std::to_string(inputs.size()));
  }
  for (std::size_t j = 0; j < inputs.size(); ++j) {
    const JsonField in = inputs.element(j);
    in.require_only({"centres", "widths"});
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
    p.partitions.push_back(std::move(part));
  }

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

}  // namespace

double lyapunov_relative_residual(const Eigen::VectorXd& kappa, const Eigen::MatrixXd& p,
                                  const Eigen::MatrixXd& q) {
  const Eigen::MatrixXd lambda = runtime::companion_matrix(kappa);
  const Eigen::MatrixXd r = lambda.transpose() * p + p * lambda + q;
  return r.norm() / (2.0 * lambda.norm() * p.norm() + q.norm());
}

std::string canonical_text(const nlohmann::json& value) {
  return value.dump();
}

nlohmann::json to_json(const FrozenFile& file) {
  const GpRobustFnnParams& c = file.controller;
  nlohmann::json j = {
      {"format", kFrozenFormat},
      {"version", kFrozenVersion},
      {"scheme", file.scheme},
      {"sample_time", c.sample_time},
      {"dimensions",
       {{"order", c.order},
        {"inputs", c.partitions.size()},
        {"rules", c.rule_count()},
        {"consequent_outputs", c.order + 2}}},
      {"controller", controller_json(c)},
      {"certificate",
       {{"equation", file.certificate.equation},
        {"relative_residual", file.certificate.relative_residual},
        {"p_min_eigenvalue", file.certificate.p_min_eigenvalue},
        {"q_min_eigenvalue", file.certificate.q_min_eigenvalue},
        {"lambda_max_real_part", file.certificate.lambda_max_real_part}}},
      {"provenance", file.provenance},
      {"scenario", file.scenario},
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
  } catch (const nlohmann::json::parse_error& e) {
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
  if (out.scheme != "gp_robust_fnn") {
    root.at("scheme").fail("unknown scheme '" + out.scheme + "' (known: gp_robust_fnn)");
  }
  const double sample_time = root.at("sample_time").positive();
  const JsonField dims = root.at("dimensions");
  dims.require_only({"order", "inputs", "rules", "consequent_outputs"});
  const long order = dims.at("order").integer();
  if (order < 1 || order > 64)
    dims.at("order").fail("must lie in [1, 64]");
  out.controller = read_controller(root, static_cast<int>(order), sample_time);
  const GpRobustFnnParams& c = out.controller;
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
    throw InputError(source, "controller", e.what());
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
  if (file.scheme == "gp_robust_fnn") {
    const int n = file.controller.order;
    return runtime::Controller::from_siso(file.scheme,
                                          runtime::GpRobustFnnController<double>(file.controller),
                                          runtime::ControllerShape{n, n + 1, 1});
  }
  throw InputError("", "scheme", "unknown scheme '" + file.scheme + "'");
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
