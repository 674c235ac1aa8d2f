// Ipopt adapter: the tunable box in unit coordinates as an Ipopt TNLP. Ipopt's headers stay in
// this file.
#include "afc/tuning/ipopt_search.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include "call_log.hpp"

namespace afc::tuning {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// The finite-difference step in unit coordinates (see the header for the choice).
const double kStep = std::cbrt(std::numeric_limits<double>::epsilon());

// d value / d u of one parameter at u (the chain-rule factor from physical to unit gradients).
double value_per_unit(const TunableParameter& p, double u) {
  if (p.scale == Scale::kLog)
    return p.from_unit(u) * std::log(p.upper / p.lower);
  return p.upper - p.lower;
}

// The stencil [u - h, u + h] cut to [0, 1]: central inside, one-sided at a bound.
struct Stencil {
  double low;
  double high;
};
Stencil stencil_at(double u) {
  const double v = std::clamp(u, 0.0, 1.0);
  return {std::max(0.0, v - kStep), std::min(1.0, v + kStep)};
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

class UnitBoxProblem final : public Ipopt::TNLP {
 public:
  UnitBoxProblem(const std::vector<TunableParameter>& parameters,
                 const std::vector<double>& initial, const CostFunction& cost,
                 const GradientFunction& gradient, const IpoptOptions& options,
                 SearchResult& result)
      : parameters_(parameters),
        initial_(initial),
        cost_(cost),
        gradient_(gradient),
        options_(options),
        result_(result),
        n_(static_cast<Index>(parameters.size())),
        m_(static_cast<Index>(options.constraints.size())) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = n_ * m_;  // dense: constraints of simulated quantities touch every parameter
    nnz_h_lag = 0;        // limited-memory quasi-Newton: no Hessian is evaluated
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    std::fill(x_l, x_l + n, 0.0);
    std::fill(x_u, x_u + n, 1.0);
    std::fill(g_l, g_l + m, -std::numeric_limits<double>::infinity());  // below -1e19: none
    std::fill(g_u, g_u + m, 0.0);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda)
      return false;  // only a primal start is provided (Ipopt's default warm-start settings)
    for (Index i = 0; i < n; ++i)
      x[i] =
          parameters_[static_cast<std::size_t>(i)].to_unit(initial_[static_cast<std::size_t>(i)]);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    return trial_cost(x, obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    if (gradient_) {
      std::vector<double> g;
      if (!call([&] { g = gradient_(values_at(x)); }))
        return false;
      if (g.size() != static_cast<std::size_t>(n)) {
        fail(std::invalid_argument("gradient: returned " + std::to_string(g.size()) +
                                   " values for " + std::to_string(n) + " parameters"));
        return false;
      }
      if (!all_finite(g))
        return false;
      for (Index i = 0; i < n; ++i)
        grad_f[i] = g[static_cast<std::size_t>(i)] * factor(i, x[i]);
      return true;
    }
    std::vector<double> u(x, x + n);
    for (Index i = 0; i < n; ++i) {
      const Stencil s = stencil_at(x[i]);
      double low = 0.0, high = 0.0;
      u[static_cast<std::size_t>(i)] = s.low;
      if (!probe_cost(u, low))
        return false;
      u[static_cast<std::size_t>(i)] = s.high;
      if (!probe_cost(u, high))
        return false;
      u[static_cast<std::size_t>(i)] = x[i];
      grad_f[i] = (high - low) / (s.high - s.low);
    }
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    if (m == 0)
      return true;
    const std::vector<double> values = values_at(x);
    for (Index j = 0; j < m; ++j) {
      if (!constraint_value(static_cast<std::size_t>(j), values, g[j]))
        return false;
    }
    constraint_point_.assign(x, x + n);
    constraint_max_ = *std::max_element(g, g + m);
    consider_trial();
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* i_row, Index* j_col,
                  Number* values) override {
    if (values == nullptr) {
      for (Index j = 0, k = 0; j < m; ++j) {
        for (Index i = 0; i < n; ++i, ++k) {
          i_row[k] = j;
          j_col[k] = i;
        }
      }
      return true;
    }
    const std::vector<double> physical = values_at(x);
    for (Index j = 0; j < m; ++j) {
      const InequalityConstraint& c = options_.constraints[static_cast<std::size_t>(j)];
      Number* row = values + j * n;
      if (c.gradient) {
        std::vector<double> g;
        if (!call([&] { g = c.gradient(physical); }))
          return false;
        if (g.size() != static_cast<std::size_t>(n)) {
          fail(std::invalid_argument("constraints." + c.name + ".gradient: returned " +
                                     std::to_string(g.size()) + " values for " + std::to_string(n) +
                                     " parameters"));
          return false;
        }
        if (!all_finite(g))
          return false;
        for (Index i = 0; i < n; ++i)
          row[i] = g[static_cast<std::size_t>(i)] * factor(i, x[i]);
        continue;
      }
      std::vector<double> u(x, x + n);
      for (Index i = 0; i < n; ++i) {
        const Stencil s = stencil_at(x[i]);
        double low = 0.0, high = 0.0;
        u[static_cast<std::size_t>(i)] = s.low;
        if (!constraint_value(static_cast<std::size_t>(j), values_of(u), low))
          return false;
        u[static_cast<std::size_t>(i)] = s.high;
        if (!constraint_value(static_cast<std::size_t>(j), values_of(u), high))
          return false;
        u[static_cast<std::size_t>(i)] = x[i];
        row[i] = (high - low) / (s.high - s.low);
      }
    }
    return true;
  }

  bool eval_h(Index, const Number*, bool, Number, Index, const Number*, bool, Index, Index*, Index*,
              Number*) override {
    return false;  // never called with hessian_approximation = limited-memory
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    // A stop request ends the search here, between iterations: every call made so far is one the
    // uninterrupted search makes too, so a resume from the log continues it exactly.
    if (options_.stop_requested != nullptr && options_.stop_requested->load())
      interrupted_ = true;
    return !budget_used_ && !interrupted_ && !error_;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index m, const Number* g, const Number*, Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    final_point_.assign(x, x + n);
    final_cost_ = obj_value;
    final_feasible_ = std::isfinite(obj_value) && std::all_of(g, g + m, [&](double v) {
                        return v <= options_.constraint_tolerance;
                      });
  }

  // After the solve: rethrows a callback's exception, then fills the result's answer.
  void conclude() {
    if (error_)
      std::rethrow_exception(error_);
    const bool converged = status_ == Ipopt::SUCCESS || status_ == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    if (!final_point_.empty() && ((converged && final_feasible_) || !has_best_)) {
      result_.best_values = values_of(final_point_);
      result_.best_cost = final_cost_;
    } else if (has_best_) {
      result_.best_values = values_of(best_point_);
      result_.best_cost = best_cost_;
    } else {
      result_.best_values = initial_;
      result_.best_cost = std::numeric_limits<double>::quiet_NaN();
    }
  }

  bool budget_used() const { return budget_used_; }
  bool interrupted() const { return interrupted_; }

 private:
  std::vector<double> values_of(const std::vector<double>& u) const {
    std::vector<double> v(u.size());
    for (std::size_t i = 0; i < u.size(); ++i)
      v[i] = parameters_[i].from_unit(u[i]);
    return v;
  }
  std::vector<double> values_at(const Number* x) const {
    return values_of(std::vector<double>(x, x + n_));
  }
  double factor(Index i, double u) const {
    return value_per_unit(parameters_[static_cast<std::size_t>(i)], u);
  }

  // Runs a user callback; an exception ends the search and is rethrown by conclude().
  template <typename F>
  bool call(F&& f) {
    try {
      f();
      return true;
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  }
  template <typename E>
  void fail(const E& e) {
    error_ = std::make_exception_ptr(e);
  }

  // One counted call of the cost; false when refused (budget), thrown, or not finite.
  bool counted_cost(const std::vector<double>& u, double& c) {
    if (result_.evaluations >= options_.max_evaluations) {
      budget_used_ = true;
      return false;
    }
    const std::vector<double> values = values_of(u);
    if (!call([&] { c = cost_(values); }))
      return false;
    ++result_.evaluations;
    result_.history.push_back(
        {result_.evaluations, c, has_best_ ? std::min(best_cost_, c) : c, values});
    return std::isfinite(c);
  }

  bool trial_cost(const Number* x, double& c) {
    const std::vector<double> u(x, x + n_);
    if (u != cost_point_) {
      cost_point_.clear();
      if (!counted_cost(u, cost_value_))
        return false;
      cost_point_ = u;
    }
    c = cost_value_;
    consider_trial();
    return true;
  }

  bool probe_cost(const std::vector<double>& u, double& c) {
    if (u == cost_point_) {  // a stencil cut at a bound reuses the trial point
      c = cost_value_;
      return true;
    }
    return counted_cost(u, c);
  }

  bool constraint_value(std::size_t j, const std::vector<double>& values, double& out) {
    const InequalityConstraint& c = options_.constraints[j];
    if (!call([&] { out = c.value(values); }))
      return false;
    return std::isfinite(out);
  }

  // A trial point whose cost and constraints are both known competes for the best feasible one.
  void consider_trial() {
    if (cost_point_.empty())
      return;
    if (m_ > 0 &&
        (constraint_point_ != cost_point_ || constraint_max_ > options_.constraint_tolerance))
      return;
    if (!has_best_ || cost_value_ < best_cost_) {
      has_best_ = true;
      best_cost_ = cost_value_;
      best_point_ = cost_point_;
    }
  }

  const std::vector<TunableParameter>& parameters_;
  const std::vector<double>& initial_;
  const CostFunction& cost_;
  const GradientFunction& gradient_;
  const IpoptOptions& options_;
  SearchResult& result_;
  const Index n_;
  const Index m_;

  std::vector<double> cost_point_;  ///< the last trial point whose cost is known (empty: none)
  double cost_value_ = 0.0;
  std::vector<double> constraint_point_;  ///< the last point whose constraints are known
  double constraint_max_ = 0.0;
  bool has_best_ = false;
  double best_cost_ = 0.0;
  std::vector<double> best_point_;
  bool budget_used_ = false;
  bool interrupted_ = false;
  std::exception_ptr error_;
  Ipopt::SolverReturn status_ = Ipopt::UNASSIGNED;
  std::vector<double> final_point_;
  double final_cost_ = 0.0;
  bool final_feasible_ = false;
};

std::string describe(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "converged (Solve_Succeeded)";
    case Ipopt::Solved_To_Acceptable_Level:
      return "converged to the acceptable tolerance (Solved_To_Acceptable_Level)";
    case Ipopt::Infeasible_Problem_Detected:
      return "constraints appear infeasible (Infeasible_Problem_Detected)";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "search direction too small (Search_Direction_Becomes_Too_Small)";
    case Ipopt::Diverging_Iterates:
      return "iterates diverging (Diverging_Iterates)";
    case Ipopt::User_Requested_Stop:
      return "stopped by the callback (User_Requested_Stop)";
    case Ipopt::Feasible_Point_Found:
      return "feasible point found (Feasible_Point_Found)";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "iteration limit reached (Maximum_Iterations_Exceeded)";
    case Ipopt::Restoration_Failed:
      return "restoration phase failed (Restoration_Failed)";
    case Ipopt::Error_In_Step_Computation:
      return "error in the step computation (Error_In_Step_Computation)";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "time limit reached (Maximum_CpuTime_Exceeded)";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "not enough degrees of freedom (Not_Enough_Degrees_Of_Freedom)";
    case Ipopt::Invalid_Problem_Definition:
      return "invalid problem definition (Invalid_Problem_Definition)";
    case Ipopt::Invalid_Option:
      return "invalid option (Invalid_Option)";
    case Ipopt::Invalid_Number_Detected:
      return "cost, gradient or constraint not finite (Invalid_Number_Detected)";
    case Ipopt::Unrecoverable_Exception:
      return "unrecoverable exception in Ipopt (Unrecoverable_Exception)";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "exception thrown (NonIpopt_Exception_Thrown)";
    case Ipopt::Insufficient_Memory:
      return "insufficient memory (Insufficient_Memory)";
    case Ipopt::Internal_Error:
      return "internal error in Ipopt (Internal_Error)";
  }
  return "unknown Ipopt status " + std::to_string(static_cast<int>(status));
}

void validate(const std::vector<TunableParameter>& parameters, const std::vector<double>& initial,
              const CostFunction& cost, const IpoptOptions& options) {
  detail::validate_box_and_start(parameters, initial);
  if (!cost)
    throw std::invalid_argument("cost: no function given");
  if (options.max_evaluations < 1)
    throw std::invalid_argument("max_evaluations: must be >= 1");
  if (options.max_iterations < 1)
    throw std::invalid_argument("max_iterations: must be >= 1");
  if (!(options.tolerance > 0.0))
    throw std::invalid_argument("tolerance: must be > 0");
  if (!(options.constraint_tolerance > 0.0))
    throw std::invalid_argument("constraint_tolerance: must be > 0");
  if (!(options.acceptable_tolerance > 0.0))
    throw std::invalid_argument("acceptable_tolerance: must be > 0");
  if (options.acceptable_iterations < 0)
    throw std::invalid_argument("acceptable_iterations: must be >= 0");
  if (options.quasi_newton_memory < 1)
    throw std::invalid_argument("quasi_newton_memory: must be >= 1");
  for (std::size_t j = 0; j < options.constraints.size(); ++j) {
    const InequalityConstraint& c = options.constraints[j];
    const std::string field =
        "constraints." + (c.name.empty() ? std::to_string(j) : c.name) + ".value";
    if (!c.value)
      throw std::invalid_argument(field + ": no function given");
  }
}

void set_option(Ipopt::IpoptApplication& app, const std::string& name, const std::string& value) {
  if (!app.Options()->SetStringValue(name, value))
    throw std::logic_error("Ipopt refused option " + name + " = " + value);
}
void set_option(Ipopt::IpoptApplication& app, const std::string& name, int value) {
  if (!app.Options()->SetIntegerValue(name, value))
    throw std::logic_error("Ipopt refused option " + name);
}
void set_option(Ipopt::IpoptApplication& app, const std::string& name, double value) {
  if (!app.Options()->SetNumericValue(name, value))
    throw std::logic_error("Ipopt refused option " + name);
}

// What a checkpoint log of minimize_ipopt is written for: the box, the start and every option that
// changes the calls Ipopt makes.
CheckpointHeader checkpoint_header(const std::vector<TunableParameter>& parameters,
                                   const std::vector<double>& initial, bool exact_gradient,
                                   const IpoptOptions& o) {
  CheckpointHeader h;
  h.source_sha256 = o.checkpoint.source_sha256;
  h.algorithm = "ipopt";
  h.seed = 0;  // deterministic
  h.max_evaluations = o.max_evaluations;
  h.relative_tolerance = o.tolerance;
  h.parameters = parameters;
  h.initial = initial;
  h.settings = std::string("gradient ") + (exact_gradient ? "given" : "central differences");
  for (const std::string& s :
       {detail::setting("max_iterations", o.max_iterations),
        detail::setting("constraint_tolerance", o.constraint_tolerance),
        detail::setting("acceptable_tolerance", o.acceptable_tolerance),
        detail::setting("acceptable_iterations", o.acceptable_iterations),
        detail::setting("quasi_newton_memory", o.quasi_newton_memory),
        detail::setting("constraints", static_cast<int>(o.constraints.size()))})
    h.settings += ", " + s;
  for (const InequalityConstraint& c : o.constraints)
    h.settings += std::string(", ") + c.name + (c.gradient ? " (gradient given)" : "");
  return h;
}

SearchResult minimize_ipopt_logged(const std::vector<TunableParameter>& parameters,
                                   const std::vector<double>& initial, const CostFunction& cost,
                                   const GradientFunction& gradient, const IpoptOptions& options);

}  // namespace

