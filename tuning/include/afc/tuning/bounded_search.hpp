// Bounded derivative-free minimisation over tunable parameters, with NLopt as the engine.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "afc/tuning/tunable.hpp"

namespace afc::tuning {

struct SearchOptions {
  /// Any NLopt algorithm name that needs no gradient, e.g. LN_BOBYQA, LN_SBPLX, LN_COBYLA,
  /// LN_NELDERMEAD, GN_CRS2_LM, GN_DIRECT_L, GN_ISRES, GN_ESCH.
  std::string algorithm = "LN_BOBYQA";
  int max_evaluations = 60;
  double relative_tolerance = 1e-4;  ///< on the unit coordinates
  double initial_step = 0.1;         ///< initial trust region / simplex size in unit coordinates
  unsigned seed = 1;                 ///< for the stochastic algorithms
};

struct SearchRecord {
  int evaluation = 0;
  double cost = 0.0;
  double best_cost = 0.0;
  std::vector<double> values;
};

struct SearchResult {
  std::vector<double> best_values;
  double best_cost = 0.0;
  int evaluations = 0;
  std::string stop_reason;
  std::vector<SearchRecord> history;
};

/// The cost of a candidate (physical values, in the order of the parameters). A non-finite cost
/// is treated as +infinity would be, but passed to NLopt as `non_finite_cost` so it never stalls.
using CostFunction = std::function<double(const std::vector<double>&)>;

/// Minimises `cost` over the box of `parameters` starting from `initial` (physical values).
/// Throws std::invalid_argument for an unknown or gradient-based algorithm, or invalid bounds.
SearchResult minimize_bounded(const std::vector<TunableParameter>& parameters,
                              const std::vector<double>& initial, const CostFunction& cost,
                              const SearchOptions& options, double non_finite_cost = 1e12);

/// True when `name` is an NLopt algorithm that minimize_bounded accepts.
bool is_derivative_free_algorithm(const std::string& name);

}  // namespace afc::tuning
