// The frozen parameter file `*.afc.json`, format "afc-params" version 1 (docs/frozen-file.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "afc/runtime/controller.hpp"
#include "afc/runtime/schemes/gp_robust_fnn.hpp"

namespace afc::io {

inline constexpr const char* kFrozenFormat = "afc-params";
inline constexpr int kFrozenVersion = 1;

/// Evidence that the frozen controller is sound, as computed by the design layer. The loader does
/// not trust it: it recomputes the checks from P, Q and kappa (see verify_certificate).
struct Certificate {
  std::string equation = "Lambda^T P + P Lambda + Q = 0";
  double relative_residual =
      0.0;  ///< ||Lambda^T P + P Lambda + Q||_F / (2||Lambda||_F||P||_F + ||Q||_F)
  double p_min_eigenvalue = 0.0;      ///< lambda_min(P) > 0
  double q_min_eigenvalue = 0.0;      ///< lambda_min(Q) > 0
  double lambda_max_real_part = 0.0;  ///< spectral abscissa of Lambda (< 0: Hurwitz)
};

/// A frozen seed-000 controller plus its evidence. `provenance` and `scenario` are carried as
/// JSON: the runtime does not interpret them (the offline layers write and replay them).
struct FrozenFile {
  std::string scheme = "gp_robust_fnn";
  runtime::GpRobustFnnParams controller;
  Certificate certificate;
  nlohmann::json provenance = nlohmann::json::object();
  nlohmann::json scenario = nlohmann::json::object();
};

/// The file as JSON, including "checksum": "sha256:<hex>" over canonical_text() of the rest.
nlohmann::json to_json(const FrozenFile& file);
/// Pretty text of to_json(file), as written to disk.
std::string serialise(const FrozenFile& file);
/// Canonical serialisation of a JSON value: keys sorted, no whitespace, numbers in nlohmann's
/// shortest round-trip form. The checksum is taken over this, so it protects the values, not the
/// layout: re-indenting a file keeps it valid, changing any number does not.
std::string canonical_text(const nlohmann::json& value);

/// Parses and validates strictly: format, version, scheme, every key (missing, unknown, types,
/// dimensions, ranges, NaN), the checksum, and the certificate recomputed from P, Q and kappa.
/// Throws InputError("SOURCE", "FIELD", reason).
FrozenFile parse(const std::string& text, const std::string& source);
FrozenFile load_frozen_file(const std::string& path);
/// Validates `file` (by parsing what it would write) and writes it atomically.
void save_frozen_file(const std::string& path, const FrozenFile& file);

/// The registered scheme of `file` behind the type-erased facade (the scheme registry).
runtime::Controller make_controller(const FrozenFile& file);

/// Relative residual of Lambda^T P + P Lambda + Q = 0 with Lambda = companion(kappa).
double lyapunov_relative_residual(const Eigen::VectorXd& kappa, const Eigen::MatrixXd& p,
                                  const Eigen::MatrixXd& q);

}  // namespace afc::io
