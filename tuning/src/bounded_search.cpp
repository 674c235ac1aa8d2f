#include "afc/tuning/bounded_search.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <nlopt.hpp>
#include <optional>
#include <stdexcept>

#include "afc/io/input_error.hpp"
#include "afc/tuning/checkpoint.hpp"

namespace afc::tuning {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Everything the objective needs. The search is answered from `replay` (the resumed log's
// entries) while it lasts, then live; each live evaluation is appended to `log` before NLopt sees
// its cost, so the log never lags behind the optimiser by more than the evaluation in progress.
struct Context {
  const std::vector<TunableParameter>* parameters = nullptr;
  const CostFunction* cost = nullptr;
  const SearchOptions* options = nullptr;
  double non_finite_cost = 0.0;
  SearchResult* result = nullptr;
  nlopt::opt* opt = nullptr;
  const std::vector<CheckpointEntry>* replay = nullptr;
  CheckpointWriter* log = nullptr;  ///< null without a checkpoint
  // Live time is measured from `live_since` and added to `elapsed_before` (the logged time of
  // the last replayed evaluation, or 0), so that a budget spans all sessions.
  Clock::time_point live_since;
  double elapsed_before = 0.0;
  double live_seconds = 0.0;
  std::string stop_reason;  ///< set when the objective stopped the search itself
  std::exception_ptr failure;
};

double elapsed_now(const Context& ctx) {
  return ctx.elapsed_before + seconds_between(ctx.live_since, Clock::now());
}

SearchProgress progress_of(const Context& ctx, double elapsed, bool finished) {
  const SearchResult& r = *ctx.result;
  SearchProgress p;
  p.evaluations = r.evaluations;
  p.max_evaluations = ctx.options->max_evaluations;
  p.replayed = r.replayed_evaluations;
  p.best_cost = r.evaluations > 0 ? r.best_cost : std::numeric_limits<double>::infinity();
  p.best_feasible = r.evaluations > 0 && r.best_cost < ctx.options->feasible_below;
  p.elapsed_seconds = elapsed;
  p.live_seconds = ctx.live_seconds;
  p.max_seconds = ctx.options->max_seconds;
  p.finished = finished;
  return p;
}

bool stop_was_requested(const Context& ctx) {
  return ctx.options->stop_requested != nullptr && ctx.options->stop_requested->load();
}

void stop(Context& ctx, const char* reason) {
  ctx.stop_reason = reason;
  ctx.opt->force_stop();
}

// One evaluation: from the log or live; recorded, logged, reported; then the budgets.
double evaluate_candidate(Context& ctx, const std::vector<double>& values) {
  SearchResult& r = *ctx.result;
  const int k = r.evaluations + 1;
  const auto replayed = static_cast<std::size_t>(k) <= ctx.replay->size();
  double c = 0.0, elapsed = 0.0;
  if (replayed) {
    const CheckpointEntry& logged = (*ctx.replay)[static_cast<std::size_t>(k) - 1];
    if (!same_bits(values, logged.values)) {
      throw io::InputError(ctx.options->checkpoint.path, "checkpoint",
                           "the search diverges from the log at evaluation " + std::to_string(k) +
                               " (the optimiser asks for another candidate than the logged one)");
    }
    c = logged.cost;
    elapsed = logged.elapsed_seconds;
    ++r.replayed_evaluations;
    if (static_cast<std::size_t>(k) == ctx.replay->size()) {
      ctx.elapsed_before = elapsed;
      ctx.live_since = Clock::now();
    }
  } else {
    c = (*ctx.cost)(values);
    if (!std::isfinite(c))
      c = ctx.non_finite_cost;
    ctx.live_seconds = seconds_between(ctx.live_since, Clock::now());
    elapsed = ctx.elapsed_before + ctx.live_seconds;
    if (ctx.log != nullptr)
      ctx.log->append({k, values, c, elapsed});
  }
  ++r.evaluations;
  if (r.evaluations == 1 || c < r.best_cost) {
    r.best_cost = c;
    r.best_values = values;
  }
  r.history.push_back({r.evaluations, c, r.best_cost, values});
  r.elapsed_seconds = elapsed;
  if (ctx.options->on_progress)
    ctx.options->on_progress(progress_of(ctx, elapsed, /*finished=*/false));
  // The budget is judged on the logged time while replaying, so a resumed search stops where
  // the original did.
  if (elapsed >= ctx.options->max_seconds)
    stop(ctx, "time budget used");
  else if (stop_was_requested(ctx))
    stop(ctx, "interrupted");
  return c;
}

double objective(unsigned n, const double* unit, double* gradient, void* data) {
  (void)gradient;  // derivative-free algorithms only
  auto& ctx = *static_cast<Context*>(data);
  if (ctx.failure || !ctx.stop_reason.empty())
    return ctx.non_finite_cost;  // stopping: NLopt may still finish its current step
  if (stop_was_requested(ctx)) {
    stop(ctx, "interrupted");
    return ctx.non_finite_cost;
  }
  std::vector<double> values(n);
  for (unsigned i = 0; i < n; ++i)
    values[i] = (*ctx.parameters)[i].from_unit(unit[i]);
  // NLopt's C++ wrapper would swallow an exception into a bare status: keep it to rethrow.
  try {
    return evaluate_candidate(ctx, values);
  } catch (...) {
    ctx.failure = std::current_exception();
    ctx.opt->force_stop();
    return ctx.non_finite_cost;
  }
}

const char* describe(nlopt::result code) {
  switch (code) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stop value reached";
    case nlopt::FTOL_REACHED:
      return "cost tolerance reached";
    case nlopt::XTOL_REACHED:
      return "parameter tolerance reached";
    case nlopt::MAXEVAL_REACHED:
      return "evaluation budget used";
    case nlopt::MAXTIME_REACHED:
      return "time budget used";
    default:
      return "stopped";
  }
}

// The algorithm named `name` (e.g. "LN_BOBYQA"), or -1. nlopt_algorithm_from_string returns -1
// for an unknown name, which is not a value of the enum (undefined behaviour to hold in one; the
// fuzzer's UBSan build caught it), so the names are compared instead.
int algorithm_index(const std::string& name) {
  for (int i = 0; i < NLOPT_NUM_ALGORITHMS; ++i) {
    const char* known = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(i));
    if (known != nullptr && name == known)
      return i;
  }
  return -1;
}

}  // namespace