SearchResult minimize_ipopt(const std::vector<TunableParameter>& parameters,
                            const std::vector<double>& initial, const CostFunction& cost,
                            const GradientFunction& gradient, const IpoptOptions& options) {
  validate(parameters, initial, cost, options);
  if (!options.checkpoint.path.empty())
    return minimize_ipopt_logged(parameters, initial, cost, gradient, options);

  // Created without a console journal, so that nothing can reach stdout even before the
  // print level takes effect; `sb` suppresses the banner.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);
  set_option(*app, "print_level", 0);
  set_option(*app, "sb", "yes");
  set_option(*app, "hessian_approximation", "limited-memory");
  set_option(*app, "limited_memory_max_history", options.quasi_newton_memory);
  set_option(*app, "max_iter", options.max_iterations);
  set_option(*app, "tol", options.tolerance);
  set_option(*app, "constr_viol_tol", options.constraint_tolerance);
  set_option(*app, "acceptable_tol", options.acceptable_tolerance);
  set_option(*app, "acceptable_iter", options.acceptable_iterations);
  // Ipopt relaxes every bound by 1e-8 by default; without that the iterates stay in the unit box
  // (the cost is never asked for a clamped point) and c <= 0 is not widened beyond the tolerance.
  set_option(*app, "bound_relax_factor", 0.0);
  // An empty options-file name: no ipopt.opt from the working directory changes the run.
  if (app->Initialize("") != Ipopt::Solve_Succeeded)
    throw std::logic_error("Ipopt failed to initialise");

  SearchResult result;
  Ipopt::SmartPtr<UnitBoxProblem> problem =
      new UnitBoxProblem(parameters, initial, cost, gradient, options, result);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(problem);
  problem->conclude();
  result.interrupted = problem->interrupted();
  result.stop_reason = result.interrupted       ? "interrupted"
                       : problem->budget_used() ? "evaluation budget used"
                                                : describe(status);
  return result;
}

