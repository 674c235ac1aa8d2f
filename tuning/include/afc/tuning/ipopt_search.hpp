// Smooth bounded minimisation over tunable parameters, with Ipopt (interior point) as the engine.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "afc/tuning/bounded_search.hpp"
#include "afc/tuning/tunable.hpp"

namespace afc::tuning {

/// The gradient of a function of the parameters with respect to their physical values (same
/// order and length as the parameters). The search works in unit coordinates and applies the
/// chain rule d/du_i = (d value_i / d u_i) d/d value_i itself.
using GradientFunction = std::function<std::vector<double>(const std::vector<double>&)>;

/// An inequality c(values) <= 0 on the physical values. Without a gradient it is differentiated
/// like the cost (central differences in unit coordinates, see IpoptOptions).
struct InequalityConstraint {
  std::string name;  ///< used in messages
  CostFunction value;
  GradientFunction gradient;  ///< empty: finite differences
};

struct IpoptOptions {
  /// Budget of cost evaluations, finite-difference probes included (constraint and gradient
  /// calls are not counted). An evaluation that would exceed it is refused and the search stops
  /// with stop_reason "evaluation budget used".
  int max_evaluations = 500;
  int max_iterations = 200;
  /// Ipopt's `tol`: the scaled KKT error at which it declares convergence.
  double tolerance = 1e-8;
  /// Ipopt's `constr_viol_tol`: how far c(values) may exceed 0 at a solution.
  double constraint_tolerance = 1e-8;
  /// Ipopt's `acceptable_tol` / `acceptable_iter`: stop ("converged to the acceptable
  /// tolerance") after this many consecutive iterations with a KKT error below
  /// acceptable_tolerance (0 iterations: never). With finite-difference gradients this is the
  /// usual end: their error (about h^2 |f'''| / 6, h^2 ~ 4e-11, in unit coordinates) makes a KKT
  /// error near `tolerance` unreachable, and the line search then only stalls.
  double acceptable_tolerance = 1e-6;
  int acceptable_iterations = 10;
  /// Pairs (s, y) kept by the limited-memory quasi-Newton (L-BFGS) Hessian approximation.
  int quasi_newton_memory = 6;
  std::vector<InequalityConstraint> constraints;
  /// When it becomes true (e.g. set by a signal handler), the search ends after the iteration in
  /// progress (checked between iterations) with stop_reason "interrupted" and the best feasible
  /// trial point so far; the result is marked interrupted. The calls made up to there are those
  /// of the uninterrupted search, so a resume from the checkpoint log continues it exactly.
  const std::atomic<bool>* stop_requested = nullptr;
  /// The append-only log (checkpoint.hpp) of every call of the cost, the gradient and the
  /// constraints, and resume from it: Ipopt is deterministic given the same answers, so a resumed
  /// search is answered from the log while the calls match it bit for bit, then continues live,
  /// and ends as the uninterrupted one would, bit for bit. The functions are not called for the
  /// logged calls. The header records the box, the start and the options above; a log written
  /// for other ones is refused.
  CheckpointOptions checkpoint;
};

/// Minimises the smooth `cost` over the box of `parameters` (in their unit coordinates, as
/// minimize_bounded does), subject to options.constraints, starting from `initial` (physical
/// values inside the box).
///
/// `gradient` is the exact gradient of the cost in physical coordinates; pass nullptr (an empty
/// function) to use central finite differences instead: the step in unit coordinates is
/// h = cbrt(eps) (about 6e-6; the minimiser of truncation h^2 |f'''| / 6 plus round-off
/// eps |f| / h for a well-scaled f, and u lies in [0, 1] so a relative step max(1, |u|) h is h),
/// and the stencil [u - h, u + h] is shifted or cut to stay inside [0, 1] (one-sided at a bound),
/// so the cost is never called outside the box. The Hessian is Ipopt's limited-memory
/// quasi-Newton approximation. Ipopt prints nothing (print_level 0, no banner) and writes no
/// file; no options file is read.
///
/// The result: best_values / best_cost are Ipopt's final point when it converged (to the
/// requested or the acceptable level) and that point is feasible; otherwise the best feasible
/// trial point seen (finite-difference probes excluded), or the final point if none was
/// feasible. The history has one record per cost evaluation (probes included); its best_cost is
/// the running best over feasible trial points (the record's own cost until the first).
/// stop_reason describes Ipopt's return status and names it, e.g. "converged (Solve_Succeeded)".
///
/// Throws std::invalid_argument("field: reason") for invalid parameters, an initial point of the
/// wrong size or outside the box, an empty cost or constraint function, or invalid options; a
/// gradient of the wrong size or an exception thrown by a callback ends the search and is
/// rethrown. A non-finite cost or constraint value is reported to Ipopt as an evaluation error
/// (it then shortens the step); at the initial point it ends the search. With a checkpoint log:
/// io::InputError(log, "checkpoint", reason) for a log that cannot be written, or on resume read,
/// that describes another search, or that the search diverges from.
SearchResult minimize_ipopt(const std::vector<TunableParameter>& parameters,
                            const std::vector<double>& initial, const CostFunction& cost,
                            const GradientFunction& gradient, const IpoptOptions& options);

}  // namespace afc::tuning
