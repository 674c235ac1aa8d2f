#include "afc/tuning/ipopt_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace afc::tuning {
namespace {

using Values = std::vector<double>;

double rosenbrock(const Values& v) {
  const double x = v[0], y = v[1];
  return (1 - x) * (1 - x) + 100 * (y - x * x) * (y - x * x);
}
Values rosenbrock_gradient(const Values& v) {
  const double x = v[0], y = v[1];
  return {-2 * (1 - x) - 400 * x * (y - x * x), 200 * (y - x * x)};
}

// The box puts the minimiser (1, 1) at unit coordinates (0.75, 0.5): interior.
std::vector<TunableParameter> rosenbrock_box() {
  return {{"x", -2.0, 2.0}, {"y", -1.0, 3.0}};
}

IpoptOptions tight() {
  IpoptOptions o;
  o.tolerance = 1e-12;
  o.max_iterations = 500;
  o.max_evaluations = 5000;
  return o;
}

// The message of the std::invalid_argument `f` throws ("" if it throws none).
template <typename F>
std::string ipopt_invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(IpoptSearch, RosenbrockWithExactGradientReachesTheMinimiser) {
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const SearchResult r =
      minimize_ipopt(rosenbrock_box(), {-1.2, 1.0}, rosenbrock, rosenbrock_gradient, tight());
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");  // no banner, no iteration log
  EXPECT_EQ(err, "");
  EXPECT_NE(r.stop_reason.find("converged"), std::string::npos) << r.stop_reason;
  ASSERT_EQ(r.best_values.size(), 2u);
  EXPECT_NEAR(r.best_values[0], 1.0, 1e-6);
  EXPECT_NEAR(r.best_values[1], 1.0, 1e-6);
  EXPECT_LT(r.best_cost, 1e-12);
  EXPECT_EQ(static_cast<int>(r.history.size()), r.evaluations);
  EXPECT_EQ(r.history.back().evaluation, r.evaluations);
}

TEST(IpoptSearch, RosenbrockWithFiniteDifferencesReachesTheMinimiser) {
  // The default tolerances: a finite-difference gradient is the cost's gradient only to ~1e-7
  // here, so a KKT error of 1e-12 cannot be certified; Ipopt ends at the acceptable level.
  IpoptOptions o = tight();
  o.tolerance = IpoptOptions().tolerance;
  testing::internal::CaptureStdout();
  const SearchResult r = minimize_ipopt(rosenbrock_box(), {-1.2, 1.0}, rosenbrock, nullptr, o);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_NE(r.stop_reason.find("converged"), std::string::npos) << r.stop_reason;
  EXPECT_NEAR(r.best_values[0], 1.0, 1e-6);
  EXPECT_NEAR(r.best_values[1], 1.0, 1e-6);
  // Each finite-difference gradient costs 2 n = 4 probes, all counted and recorded.
  EXPECT_EQ(static_cast<int>(r.history.size()), r.evaluations);
  EXPECT_GT(r.evaluations, 4);
}

TEST(IpoptSearch, LogScaleAppliesTheChainRule) {
  // f(k) = (ln k - ln 3)^2 on k in [0.1, 100] (log scale): minimiser k = 3. The exact gradient
  // is in k; a missing or wrong chain-rule factor k ln(1000) would move or stall the search.
  const std::vector<TunableParameter> p = {{"k", 0.1, 100.0, Scale::kLog}};
  const auto f = [](const Values& v) { return std::pow(std::log(v[0] / 3.0), 2); };
  const auto g = [](const Values& v) { return Values{2 * std::log(v[0] / 3.0) / v[0]}; };
  const SearchResult exact = minimize_ipopt(p, {50.0}, f, g, tight());
  EXPECT_NEAR(exact.best_values[0], 3.0, 1e-7);
  const SearchResult fd = minimize_ipopt(p, {50.0}, f, nullptr, tight());
  EXPECT_NEAR(fd.best_values[0], 3.0, 1e-6);
}

TEST(IpoptSearch, OptimumOnABound) {
  // (x - 3)^2 + (y + 1)^2 on [0, 2] x [0, 5]: the unconstrained minimiser (3, -1) lies outside,
  // the box minimiser is the corner (2, 0) where the gradient (-2, 2) points out of the box.
  const std::vector<TunableParameter> p = {{"x", 0.0, 2.0}, {"y", 0.0, 5.0}};
  const auto f = [](const Values& v) { return (v[0] - 3) * (v[0] - 3) + (v[1] + 1) * (v[1] + 1); };
  const auto g = [](const Values& v) { return Values{2 * (v[0] - 3), 2 * (v[1] + 1)}; };
  for (const bool exact : {true, false}) {
    const SearchResult r =
        minimize_ipopt(p, {1.0, 2.5}, f, exact ? GradientFunction(g) : nullptr, tight());
    EXPECT_NE(r.stop_reason.find("converged"), std::string::npos) << r.stop_reason;
    EXPECT_NEAR(r.best_values[0], 2.0, 1e-6) << "exact gradient: " << exact;
    EXPECT_NEAR(r.best_values[1], 0.0, 1e-6) << "exact gradient: " << exact;
    EXPECT_NEAR(r.best_cost, 2.0, 1e-5);
    for (const SearchRecord& record : r.history) {  // never evaluated outside the box
      EXPECT_GE(record.values[0], 0.0);
      EXPECT_LE(record.values[0], 2.0);
      EXPECT_GE(record.values[1], 0.0);
    }
  }
}

TEST(IpoptSearch, ActiveInequalityReachesTheKktPoint) {
  // min (x - 2)^2 + (y - 2)^2 s.t. c = x + y - 2 <= 0 on [-5, 5]^2. KKT: grad f + lambda grad c
  // = 0, c = 0, lambda >= 0 gives (1, 1) with lambda = 2.
  const std::vector<TunableParameter> p = {{"x", -5.0, 5.0}, {"y", -5.0, 5.0}};
  const auto f = [](const Values& v) { return (v[0] - 2) * (v[0] - 2) + (v[1] - 2) * (v[1] - 2); };
  const auto grad_f = [](const Values& v) { return Values{2 * (v[0] - 2), 2 * (v[1] - 2)}; };
  const auto c = [](const Values& v) { return v[0] + v[1] - 2; };
  const auto grad_c = [](const Values&) { return Values{1.0, 1.0}; };
  for (const bool exact : {true, false}) {
    IpoptOptions o = tight();
    o.constraints.push_back({"sum", c, exact ? GradientFunction(grad_c) : nullptr});
    const SearchResult r =
        minimize_ipopt(p, {-3.0, 0.5}, f, exact ? GradientFunction(grad_f) : nullptr, o);
    EXPECT_NE(r.stop_reason.find("converged"), std::string::npos) << r.stop_reason;
    EXPECT_NEAR(r.best_values[0], 1.0, 1e-6) << "exact gradients: " << exact;
    EXPECT_NEAR(r.best_values[1], 1.0, 1e-6) << "exact gradients: " << exact;
    EXPECT_LE(c(r.best_values), o.constraint_tolerance);
    // The multiplier that makes the stationarity residual vanish is the positive 2.
    const Values gf = grad_f(r.best_values);
    const double lambda = -(gf[0] + gf[1]) / 2.0;
    EXPECT_NEAR(lambda, 2.0, 1e-5);
    EXPECT_NEAR(gf[0] + lambda, 0.0, 1e-5);
    EXPECT_NEAR(gf[1] + lambda, 0.0, 1e-5);
  }
}

TEST(IpoptSearch, RespectsTheEvaluationBudget) {
  IpoptOptions o = tight();
  o.max_evaluations = 11;
  const SearchResult r = minimize_ipopt(rosenbrock_box(), {-1.2, 1.0}, rosenbrock, nullptr, o);
  EXPECT_EQ(r.stop_reason, "evaluation budget used");
  EXPECT_LE(r.evaluations, 11);
  EXPECT_EQ(static_cast<int>(r.history.size()), r.evaluations);
  EXPECT_LE(r.best_cost, rosenbrock({-1.2, 1.0}));  // never worse than the start
  ASSERT_EQ(r.best_values.size(), 2u);
}

TEST(IpoptSearch, NonFiniteCostShortensTheStep) {
  // The cost is undefined (NaN) for x > 1.5; the minimiser x = 1 of (x - 1)^2 + ... lies inside
  // the defined part, but the first steps from x = -1.9 may overshoot into it.
  const std::vector<TunableParameter> p = {{"x", -2.0, 2.0}};
  int nan_calls = 0;
  const auto f = [&](const Values& v) {
    if (v[0] > 1.5) {
      ++nan_calls;
      return std::nan("");
    }
    return (v[0] - 1) * (v[0] - 1) * (1 + v[0] * v[0]);
  };
  const SearchResult r = minimize_ipopt(p, {-1.9}, f, nullptr, tight());
  EXPECT_NEAR(r.best_values[0], 1.0, 1e-6) << r.stop_reason;
  EXPECT_TRUE(std::isfinite(r.best_cost));
  EXPECT_GT(nan_calls, 0);  // the path was taken (1 of 36 evaluations when written)
  // Not finite at the start: nothing to do.
  const SearchResult at_start = minimize_ipopt(p, {1.8}, f, nullptr, tight());
  EXPECT_EQ(at_start.stop_reason,
            "cost, gradient or constraint not finite (Invalid_Number_Detected)");
  ASSERT_EQ(at_start.best_values.size(), 1u);
  EXPECT_NEAR(at_start.best_values[0], 1.8, 1e-15);
}

TEST(IpoptSearch, RejectsBadInput) {
  const auto box = rosenbrock_box();
  const IpoptOptions o;
  EXPECT_EQ(ipopt_invalid_argument_message([&] { minimize_ipopt({}, {}, rosenbrock, nullptr, o); }),
            "parameters: nothing to tune");
  EXPECT_EQ(
      ipopt_invalid_argument_message([&] { minimize_ipopt(box, {0.0}, rosenbrock, nullptr, o); }),
      "initial: 1 values for 2 parameters");
  EXPECT_EQ(ipopt_invalid_argument_message([&] {
              minimize_ipopt(box, {0.0, 3.5}, rosenbrock, nullptr, o);
            }),
            "initial.y: 3.500000 is outside [-1.000000, 3.000000]");
  EXPECT_EQ(ipopt_invalid_argument_message([&] {
              minimize_ipopt({{"k", 0.0, 1.0, Scale::kLog}}, {0.5}, rosenbrock, nullptr, o);
            }),
            "parameters.k: a log scale needs min > 0");
  EXPECT_EQ(ipopt_invalid_argument_message([&] {
              minimize_ipopt(box, {0.0, 0.0}, nullptr, nullptr, o);
            }),
            "cost: no function given");
  IpoptOptions bad = o;
  bad.max_evaluations = 0;
  EXPECT_EQ(ipopt_invalid_argument_message([&] {
              minimize_ipopt(box, {0.0, 0.0}, rosenbrock, nullptr, bad);
            }),
            "max_evaluations: must be >= 1");
  bad = o;
  bad.tolerance = 0.0;
  EXPECT_EQ(ipopt_invalid_argument_message([&] {
              minimize_ipopt(box, {0.0, 0.0}, rosenbrock, nullptr, bad);
            }),
            "tolerance: must be > 0");
  bad = o;
  bad.constraints.push_back({"limit", nullptr, nullptr});
  EXPECT_EQ(ipopt_invalid_argument_message([&] {
              minimize_ipopt(box, {0.0, 0.0}, rosenbrock, nullptr, bad);
            }),
            "constraints.limit.value: no function given");
  // Found while searching: a gradient of the wrong length, and an exception from the cost.
  EXPECT_EQ(ipopt_invalid_argument_message([&] {
              minimize_ipopt(
                  box, {0.0, 0.0}, rosenbrock, [](const Values&) { return Values{1.0}; }, o);
            }),
            "gradient: returned 1 values for 2 parameters");
  EXPECT_THROW(minimize_ipopt(
                   box, {0.0, 0.0},
                   [](const Values&) -> double { throw std::runtime_error("simulation failed"); },
                   nullptr, o),
               std::runtime_error);
}

}  // namespace
}  // namespace afc::tuning
