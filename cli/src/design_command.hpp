// `afc design`: the design step of `afc tune` without the search. For an afc-tune config the
// controller is designed exactly as configured (gains from the poles, P from the Lyapunov
// equation, the certificate) and frozen; for a seed example's tune file (afc-tune-example) the
// paper's starting values are frozen through the example's target.
#pragma once

#include <ostream>
#include <string>

#include "afc/io/frozen_file.hpp"

namespace afc::cli {

struct DesignRun {
  io::FrozenFile frozen;
  std::string params_path;  ///< DIR/params.afc.json
  std::string summary;      ///< what was printed
};

/// Reads CONFIG (afc-tune or afc-tune-example), designs, writes DIR/params.afc.json atomically
/// and prints the design summary to `log` (for gp_robust_fnn: kappa, the poles of Lambda, Q, P,
/// lambda_min(P) and the relative residual of Lambda^T P + P Lambda + Q = 0). Nothing is written
/// when the config is bad. Throws io::InputError for bad input.
DesignRun design_to_directory(const std::string& config_path, const std::string& out_dir,
                              std::ostream& log);

/// A complete afc-tune config in which every optional field is at its default (null where the
/// default is "none") and every required one has seed 000 Example 2's value, each field with a
/// comment line that explains it. It loads as a valid config.
std::string default_tune_config();

}  // namespace afc::cli
