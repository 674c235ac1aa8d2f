// Bounded nonlinear least squares over tunable parameters (Levenberg-Marquardt, Ceres as the
// engine): fits the parameters to a residual vector such as a tracking-error time series.
#pragma once

#include <atomic>
#include <functional>
#include <vector>

#include "afc/tuning/bounded_search.hpp"
#include "afc/tuning/tunable.hpp"

namespace afc::tuning {

/// The residual vector r(values) of a candidate (physical values, in the order of the
/// parameters). Its length must be the same for every candidate.
using ResidualFunction = std::function<std::vector<double>(const std::vector<double>&)>;

struct LeastSquaresOptions {
  /// Budget of residual evaluations, Jacobian probes included. The search needs at least
  /// 1 + 2 n (the start and one Jacobian) and stops with stop_reason "evaluation budget used"
  /// rather than evaluate a trial point whose Jacobian it could not afford.
  int max_evaluations = 500;
  int max_iterations = 100;
  /// Ceres' convergence tests: |delta cost| / cost, max-norm of the projected gradient, and
  /// |delta u| / (|u| + parameter_tolerance), u the unit coordinates.
  double function_tolerance = 1e-12;
  double gradient_tolerance = 1e-14;
  double parameter_tolerance = 1e-12;
  /// When it becomes true (e.g. set by a signal handler), the search ends after the iteration in
  /// progress (checked between iterations) with stop_reason "interrupted" and the last accepted
  /// iterate; the result is marked interrupted. The calls made up to there are those of the
  /// uninterrupted search, so a resume from the checkpoint log continues it exactly.
  const std::atomic<bool>* stop_requested = nullptr;
  /// The append-only log (checkpoint.hpp) of every residual evaluation (the whole vector: about
  /// 25 bytes per residual and evaluation), and resume from it: Levenberg-Marquardt is
  /// deterministic given the same residuals, so a resumed search is answered from the log while
  /// the points match it bit for bit, then continues live, and ends as the uninterrupted one
  /// would, bit for bit. The header records the box, the start and the options above.
  CheckpointOptions checkpoint;
};

/// Minimises cost = 1/2 ||r(values)||^2 over the box of `parameters`, in their unit coordinates
/// (as minimize_bounded does), from `initial` (physical values inside the box), with Ceres'
/// Levenberg-Marquardt and the bounds as Ceres parameter bounds.
///
/// The Jacobian dr/du is formed by central differences with the step h = cbrt(eps) in unit
/// coordinates, the stencil cut to [0, 1] (one-sided at a bound) so r is never called outside
/// the box. The residuals and Jacobian columns of the last two points evaluated are kept, so no
/// point is evaluated twice when Ceres or the active-set loop below asks for it again. A residual vector with a non-finite entry makes that evaluation fail: at a trial
/// point Levenberg-Marquardt treats it as a rejected step (and shrinks its trust region); in a
/// Jacobian probe the difference falls back to the one-sided one on the other side.
///
/// Ceres keeps the iterates in the box by projection, which stalls short of the solution when a
/// bound is active; so the solve is wrapped in an active-set loop: a coordinate on a bound whose
/// gradient (J^T r)_i points out of the box is held there (Ceres SubsetManifold) and the rest
/// solved again, a held one whose gradient points inside is released, until the set settles
/// (at most 2 n + 1 solves). stop_reason then ends with "(held on a bound: NAMES)".
///
/// The result: best_values / best_cost are Ceres' final point and cost (its best accepted
/// iterate), or the start when Ceres reports no usable solution. One history record per
/// residual evaluation (probes included, the cost NaN for a failed one); its best_cost is the
/// running best over the trial points. stop_reason is Ceres' termination type and message, e.g.
/// "CONVERGENCE: Function tolerance reached. ...", or "evaluation budget used". Ceres prints and
/// logs nothing.
///
/// Throws std::invalid_argument("field: reason") for invalid parameters, an initial point of the
/// wrong size or outside the box, no function, invalid options, or residuals that are empty or
/// not finite at the start; residuals of a changed length or an exception thrown by `residuals`
/// end the search and are rethrown. With a checkpoint log: io::InputError(log, "checkpoint",
/// reason) for a log that cannot be written, or on resume read, that describes another search, or
/// that the search diverges from.
SearchResult minimize_least_squares(const std::vector<TunableParameter>& parameters,
                                    const std::vector<double>& initial,
                                    const ResidualFunction& residuals,
                                    const LeastSquaresOptions& options);

}  // namespace afc::tuning
