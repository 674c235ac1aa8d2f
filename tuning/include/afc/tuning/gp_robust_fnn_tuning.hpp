// Autotuning of the seed-000 controller on a simulated scenario.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "afc/design/gp_robust_fnn_design.hpp"
#include "afc/design/plants/plant.hpp"
#include "afc/design/sim/scenario.hpp"
#include "afc/tuning/bounded_search.hpp"
#include "afc/tuning/tunable.hpp"

namespace afc::tuning {

/// cost = ise * ISE + effort * (int u^2 dt) / duration for a feasible run. Hard constraints are
/// max |u| <= max_abs_u and (samples with b_hat at its floor) / samples <= max_gain_floor_fraction;
/// a run that breaks one costs divergence_penalty * (1 + v / (1 + v)) / 2 with v the relative
/// violation, so it ranks behind every feasible run and still has a slope towards feasibility.
/// A diverged run or an invalid candidate costs divergence_penalty * (2 - fraction of the duration
/// survived): behind every finished run, and better the longer it lasted.
struct CostWeights {
  double ise = 1.0;
  double effort = 0.0;
  double divergence_penalty = 1e6;
  double max_abs_u = std::numeric_limits<double>::infinity();
  double max_gain_floor_fraction = 1.0;
  /// Certificate margin: lambda_min(P) of the candidate's Lyapunov solution must be at least this
  /// (a candidate below it is priced like a constraint violation; 0 = no constraint).
  double min_p_eigenvalue = 0.0;
  /// LMI margin: the error dynamics Lambda must have an LMI certificate (P >= I,
  /// Lambda^T P + P Lambda + 2 alpha P <= -I, solved by CSDP and rechecked) of this decay rate
  /// alpha (0 = no constraint).
  double min_lmi_decay_rate = 0.0;
};

/// The quantities a tuning run may move (names used in configs):
///   pole_rate       the n-fold pole -rate of the error dynamics (kappa and P follow from it)
///   switching_gain  y_f
///   learning_rate   gamma
///   boundary_layer  phi of the variable-structure term
///   zeta            of the generalized projection, in [1, 2]
///   b_hat_floor     b_min
///   lyapunov_q11    Q(1,1), the weight of the position error in v = e^T P e / 2: with P it sets
///                   the sliding surface e_delta = (P e)_n, hence how fast e decays once on it
const std::vector<std::string>& tunable_names();
/// Throws std::invalid_argument for an unknown name.
double tunable_value(const design::GpRobustFnnSpec& spec, const std::string& name);
void set_tunable(design::GpRobustFnnSpec& spec, const std::string& name, double value);
/// Besides those names, any numeric field of the config's controller section can be tuned by its
/// path, e.g. "controller.memberships.inputs[0].width" or "controller.lyapunov_q[1][1]": the
/// config reader rebuilds the spec from the controller section with the candidate's values
/// written in (TuningProblem::spec_with_paths), so every range check of the config applies.
bool is_path_tunable(const std::string& name);
/// Values of path tunables, in parameter order: (path, value).
using PathValues = std::vector<std::pair<std::string, double>>;

/// A further scenario the candidate is priced on (e.g. a plant with +-20 % masses).
struct TuningCase {
  std::string name;
  std::shared_ptr<const design::Plant> plant;
  design::Scenario scenario;
};

/// How the costs of the nominal case and the variations combine into the tuning cost.
enum class Aggregation {
  kMean,   ///< average over the cases
  kWorst,  ///< the largest
  kCvar,   ///< conditional value at risk: the mean of the worst ceil(alpha N) cases
};

/// Where the search's initial consequents theta(0) come from.
enum class WarmStart {
  kNone,            ///< the design's random draw (seed 000's Design Algorithm, Step 4)
  kIdentification,  ///< least squares on a run of the configured controller (warm_start.hpp)
};

struct TuningProblem {
  std::shared_ptr<const design::Plant> plant;  ///< the nominal case (the one a replay shows)
  design::Scenario scenario;                   ///< sample_time is taken from spec.base.sample_time
  std::vector<TuningCase> variations;
  Aggregation aggregation = Aggregation::kMean;
  double cvar_alpha = 0.25;
  /// Cases are simulated on this many threads; the result does not depend on it.
  int threads = 1;
  design::GpRobustFnnSpec spec;
  std::vector<TunableParameter> parameters;
  CostWeights weights;
  /// tune() with kIdentification identifies initial_consequents first, then searches with them.
  WarmStart warm_start = WarmStart::kNone;
  /// Non-empty: every candidate's theta(0) (h x (n + 2)) in place of the design's draw.
  Eigen::MatrixXd initial_consequents;
  /// Path tunables (is_path_tunable): the spec with the fields at these paths set to these values
  /// and every other field as configured (std::invalid_argument when they give no valid spec: the
  /// candidate is priced as invalid), and a field's configured value. Set by the config reader;
  /// needed only when a parameter is named by its path. Path tunables come first: the named ones
  /// are then set on the spec this returns.
  std::function<design::GpRobustFnnSpec(const PathValues&)> spec_with_paths;
  std::function<double(const std::string&)> configured_path_value;
  /// Passed to minimize_bounded as is (budgets, checkpoint, stop flag, progress), except
  /// feasible_below, which tune() sets to divergence_penalty / 2.
  SearchOptions search;
};

/// The aggregate of per-case costs (in case order).
double aggregate_costs(const std::vector<double>& costs, Aggregation aggregation,
                       double cvar_alpha);

struct Evaluation {
  bool valid = false;  ///< false when the candidate could not be designed
  std::string failure;
  double cost = 0.0;          ///< the aggregate over all cases (what the optimiser minimises)
  double nominal_cost = 0.0;  ///< the nominal case alone (what a replay of the frozen file prices)
  std::vector<double> case_costs;  ///< nominal first, then the variations in order
  design::GpRobustFnnDesign design;
  design::Metrics metrics;  ///< of the nominal case
  design::Trace trace;      ///< of the nominal case, filled only when asked for
};

/// Designs the controller for `values` (in the order of problem.parameters), simulates it and
/// prices the run. Deterministic: the same values give bit-identical results.
Evaluation evaluate(const TuningProblem& problem, const std::vector<double>& values,
                    bool record_trace = false);

/// The simulated cost of an already designed controller (shared by evaluate and replays).
double price(const design::Metrics& metrics, const design::Scenario& scenario,
             const CostWeights& weights);

struct TuningOutcome {
  std::vector<double> initial_values;
  std::vector<double> best_values;  ///< the search's best, or the start if nothing beat it
  Evaluation initial;  ///< the configuration as given (the hand-tuned or paper's values)
  Evaluation best;     ///< the best candidate, re-simulated with its trace
  SearchResult search;
  double seconds = 0.0;
};

/// The algorithms tune() runs: every derivative-free NLopt one (minimize_bounded, with the
/// checkpoint log, --resume and signal handling), "ipopt" (exact AD gradients of the simulated
/// cost, cost_gradient.hpp; central differences where the run is priced by a penalty),
/// "ipopt_fd" (Ipopt with finite differences) and "ceres_lm" (Levenberg-Marquardt on the nominal
/// run's error series). All write problem.search.checkpoint's log and resume from it.
bool is_tuning_algorithm(const std::string& name);

/// Validates the problem (throws std::invalid_argument "FIELD: reason"), then searches.
TuningOutcome tune(const TuningProblem& problem);

}  // namespace afc::tuning
