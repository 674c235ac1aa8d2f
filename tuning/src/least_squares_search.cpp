// Ceres adapter: Levenberg-Marquardt on a residual vector over the tunable box in unit
// coordinates, with a central-difference Jacobian. Ceres' headers stay in this file.
#include "afc/tuning/least_squares_search.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#include "call_log.hpp"

namespace afc::tuning {
namespace {

// The finite-difference step in unit coordinates: cbrt(eps) balances the central difference's
// truncation error h^2 |r'''| / 6 against the round-off eps |r| / h.
const double kStep = std::cbrt(std::numeric_limits<double>::epsilon());

double half_squared_norm(const std::vector<double>& r) {
  double s = 0.0;
  for (double v : r)
    s += v * v;
  return 0.5 * s;
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// Everything the (const) Ceres callbacks update: the evaluation count and history, the cached
// residuals of the last trial point, and how the search must end.
class ResidualEvaluator {
 public:
  ResidualEvaluator(const std::vector<TunableParameter>& parameters,
                    const ResidualFunction& residuals, const LeastSquaresOptions& options,
                    SearchResult& result)
      : parameters_(parameters), residuals_(residuals), options_(options), result_(result) {}

  // The first call, at the start: fixes the residual count (m).
  std::vector<double> start(const std::vector<double>& u) {
    std::vector<double> r = evaluate(u, false);
    if (error_)
      std::rethrow_exception(error_);
    if (r.empty())
      throw std::invalid_argument("residuals: the function returned no residuals");
    if (!all_finite(r))
      throw std::invalid_argument("initial: the residuals are not finite at the initial values");
    residual_count_ = r.size();
    held_.assign(u.size(), false);
    current_ = {u, r, std::vector<double>(r.size() * u.size(), 0.0),
                std::vector<bool>(u.size(), false)};
    return r;
  }

  std::size_t residual_count() const { return residual_count_; }

  // r and optionally dr/du (row-major m x n) at u; false for a failed evaluation.
  bool evaluate_at(const double* unit, double* residuals, double* jacobian) {
    return evaluate_at(unit, residuals, jacobian, held_, false);
  }

  // As evaluate_at, with the columns of the `held` coordinates left zero (not probed). With
  // `refuse_past_budget`, false (budget used) rather than probe a column past the budget: for the
  // active-set loop's sign check, whose columns of held coordinates are not covered by the
  // affordability test of trial points.
  bool evaluate_at(const double* unit, double* residuals, double* jacobian,
                   const std::vector<bool>& held, bool refuse_past_budget) {
    const std::size_t n = parameters_.size();
    const std::vector<double> u(unit, unit + n);
    // The points evaluated last and before it are kept with their residuals and the Jacobian
    // columns probed there: Ceres asks again for an unchanged point (each active-set solve starts
    // with one; its final iterate may be the point before its last, rejected, trial), and the
    // loop's sign check takes one more. Those are answered without evaluating again.
    if (u == previous_.u)
      std::swap(current_, previous_);
    if (u != current_.u) {
      // A trial point is evaluated only when its Jacobian would be affordable too, so that an
      // accepted step never lacks one.
      if (result_.evaluations + 1 + 2 * static_cast<int>(n) > options_.max_evaluations) {
        budget_used_ = true;
        return false;
      }
      std::vector<double> r = evaluate(u, false);
      if (!finite_of_right_length(r))
        return false;
      previous_ = std::move(current_);
      current_ = {u, std::move(r), std::vector<double>(residual_count_ * n, 0.0),
                  std::vector<bool>(n, false)};
    }
    const std::vector<double>& center_r = current_.r;
    std::copy(center_r.begin(), center_r.end(), residuals);
    if (jacobian == nullptr)
      return true;
    std::vector<double> probe = u;
    for (std::size_t i = 0; i < n; ++i) {
      if (held[i]) {
        for (std::size_t k = 0; k < residual_count_; ++k)
          jacobian[k * n + i] = 0.0;
        continue;
      }
      if (current_.known[i]) {
        for (std::size_t k = 0; k < residual_count_; ++k)
          jacobian[k * n + i] = current_.jacobian[k * n + i];
        continue;
      }
      if (refuse_past_budget && result_.evaluations + 2 > options_.max_evaluations) {
        budget_used_ = true;
        return false;
      }
      const double low = std::max(0.0, u[i] - kStep);
      const double high = std::min(1.0, u[i] + kStep);
      std::vector<double> r_low = center_r, r_high = center_r;
      bool low_ok = true, high_ok = true;
      if (low < u[i]) {
        probe[i] = low;
        r_low = evaluate(probe, true);
        low_ok = finite_of_right_length(r_low);
      }
      if (high > u[i]) {
        probe[i] = high;
        r_high = evaluate(probe, true);
        high_ok = finite_of_right_length(r_high);
      }
      probe[i] = u[i];
      if (error_) {
        // Ends the search at the next iteration callback. A failed Jacobian is not returned:
        // Ceres logs one at its first iteration to stderr whatever its logging type.
        std::fill(jacobian, jacobian + residual_count_ * n, 0.0);
        return true;
      }
      // A failed side falls back to the one-sided difference with the centre; with both failed
      // the column is zero (the coordinate does not move in this step).
      double a = low, b = high;
      if (!low_ok) {
        r_low = center_r;
        a = u[i];
      }
      if (!high_ok) {
        r_high = center_r;
        b = u[i];
      }
      for (std::size_t k = 0; k < residual_count_; ++k) {
        jacobian[k * n + i] = b > a ? (r_high[k] - r_low[k]) / (b - a) : 0.0;
        current_.jacobian[k * n + i] = jacobian[k * n + i];
      }
      current_.known[i] = true;
    }
    gradient_u_ = u;
    gradient_.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < residual_count_; ++k)
        gradient_[i] += center_r[k] * jacobian[k * n + i];
    }
    return true;
  }

