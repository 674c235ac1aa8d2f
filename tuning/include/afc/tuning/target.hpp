// A tuning target: one scheme on one plant with its scenario set, seen by the optimisers as a
// function from a few named numbers to simulated runs. Any scheme can be tuned through it; the
// seed examples' targets live in afc::examples (examples/include/afc/examples/tuning_targets.hpp).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "afc/design/sim/scenario.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/tuning/bounded_search.hpp"
#include "afc/tuning/gp_robust_fnn_tuning.hpp"
#include "afc/tuning/tunable.hpp"

namespace afc::tuning {

/// The samples of a run that the least-squares back end (ceres_lm) fits, taken at the trace's
/// rows t_j = t_0 + j spacing: the tracking errors whose squares the cost's ISE integrates and
/// the inputs whose squares its control energy integrates, so that spacing * sum_j |e_j|^2
/// approximates the ISE and spacing * sum_j |u_j|^2 the control energy. Sample-major: every
/// output (input) at t_0, then at t_1, ...
struct ErrorSeries {
  double spacing = 0.0;
  std::vector<double> errors;
  std::vector<double> inputs;
};

/// One simulated case of a candidate: its metrics (and trace when asked for), plus the duration
/// and sample time it ran with (the cost needs both).
struct CaseRun {
  design::Metrics metrics;
  design::Trace trace;
  /// Recorded with the trace by targets that provide it (empty otherwise; ceres_lm needs it).
  ErrorSeries series;
  double duration = 0.0;
  double sample_time = 0.0;
};

class TuningTarget {
 public:
  virtual ~TuningTarget() = default;
  /// e.g. "seed002_pendulum".
  virtual std::string name() const = 0;
  /// The registered frozen-file scheme name (io::kSchemeNames).
  virtual std::string scheme() const = 0;
  /// What may move, with bounds and scale. Structured parametrisations (pole locations instead of
  /// gains, log-scaled rates) keep every candidate inside the box a valid controller.
  virtual std::vector<TunableParameter> parameters() const = 0;
  /// The paper's (or hand-tuned) values of parameters(), in the same order; inside the box.
  virtual std::vector<double> initial_values() const = 0;
  /// Case names; case 0 is the paper's own scenario, the rest the scenario set (plant parameter
  /// variations, other initial states, references, disturbance seeds).
  virtual std::vector<std::string> case_names() const = 0;
  /// Builds the controller for `values` and simulates case `k`. Deterministic. Throws
  /// std::invalid_argument when `values` do not give a valid controller (the engine prices that as
  /// an invalid candidate, never crashes). Must be safe to call concurrently for different k.
  virtual CaseRun run_case(const std::vector<double>& values, std::size_t k,
                           bool record_trace) const = 0;
  /// The frozen file (controller + certificate) of the controller `values` give.
  virtual io::FrozenFile freeze(const std::vector<double>& values) const = 0;
};

/// How a target is tuned: the cost weights and hard constraints (CostWeights, priced by price()),
/// how the cases combine, and the search stages run one after another, each starting from the
/// best point so far (e.g. a global NLopt algorithm, then a local polish). A stage's algorithm is
/// a derivative-free NLopt one (minimize_bounded), "ipopt_fd" (minimize_ipopt on the same cost
/// with central-difference gradients) or "ceres_lm" (minimize_least_squares on case 0's
/// ErrorSeries; only with one case or nominal_only). "ipopt" needs an exact gradient that a
/// target does not provide: refused.
struct TargetTuning {
  CostWeights weights;
  /// Per-case max |u| limits (case order), e.g. the paper's controller's own max |u| on each case,
  /// so that "no more input than the paper" holds case by case; empty: weights.max_abs_u in every
  /// case. When given, it needs one entry per case.
  std::vector<double> case_max_abs_u;
  Aggregation aggregation = Aggregation::kMean;
  double cvar_alpha = 0.25;
  int threads = 1;  ///< cases run on this many threads; the result does not depend on it
  std::vector<SearchOptions> stages{SearchOptions{}};
  /// Price only case 0 (the paper's scenario) during the search; the scenario set is still
  /// simulated for the report.
  bool nominal_only = false;
};

struct TargetEvaluation {
  bool valid = false;
  std::string failure;
  double cost = 0.0;               ///< the aggregate the optimiser minimises
  std::vector<double> case_costs;  ///< per case, in case order
  std::vector<CaseRun> runs;       ///< per case
};

/// Runs every case of `values` (or case 0 only) on settings.threads threads and prices them.
TargetEvaluation evaluate_target(const TuningTarget& target, const TargetTuning& settings,
                                 const std::vector<double>& values, bool nominal_only,
                                 bool record_trace = false);

struct TargetOutcome {
  std::vector<double> initial_values;
  std::vector<double> best_values;
  TargetEvaluation initial;  ///< every case, the paper's values
  TargetEvaluation best;     ///< every case, the tuned values (case 0 with its trace)
  std::vector<SearchResult> stages;
  int evaluations = 0;
  double seconds = 0.0;
};

/// Validates the target's parameters and start, then runs the stages. Throws
/// std::invalid_argument("FIELD: reason") for an invalid set-up (e.g. "tuning.algorithm: ..." for
/// ceres_lm on several priced cases or on a target that records no ErrorSeries).
///
/// ipopt_fd and ceres_lm take the stage's max_evaluations, checkpoint and stop_requested; they
/// report progress after every evaluation; max_seconds, seed, initial_step and
/// relative_tolerance are NLopt's only. A ceres_lm stage's history records (1/2)|r|^2, its
/// result is ranked by the target's cost like every other stage's.
TargetOutcome tune_target(const TuningTarget& target, const TargetTuning& settings);

}  // namespace afc::tuning
