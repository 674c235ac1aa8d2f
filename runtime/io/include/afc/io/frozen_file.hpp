// The frozen parameter file `*.afc.json`, format "afc-params" version 1 (docs/frozen-file.md).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>

#include "afc/io/input_error.hpp"
#include "afc/io/json_field.hpp"
#include "afc/runtime/controller.hpp"
#include "afc/runtime/schemes/gp_robust_fnn.hpp"
#include "afc/runtime/schemes/hinf_tracking.hpp"
#include "afc/runtime/schemes/hybrid_petri_fnn.hpp"
#include "afc/runtime/schemes/mimo_regularised_fuzzy.hpp"
#include "afc/runtime/schemes/observer_it2_fnn.hpp"

namespace afc::io {

inline constexpr const char* kFrozenFormat = "afc-params";
inline constexpr int kFrozenVersion = 1;

/// Evidence that a frozen gp_robust_fnn controller is sound, as computed by the design layer. The
/// loader does not trust it: it recomputes the checks from P, Q and kappa (see
/// verify_certificate).
struct Certificate {
  std::string equation = "Lambda^T P + P Lambda + Q = 0";
  double relative_residual =
      0.0;  ///< ||Lambda^T P + P Lambda + Q||_F / (2||Lambda||_F||P||_F + ||Q||_F)
  double p_min_eigenvalue = 0.0;      ///< lambda_min(P) > 0
  double q_min_eigenvalue = 0.0;      ///< lambda_min(Q) > 0
  double lambda_max_real_part = 0.0;  ///< spectral abscissa of Lambda (< 0: Hurwitz)
};

/// mimo_regularised_fuzzy: s_i = e_i' + lambda_i e_i and the reaching law s' = -K_0 s are stable
/// iff every lambda_i > 0 and every k0_i > 0.
struct MimoRegularisedFuzzyCertificate {
  double lambda_min = 0.0;  ///< min_i lambda_i > 0
  double k0_min = 0.0;      ///< min_i k0_i > 0
};

/// observer_it2_fnn: A_c^T P_c + P_c A_c + Q_c = 0 with A_c = companion(kc) (last row -kc^T) and
/// A_o^T P_o + P_o A_o + Q_o = 0 with A_o = A - ko C^T (shift matrix, first column -ko). Q_c, Q_o
/// are stored here (they are not controller parameters); the rest is recomputed on load.
struct ObserverIt2FnnCertificate {
  Eigen::MatrixXd qc, qo;             ///< n x n, symmetric positive definite
  double pc_relative_residual = 0.0;  ///< as Certificate::relative_residual, for P_c
  double po_relative_residual = 0.0;  ///< for P_o
  double pc_min_eigenvalue = 0.0;     ///< lambda_min(P_c) > 0
  double po_min_eigenvalue = 0.0;     ///< lambda_min(P_o) > 0
  double ac_max_real_part = 0.0;      ///< spectral abscissa of A_c (< 0)
  double ao_max_real_part = 0.0;      ///< spectral abscissa of A_o (< 0)
};

/// hybrid_petri_fnn: the controller's companion(kc) and the observer's A - ko C^T are Hurwitz.
struct HybridPetriFnnCertificate {
  double controller_max_real_part = 0.0;  ///< spectral abscissa of companion(kc) (< 0)
  double observer_max_real_part = 0.0;    ///< spectral abscissa of A - ko C^T (< 0)
};

/// hinf_tracking: the reference model s^3 + a2 s^2 + a1 s + a0 is Hurwitz.
struct HInfinityTrackingCertificate {
  double reference_model_max_real_part = 0.0;  ///< largest real part of its roots (< 0)
};

/// The parameters of one registered scheme; the alternative's position is its registry index
/// (kSchemeNames), and SchemeCertificate holds the matching certificate at the same position.
using SchemeParams = std::variant<runtime::GpRobustFnnParams, runtime::MimoRegularisedFuzzyParams,
                                  runtime::ObserverIt2FnnParams, runtime::HybridPetriFnnParams,
                                  runtime::HInfinityTrackingParams>;
using SchemeCertificate =
    std::variant<Certificate, MimoRegularisedFuzzyCertificate, ObserverIt2FnnCertificate,
                 HybridPetriFnnCertificate, HInfinityTrackingCertificate>;

/// Registered scheme names, in the order of SchemeParams.
inline constexpr const char* kSchemeNames[] = {"gp_robust_fnn", "mimo_regularised_fuzzy",
                                               "observer_it2_fnn", "hybrid_petri_fnn",
                                               "hinf_tracking"};

/// The registered name of the scheme whose parameters `params` holds.
inline const char* scheme_name(const SchemeParams& params) {
  return kSchemeNames[params.index()];
}

/// A frozen controller of any registered scheme plus its evidence. `scheme` must name the
/// alternative held by `controller` and `certificate` must hold the matching certificate (checked
/// by to_json and make_controller). `provenance` and `scenario` are carried as JSON: the runtime
/// does not interpret them (the offline layers write and replay them).
struct FrozenFile {
  std::string scheme = "gp_robust_fnn";
  SchemeParams controller;
  SchemeCertificate certificate;
  nlohmann::json provenance = nlohmann::json::object();
  nlohmann::json scenario = nlohmann::json::object();
};

/// The parameters of `file` as `Params` (e.g. runtime::GpRobustFnnParams). Throws
/// InputError(source, "scheme", reason) when the file holds another scheme.
template <typename Params>
const Params& parameters(const FrozenFile& file, const std::string& source = "") {
  if (const Params* p = std::get_if<Params>(&file.controller))
    return *p;
  const SchemeParams wanted{std::in_place_type<Params>};
  throw InputError(source, "scheme",
                   "the file holds '" + file.scheme + "', not '" + scheme_name(wanted) + "'");
}

/// Certificates computed from the parameters (what the loader recomputes). Q_c and Q_o are the
/// right-hand sides that P_c and P_o were solved for.
MimoRegularisedFuzzyCertificate certify(const runtime::MimoRegularisedFuzzyParams& p);
ObserverIt2FnnCertificate certify(const runtime::ObserverIt2FnnParams& p, const Eigen::MatrixXd& qc,
                                  const Eigen::MatrixXd& qo);
HybridPetriFnnCertificate certify(const runtime::HybridPetriFnnParams& p);
HInfinityTrackingCertificate certify(const runtime::HInfinityTrackingParams& p);

/// A frozen file of one scheme with its certificate computed by certify() (empty provenance and
/// scenario). For gp_robust_fnn the certificate comes from the design layer instead.
FrozenFile freeze(const runtime::MimoRegularisedFuzzyParams& p);
FrozenFile freeze(const runtime::ObserverIt2FnnParams& p, const Eigen::MatrixXd& qc,
                  const Eigen::MatrixXd& qo);
FrozenFile freeze(const runtime::HybridPetriFnnParams& p);
FrozenFile freeze(const runtime::HInfinityTrackingParams& p);

/// The file as JSON, including "checksum": "sha256:<hex>" over canonical_text() of the rest.
/// Throws InputError("", "scheme" or "certificate", reason) when `scheme`, `controller` and
/// `certificate` disagree.
nlohmann::json to_json(const FrozenFile& file);
/// Pretty text of to_json(file), as written to disk.
std::string serialise(const FrozenFile& file);
/// Canonical serialisation of a JSON value: keys sorted, no whitespace, numbers in nlohmann's
/// shortest round-trip form. The checksum is taken over this, so it protects the values, not the
/// layout: re-indenting a file keeps it valid, changing any number does not.
std::string canonical_text(const nlohmann::json& value);

/// Parses and validates strictly: format, version, scheme, every key (missing, unknown, types,
/// dimensions, ranges, NaN), the checksum, and the scheme's certificate recomputed from the
/// stored matrices. Throws InputError("SOURCE", "FIELD", reason).
FrozenFile parse(const std::string& text, const std::string& source);
FrozenFile load_frozen_file(const std::string& path);
/// Validates `file` (by parsing what it would write) and writes it atomically.
void save_frozen_file(const std::string& path, const FrozenFile& file);

/// observer_it2_fnn's Q_c and Q_o for read_controller_object, with the fields that state them (for
/// messages; e.g. "controller.lyapunov_q.controller").
struct LyapunovRightHandSides {
  Eigen::MatrixXd qc, qo;
  std::string qc_field = "certificate.Qc", qo_field = "certificate.Qo";
};

/// Reads the "controller" object of a frozen file of `scheme` (mimo_regularised_fuzzy,
/// observer_it2_fnn, hybrid_petri_fnn or hinf_tracking; gp_robust_fnn is designed, not read) with
/// every check parse() makes on it, for the plant shape `dimensions` (the file's "dimensions"
/// object). The certificate is computed (certify()) instead of read; for observer_it2_fnn, Pc and
/// Po must solve the Lyapunov equations for `observer_q`. Messages name the fields as
/// "controller.FIELD" in controller.file(). The afc-tune configs of these schemes use this, so a
/// config's controller section and a frozen file's controller object share one layout.
FrozenFile read_controller_object(const std::string& scheme, const JsonField& dimensions,
                                  const JsonField& controller, double sample_time,
                                  const LyapunovRightHandSides& observer_q = {});

/// The registered scheme of `file` behind the type-erased facade (the scheme registry). Shapes:
/// gp_robust_fnn {n, n + 1, 1}; mimo_regularised_fuzzy {2p, 3p, p}; observer_it2_fnn and
/// hybrid_petri_fnn {p n, p (n + 1), p}; hinf_tracking {3, 1, 1}.
runtime::Controller make_controller(const FrozenFile& file);

/// Relative residual of Lambda^T P + P Lambda + Q = 0 with Lambda = companion(kappa).
double lyapunov_relative_residual(const Eigen::VectorXd& kappa, const Eigen::MatrixXd& p,
                                  const Eigen::MatrixXd& q);
/// The same for any square A: ||A^T P + P A + Q||_F / (2||A||_F||P||_F + ||Q||_F).
double lyapunov_relative_residual_of(const Eigen::MatrixXd& a, const Eigen::MatrixXd& p,
                                     const Eigen::MatrixXd& q);
/// A - ko C^T for the observers: the n x n shift matrix with first column -ko (characteristic
/// polynomial s^n + ko_1 s^{n-1} + ... + ko_n).
Eigen::MatrixXd observer_matrix(const Eigen::VectorXd& ko);
/// Largest real part of the eigenvalues of a square matrix (< 0: Hurwitz).
double spectral_abscissa(const Eigen::MatrixXd& a);

}  // namespace afc::io