  /// True when u is the point of the last Jacobian and a coordinate not held sits on a bound
  /// with the gradient J^T r pointing out of the box there.
  bool pushes_out_of_a_bound(const std::vector<double>& u) const {
    if (u != gradient_u_)
      return false;
    for (std::size_t i = 0; i < u.size(); ++i) {
      if (!held_[i] && ((u[i] <= 0.0 && gradient_[i] > 0.0) || (u[i] >= 1.0 && gradient_[i] < 0.0)))
        return true;
    }
    return false;
  }

  /// Coordinates held constant by the active set (their Jacobian columns are not probed).
  void hold(const std::vector<bool>& held) { held_ = held; }

  bool must_stop() const { return budget_used_ || interrupted_ || error_ != nullptr; }
  /// Notes a stop request (LeastSquaresOptions::stop_requested); true when there is one.
  bool poll_stop_request() {
    if (options_.stop_requested != nullptr && options_.stop_requested->load())
      interrupted_ = true;
    return interrupted_;
  }
  bool budget_used() const { return budget_used_; }
  bool interrupted() const { return interrupted_; }
  void rethrow_any() const {
    if (error_)
      std::rethrow_exception(error_);
  }

 private:
  // One counted call of the residual function, recorded in the history.
  std::vector<double> evaluate(const std::vector<double>& u, bool probe) {
    std::vector<double> values(u.size());
    for (std::size_t i = 0; i < u.size(); ++i)
      values[i] = parameters_[i].from_unit(u[i]);
    std::vector<double> r;
    try {
      r = residuals_(values);
    } catch (...) {
      error_ = std::current_exception();
      return {};
    }
    ++result_.evaluations;
    const double cost = all_finite(r) ? half_squared_norm(r) : std::nan("");
    if (!probe && std::isfinite(cost) && (!has_best_ || cost < best_cost_)) {
      has_best_ = true;
      best_cost_ = cost;
    }
    result_.history.push_back({result_.evaluations, cost, has_best_ ? best_cost_ : cost, values});
    return r;
  }

  bool finite_of_right_length(const std::vector<double>& r) {
    if (error_)
      return false;
    if (r.size() != residual_count_) {
      error_ = std::make_exception_ptr(
          std::invalid_argument("residuals: returned " + std::to_string(r.size()) +
                                " values, the first call " + std::to_string(residual_count_)));
      return false;
    }
    return all_finite(r);
  }

  const std::vector<TunableParameter>& parameters_;
  const ResidualFunction& residuals_;
  const LeastSquaresOptions& options_;
  SearchResult& result_;
  std::size_t residual_count_ = 0;
  std::vector<bool> held_;
  // An evaluated point: its residuals and the Jacobian columns probed there (row-major m x n,
  // valid where known).
  struct Point {
    std::vector<double> u;  ///< empty: none
    std::vector<double> r;
    std::vector<double> jacobian;
    std::vector<bool> known;
  };
  Point current_;   ///< the last point evaluated successfully (the centre of the next Jacobian)
  Point previous_;  ///< the one before it
  std::vector<double> gradient_u_;  ///< the point of the last Jacobian
  std::vector<double> gradient_;    ///< J^T r there (0 in held coordinates)
  bool has_best_ = false;
  double best_cost_ = 0.0;
  bool budget_used_ = false;
  bool interrupted_ = false;
  std::exception_ptr error_;
};

class CentralDifferenceResidual final : public ceres::CostFunction {
 public:
  CentralDifferenceResidual(ResidualEvaluator& evaluator, int parameter_count)
      : evaluator_(evaluator) {
    set_num_residuals(static_cast<int>(evaluator.residual_count()));
    mutable_parameter_block_sizes()->push_back(parameter_count);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    return evaluator_.evaluate_at(parameters[0], residuals,
                                  jacobians == nullptr ? nullptr : jacobians[0]);
  }

