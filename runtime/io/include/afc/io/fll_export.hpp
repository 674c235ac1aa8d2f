// Export of a frozen controller's rule base as a fuzzylite engine (FLL text), so that other tools
// can inspect or run the trained Takagi-Sugeno system.
#pragma once

#include <string>

#include "afc/io/frozen_file.hpp"

namespace afc::io {

/// The full-grid Takagi-Sugeno rule base of `file` as fuzzylite 6 FLL: one input variable per
/// rule-base input with its Gaussian sets, one output variable per consequent column (constant
/// terms, weighted-average Takagi-Sugeno defuzzifier) and one rule per grid point (algebraic
/// product conjunction), so that fuzzylite's output equals afc's sum_i w_i theta_ik. Supported:
/// gp_robust_fnn (inputs x1..xn, u; outputs theta0..theta<n+1>, the frozen initial consequents)
/// and mimo_regularised_fuzzy (inputs x1..x2p; outputs f<i> and g<i><j>). Numbers are written with
/// 17 significant digits. Throws std::invalid_argument naming the reason for a scheme whose rule
/// base FLL cannot express (interval type-2 sets, Petri layers, no rule base) or for shouldered
/// sets; `name` must be a C++-style identifier.
std::string export_fll(const FrozenFile& file, const std::string& name);

}  // namespace afc::io
