// The registry of optimisers a tuning run may name (tuning.algorithm, and the stages of the seed
// examples' tune files): what is_tuning_algorithm accepts and `afc list` shows.
#pragma once

#include <string>
#include <vector>

namespace afc::tuning {

struct TuningAlgorithm {
  std::string name;         ///< as written in configs, e.g. "LN_BOBYQA" or "ipopt"
  bool derivative_free;     ///< NLopt's LN_* / GN_* (minimize_bounded)
  std::string description;  ///< one line
};

/// The gradient-based back ends of afc-tune configs: ipopt (gp_robust_fnn only: the exact
/// gradient is its tuner's), ipopt_fd and ceres_lm (every scheme; the four frozen as given through
/// tune_target). Like the NLopt ones they write the checkpoint log and resume from it.
const std::vector<TuningAlgorithm>& gradient_tuning_algorithms();

/// Every derivative-free NLopt algorithm this NLopt has (is_derivative_free_algorithm), in
/// NLopt's order, described by NLopt's own name for it.
std::vector<TuningAlgorithm> derivative_free_algorithms();

/// derivative_free_algorithms() then gradient_tuning_algorithms(): exactly the names that
/// is_tuning_algorithm accepts.
std::vector<TuningAlgorithm> tuning_algorithms();

/// The reason a config's algorithm `name` is refused, built from the registry: the up to three
/// registered names closest to it (edit distance, ignoring case; ties in registry order), e.g.
/// "'LN_BOBYQ' is not a derivative-free NLopt algorithm, ipopt, ipopt_fd or ceres_lm (closest:
/// LN_BOBYQA, ...; see afc list)". With `derivative_free_only` only derivative_free_algorithms()
/// are named and offered (the stages of the seed examples' tune files).
std::string unknown_algorithm_reason(const std::string& name, bool derivative_free_only);

}  // namespace afc::tuning
