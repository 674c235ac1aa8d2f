#include "afc/tuning/bounded_search.hpp"

#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

namespace afc::tuning {
namespace {

struct Context {
  const std::vector<TunableParameter>* parameters;
  const CostFunction* cost;
  double non_finite_cost;
  SearchResult* result;
};

double objective(unsigned n, const double* unit, double* gradient, void* data) {
  (void)gradient;  // derivative-free algorithms only
  auto& ctx = *static_cast<Context*>(data);
  std::vector<double> values(n);
  for (unsigned i = 0; i < n; ++i)
    values[i] = (*ctx.parameters)[i].from_unit(unit[i]);
  double c = (*ctx.cost)(values);
  if (!std::isfinite(c))
    c = ctx.non_finite_cost;
  SearchResult& r = *ctx.result;
  ++r.evaluations;
  if (r.evaluations == 1 || c < r.best_cost) {
    r.best_cost = c;
    r.best_values = values;
  }
  r.history.push_back({r.evaluations, c, r.best_cost, values});
  return c;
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

  SearchResult result;
  Context ctx{&parameters, &cost, non_finite_cost, &result};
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
  if (result.evaluations == 0)
    throw std::runtime_error("the optimiser evaluated nothing");
  return result;
}

}  // namespace afc::tuning
