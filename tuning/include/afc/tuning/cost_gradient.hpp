// Exact gradient of the simulated tuning cost of the seed-000 controller (forward-mode automatic
// differentiation through the runtime controller, the plant and the design's Lyapunov solve).
#pragma once

#include <string>
#include <vector>

#include "afc/tuning/gp_robust_fnn_tuning.hpp"

namespace afc::tuning {

struct CostGradient {
  /// evaluate(problem, values).cost, the double simulation's cost bit for bit.
  double cost = 0.0;
  /// The value part of the differentiated run's cost: equal to `cost` up to rounding (the Jet's
  /// division multiplies by a reciprocal, so the two runs differ in the last bits).
  double differentiated_cost = 0.0;
  /// False when the candidate is priced by a penalty (design failure, divergence, a violated
  /// constraint or certificate margin, a held output): the cost is then not the smooth
  /// ise/effort functional and `gradient` is left empty; `reason` says which.
  bool smooth = false;
  std::string reason;
  /// d cost / d values[i], in the order of problem.parameters (the parameters' own units, not the
  /// optimiser's unit coordinates).
  std::vector<double> gradient;
};

/// The cost of `values` (in the order of problem.parameters) and its gradient: the plant, the
/// controller (the same runtime template the tuner simulates, on ceres::Jet) and the design step
/// pole_rate -> kappa -> P (the derivative of the Lyapunov equation) are differentiated exactly.
/// The derivative is pathwise: it is the derivative of the cost wherever no discrete branch of the
/// run (sgn without a boundary layer, sat at its corners, the projection or the b_hat floor
/// switching on or off, the output clip) changes near `values`.
///
/// Supported: every tunable of tunable_names(), at most that many parameters, each once; a plant
/// (nominal and every variation) with templated dynamics (design::InvertedPendulum); the mean
/// over cases (Aggregation::kMean, or no variations). Throws std::invalid_argument
/// ("FIELD: reason") otherwise, and for `values` of the wrong size.
CostGradient simulated_cost_gradient(const TuningProblem& problem,
                                     const std::vector<double>& values);

}  // namespace afc::tuning