bool is_derivative_free_algorithm(const std::string& name) {
  if (algorithm_index(name) < 0)
    return false;
  // NLopt names gradient-free algorithms GN_* and LN_*; G*/L* D* need gradients. MLSL and AUGLAG
  // are meta-algorithms that need a local optimiser afc does not configure: not offered.
  if (name.find("MLSL") != std::string::npos || name.find("AUGLAG") != std::string::npos)
    return false;
  return name.size() > 3 && name[1] == 'N' && name[2] == '_';
}

SearchResult minimize_bounded(const std::vector<TunableParameter>& parameters,
                              const std::vector<double>& initial, const CostFunction& cost,
                              const SearchOptions& options, double non_finite_cost) {
  if (parameters.empty())
    throw std::invalid_argument("parameters: nothing to tune");
  if (initial.size() != parameters.size())
    throw std::invalid_argument("initial: wrong size");
  if (!is_derivative_free_algorithm(options.algorithm)) {
    throw std::invalid_argument("algorithm: '" + options.algorithm +
                                "' is not a derivative-free NLopt algorithm (e.g. LN_BOBYQA)");
  }
  if (options.max_evaluations < 1)
    throw std::invalid_argument("max_evaluations: must be >= 1");
  if (!(options.max_seconds > 0.0))
    throw std::invalid_argument("max_seconds: must be > 0");
  for (const auto& p : parameters) {
    const std::string why = p.validate();
    if (!why.empty())
      throw std::invalid_argument("parameters." + p.name + ": " + why);
  }
  const unsigned n = static_cast<unsigned>(parameters.size());
  const int algorithm = algorithm_index(options.algorithm);
  if (algorithm < 0)
    throw std::invalid_argument("algorithm: unknown NLopt algorithm '" + options.algorithm + "'");
  nlopt::opt opt(static_cast<nlopt::algorithm>(algorithm), n);
  nlopt::srand(options.seed);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_maxeval(options.max_evaluations);
  opt.set_xtol_rel(options.relative_tolerance);
  opt.set_initial_step(std::vector<double>(n, options.initial_step));

  const Clock::time_point started = Clock::now();
  SearchResult result;
  std::vector<CheckpointEntry> replay;
  std::optional<CheckpointWriter> log;
  if (!options.checkpoint.path.empty()) {
    if (!std::isfinite(non_finite_cost))
      throw std::invalid_argument("non_finite_cost: must be finite to be logged");
    const CheckpointHeader header{options.checkpoint.source_sha256,
                                  options.algorithm,
                                  options.seed,
                                  options.max_evaluations,
                                  options.relative_tolerance,
                                  options.initial_step,
                                  parameters,
                                  initial};
    const std::string& path = options.checkpoint.path;
    if (options.checkpoint.resume) {
      CheckpointLog logged = read_checkpoint(path);
      const std::string why = checkpoint_mismatch(logged.header, header);
      if (!why.empty())
        throw io::InputError(path, "checkpoint", why);
      log.emplace(CheckpointWriter::resume(path, logged));
      replay = std::move(logged.entries);
    } else {
      log.emplace(CheckpointWriter::create(path, header));
    }
  }
  Context ctx;
  ctx.parameters = &parameters;
  ctx.cost = &cost;
  ctx.options = &options;
  ctx.non_finite_cost = non_finite_cost;
  ctx.result = &result;
  ctx.opt = &opt;
  ctx.replay = &replay;
  ctx.log = log ? &*log : nullptr;
  ctx.live_since = started;
  opt.set_min_objective(objective, &ctx);
  std::vector<double> unit(n);
  for (unsigned i = 0; i < n; ++i)
    unit[i] = parameters[i].to_unit(initial[i]);
  double best = 0.0;
  try {
    result.stop_reason = describe(opt.optimize(unit, best));
  } catch (const nlopt::roundoff_limited&) {
    result.stop_reason = "round-off limited";
  } catch (const nlopt::forced_stop&) {
    result.stop_reason = "forced stop";
  }
  if (ctx.failure)
    std::rethrow_exception(ctx.failure);
  if (!ctx.stop_reason.empty())
    result.stop_reason = ctx.stop_reason;
  result.interrupted = ctx.stop_reason == "interrupted";
  if (!result.interrupted && static_cast<std::size_t>(result.evaluations) < replay.size()) {
    throw io::InputError(options.checkpoint.path, "checkpoint",
                         "the search diverges from the log at evaluation " +
                             std::to_string(result.evaluations + 1) + " (it stopped after " +
                             std::to_string(result.evaluations) + ", the log holds " +
                             std::to_string(replay.size()) + ")");
  }
  if (result.evaluations == 0) {
    if (!result.interrupted)
      throw std::runtime_error("the optimiser evaluated nothing");
    result.best_values = initial;
    result.best_cost = std::numeric_limits<double>::infinity();
  }
  if (result.evaluations > result.replayed_evaluations)
    result.elapsed_seconds = elapsed_now(ctx);
  if (options.on_progress)
    options.on_progress(progress_of(ctx, result.elapsed_seconds, /*finished=*/true));
  return result;
}

}  // namespace afc::tuning