namespace {

// Every call of the cost, the gradient and the constraints through a CallLog: logged, or on
// resume answered from the log; Ipopt is deterministic given the same answers.
SearchResult minimize_ipopt_logged(const std::vector<TunableParameter>& parameters,
                                   const std::vector<double>& initial, const CostFunction& cost,
                                   const GradientFunction& gradient, const IpoptOptions& options) {
  detail::CallLog log(options.checkpoint,
                      checkpoint_header(parameters, initial, bool(gradient), options));
  const CostFunction logged_cost = [&](const std::vector<double>& v) {
    return log.cost(v, [&] { return cost(v); });
  };
  GradientFunction logged_gradient;
  if (gradient) {
    logged_gradient = [&](const std::vector<double>& v) {
      return log.outputs("gradient", v, [&] { return gradient(v); });
    };
  }
  IpoptOptions logged = options;
  logged.checkpoint = CheckpointOptions{};
  for (std::size_t j = 0; j < options.constraints.size(); ++j) {
    const InequalityConstraint& c = options.constraints[j];
    const std::string index = std::to_string(j);
    logged.constraints[j].value = [&log, &c, index](const std::vector<double>& v) {
      return log.outputs("constraint " + index, v, [&] { return std::vector<double>{c.value(v)}; })
          .at(0);
    };
    if (c.gradient) {
      logged.constraints[j].gradient = [&log, &c, index](const std::vector<double>& v) {
        return log.outputs("constraint_gradient " + index, v, [&] { return c.gradient(v); });
      };
    }
  }
  SearchResult result = minimize_ipopt(parameters, initial, logged_cost, logged_gradient, logged);
  if (!result.interrupted)  // a run stopped while replaying has not reached the log's end
    log.check_log_used_up();
  result.replayed_evaluations = log.replayed_costs();
  result.elapsed_seconds = log.elapsed_seconds();
  return result;
}

}  // namespace

}  // namespace afc::tuning
