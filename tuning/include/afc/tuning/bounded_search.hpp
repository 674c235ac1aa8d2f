// Bounded derivative-free minimisation over tunable parameters, with NLopt as the engine.
#pragma once

#include <atomic>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "afc/tuning/tunable.hpp"

namespace afc::tuning {

/// Where a search stands, reported after every evaluation (and once more when it ends).
struct SearchProgress {
  int evaluations = 0;  ///< done so far, replayed ones included
  int max_evaluations = 0;
  int replayed = 0;  ///< of them answered from the checkpoint log
  double best_cost = std::numeric_limits<double>::infinity();
  bool best_feasible = false;    ///< best_cost < SearchOptions::feasible_below
  double elapsed_seconds = 0.0;  ///< over all sessions of a resumed search
  double live_seconds = 0.0;     ///< wall time since this session's live evaluations began
  double max_seconds = std::numeric_limits<double>::infinity();
  bool finished = false;  ///< the last report of the search
};

/// The append-only log that makes a search resumable (checkpoint.hpp).
struct CheckpointOptions {
  std::string path;  ///< empty: no log
  /// Replay the log at `path` first: the optimiser is rerun from the start and every evaluation
  /// it asks for is answered from the log while the candidate equals the logged one bit for bit;
  /// then the search continues live, appending. Without it a new log replaces any old one.
  bool resume = false;
  std::string source_sha256;  ///< of the config text, recorded in the header and checked on resume
};

struct SearchOptions {
  /// Any NLopt algorithm name that needs no gradient, e.g. LN_BOBYQA, LN_SBPLX, LN_COBYLA,
  /// LN_NELDERMEAD, GN_CRS2_LM, GN_DIRECT_L, GN_ISRES, GN_ESCH.
  std::string algorithm = "LN_BOBYQA";
  int max_evaluations = 60;
  double relative_tolerance = 1e-4;  ///< on the unit coordinates
  double initial_step = 0.1;         ///< initial trust region / simplex size in unit coordinates
  unsigned seed = 1;                 ///< for the stochastic algorithms
  /// Wall-time budget of the whole search in seconds (the sessions of a resumed search add up);
  /// checked after each evaluation. Infinity: none.
  double max_seconds = std::numeric_limits<double>::infinity();
  /// Costs below this meet every constraint (only reported, in SearchProgress::best_feasible).
  double feasible_below = std::numeric_limits<double>::infinity();
  CheckpointOptions checkpoint;
  /// When it becomes true (e.g. set by a signal handler), the search stops after the evaluation in
  /// progress and returns the best so far with stop_reason "interrupted".
  const std::atomic<bool>* stop_requested = nullptr;
  std::function<void(const SearchProgress&)> on_progress;  ///< optional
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
  int replayed_evaluations = 0;  ///< answered from the checkpoint log
  bool interrupted = false;      ///< stopped by SearchOptions::stop_requested
  double elapsed_seconds = 0.0;  ///< over all sessions
};

/// The cost of a candidate (physical values, in the order of the parameters). A non-finite cost
/// is treated as +infinity would be, but passed to NLopt as `non_finite_cost` so it never stalls.
using CostFunction = std::function<double(const std::vector<double>&)>;

/// Minimises `cost` over the box of `parameters` starting from `initial` (physical values).
/// Throws std::invalid_argument for an unknown or gradient-based algorithm, or invalid bounds or
/// budgets, and io::InputError(log, "checkpoint", reason) for a log that cannot be written, or on
/// resume read, that describes another search, or that the optimiser diverges from. An exception
/// of `cost` stops the search and is rethrown. Interrupted before any evaluation, the result has
/// no evaluations, best_values = initial and best_cost = infinity.
SearchResult minimize_bounded(const std::vector<TunableParameter>& parameters,
                              const std::vector<double>& initial, const CostFunction& cost,
                              const SearchOptions& options, double non_finite_cost = 1e12);

/// True when `name` is an NLopt algorithm that minimize_bounded accepts.
bool is_derivative_free_algorithm(const std::string& name);

}  // namespace afc::tuning