 private:
  ResidualEvaluator& evaluator_;
};

// Ends the solve once the budget is used or a callback threw (Ceres keeps the last accepted
// iterate with SOLVER_TERMINATE_SUCCESSFULLY), and as soon as the iterate reaches a bound that
// the gradient pushes against: the active-set loop then holds that coordinate, instead of
// letting Ceres' projected steps stall there.
class StopWhenAsked final : public ceres::IterationCallback {
 public:
  StopWhenAsked(ResidualEvaluator& evaluator, const std::vector<double>& iterate)
      : evaluator_(evaluator), iterate_(iterate) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    // A stop request is taken here, between iterations: every call made so far is one the
    // uninterrupted search makes too, so a resume from the log continues it exactly.
    if (evaluator_.poll_stop_request() || evaluator_.must_stop())
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    if (evaluator_.pushes_out_of_a_bound(iterate_)) {
      bound_reached_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool bound_reached() const { return bound_reached_; }

 private:
  ResidualEvaluator& evaluator_;
  const std::vector<double>& iterate_;  ///< updated by Ceres every iteration
  bool bound_reached_ = false;
};

void validate(const std::vector<TunableParameter>& parameters, const std::vector<double>& initial,
              const ResidualFunction& residuals, const LeastSquaresOptions& options) {
  detail::validate_box_and_start(parameters, initial);
  if (!residuals)
    throw std::invalid_argument("residuals: no function given");
  const int minimum = 1 + 2 * static_cast<int>(parameters.size());
  if (options.max_evaluations < minimum) {
    throw std::invalid_argument("max_evaluations: must be >= 1 + 2 n = " + std::to_string(minimum) +
                                " (the start and one Jacobian)");
  }
  if (options.max_iterations < 1)
    throw std::invalid_argument("max_iterations: must be >= 1");
  if (!(options.function_tolerance >= 0.0) || !(options.gradient_tolerance >= 0.0) ||
      !(options.parameter_tolerance >= 0.0))
    throw std::invalid_argument("tolerances: must be >= 0");
}

// One Levenberg-Marquardt solve from `unit` (updated in place) with the `held` coordinates
// constant; `bound_reached` tells whether it was cut short at a bound (see StopWhenAsked).
ceres::Solver::Summary solve_with_held(ResidualEvaluator& evaluator,
                                       const LeastSquaresOptions& options,
                                       const std::vector<bool>& held, std::vector<double>& unit,
                                       bool& bound_reached) {
  const int n = static_cast<int>(unit.size());
  ceres::Problem problem;  // owns the cost function and the manifold
  problem.AddResidualBlock(new CentralDifferenceResidual(evaluator, n), nullptr, unit.data());
  for (int i = 0; i < n; ++i) {
    problem.SetParameterLowerBound(unit.data(), i, 0.0);
    problem.SetParameterUpperBound(unit.data(), i, 1.0);
  }
  std::vector<int> constant;
  for (int i = 0; i < n; ++i) {
    if (held[static_cast<std::size_t>(i)])
      constant.push_back(i);
  }
  if (constant.size() == unit.size())
    problem.SetParameterBlockConstant(unit.data());  // a corner: nothing left to solve
  else if (!constant.empty())
    problem.SetManifold(unit.data(), new ceres::SubsetManifold(n, constant));
  evaluator.hold(held);

  ceres::Solver::Options solver;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.gradient_tolerance = options.gradient_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.num_threads = 1;  // the residual function need not be thread-safe
  solver.minimizer_progress_to_stdout = false;
  solver.logging_type = ceres::SILENT;
  solver.update_state_every_iteration = true;  // for the callback's look at the iterate
  StopWhenAsked stop(evaluator, unit);
  solver.callbacks.push_back(&stop);

  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  evaluator.rethrow_any();
  bound_reached = stop.bound_reached();
  return summary;
}

// What a checkpoint log of minimize_least_squares is written for.
CheckpointHeader checkpoint_header(const std::vector<TunableParameter>& parameters,
                                   const std::vector<double>& initial,
                                   const LeastSquaresOptions& o) {
  CheckpointHeader h;
  h.source_sha256 = o.checkpoint.source_sha256;
  h.algorithm = "ceres_lm";
  h.seed = 0;  // deterministic
  h.max_evaluations = o.max_evaluations;
  h.relative_tolerance = o.function_tolerance;
  h.parameters = parameters;
  h.initial = initial;
  h.settings = detail::setting("max_iterations", o.max_iterations) + ", " +
               detail::setting("gradient_tolerance", o.gradient_tolerance) + ", " +
               detail::setting("parameter_tolerance", o.parameter_tolerance);
  return h;
}

}  // namespace

SearchResult minimize_least_squares(const std::vector<TunableParameter>& parameters,
                                    const std::vector<double>& initial,
                                    const ResidualFunction& residuals,
                                    const LeastSquaresOptions& options) {
  validate(parameters, initial, residuals, options);
  if (!options.checkpoint.path.empty()) {
    // Every residual evaluation through the log; Ceres is deterministic given the same residuals.
    detail::CallLog log(options.checkpoint, checkpoint_header(parameters, initial, options));
    LeastSquaresOptions unlogged = options;
    unlogged.checkpoint = CheckpointOptions{};
    SearchResult result = minimize_least_squares(
        parameters, initial,
        [&](const std::vector<double>& v) {
          return log.outputs("residuals", v, [&] { return residuals(v); });
        },
        unlogged);
    if (!result.interrupted)  // a run stopped while replaying has not reached the log's end
      log.check_log_used_up();
    result.replayed_evaluations = log.replayed_calls();
    result.elapsed_seconds = log.elapsed_seconds();
    return result;
  }
  const std::size_t n = parameters.size();
  std::vector<double> unit(n);
  for (std::size_t i = 0; i < n; ++i)
    unit[i] = parameters[i].to_unit(initial[i]);

  SearchResult result;
  ResidualEvaluator evaluator(parameters, residuals, options, result);
  const double initial_cost = half_squared_norm(evaluator.start(unit));
  const std::size_t m = evaluator.residual_count();

  // Ceres keeps the iterates in the box by projection, which can stall short of the solution when
  // a bound is active (the unprojected step keeps pointing out). An active-set loop completes
  // it: a coordinate on a bound whose gradient component g_i = (J^T r)_i points out of the box is
  // held there and the rest solved again; a held one whose g_i points inside is released. It
  // ends when the set no longer changes (the KKT sign conditions hold) or after 2 n + 1 solves.
  std::vector<bool> held(n, false);
  ceres::Solver::Summary summary;
  bool usable = false;
  bool bound_reached = false;
  bool settled = false;
  for (std::size_t round = 0; round <= 2 * n; ++round) {
    summary = solve_with_held(evaluator, options, held, unit, bound_reached);
    usable = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
    if (!usable || evaluator.budget_used() || evaluator.interrupted())
      break;
    std::vector<double> r(m), jacobian(m * n);
    if (!evaluator.evaluate_at(unit.data(), r.data(), jacobian.data(), std::vector<bool>(n, false),
                               /*refuse_past_budget=*/true))
      break;  // the budget allows no full Jacobian
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      double g = 0.0;
      for (std::size_t k = 0; k < m; ++k)
        g += r[k] * jacobian[k * n + i];
      const bool outward = (unit[i] <= 0.0 && g > 0.0) || (unit[i] >= 1.0 && g < 0.0);
      if (outward != held[i]) {
        held[i] = outward;
        changed = true;
      }
    }
    if (!changed) {
      settled = true;
      break;
    }
  }

  if (usable) {
    for (std::size_t i = 0; i < n; ++i)
      result.best_values.push_back(parameters[i].from_unit(unit[i]));
    result.best_cost = summary.final_cost;
  } else {
    result.best_values = initial;
    result.best_cost = initial_cost;
  }
  result.interrupted = evaluator.interrupted();
  if (result.interrupted) {
    result.stop_reason = "interrupted";
  } else if (evaluator.budget_used()) {
    result.stop_reason = "evaluation budget used";
  } else if (usable && !settled && bound_reached) {
    result.stop_reason = "active set still changing after " + std::to_string(2 * n + 1) + " solves";
  } else {
    result.stop_reason = std::string(ceres::TerminationTypeToString(summary.termination_type)) +
                         ": " + summary.message;
    std::string names;
    for (std::size_t i = 0; i < n; ++i) {
      if (held[i])
        names += (names.empty() ? "" : ", ") + parameters[i].name;
    }
    if (!names.empty())
      result.stop_reason += " (held on a bound: " + names + ")";
  }
  return result;
}

}  // namespace afc::tuning
