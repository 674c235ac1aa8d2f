#include "afc/tuning/least_squares_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace afc::tuning {
namespace {

using Values = std::vector<double>;

// Noise-free samples of y = a exp(-b t) + c on t = 0, 0.1, ..., 4.
struct ExponentialData {
  double a = 2.0, b = 0.7, c = 0.5;
  Values t, y;
  ExponentialData() {
    for (int k = 0; k <= 40; ++k) {
      t.push_back(0.1 * k);
      y.push_back(a * std::exp(-b * t.back()) + c);
    }
  }
  // r_k = model(t_k) - y_k for values (a, b, c).
  Values residuals(const Values& v) const {
    Values r(t.size());
    for (std::size_t k = 0; k < t.size(); ++k)
      r[k] = v[0] * std::exp(-v[1] * t[k]) + v[2] - y[k];
    return r;
  }
};

std::vector<TunableParameter> exponential_box(double c_lower = -1.0) {
  return {{"a", 0.0, 5.0}, {"b", 0.01, 10.0, Scale::kLog}, {"c", c_lower, 2.0}};
}

template <typename F>
std::string least_squares_invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(LeastSquaresSearch, RecoversAnExponentialFromNoiseFreeSamples) {
  const ExponentialData data;
  const auto residuals = [&](const Values& v) { return data.residuals(v); };
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const SearchResult r = minimize_least_squares(exponential_box(), {1.0, 2.0, 0.0}, residuals, {});
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");  // no progress table
  EXPECT_EQ(err, "");  // and no glog line
  EXPECT_EQ(r.stop_reason.rfind("CONVERGENCE: ", 0), 0u) << r.stop_reason;
  ASSERT_EQ(r.best_values.size(), 3u);
  EXPECT_NEAR(r.best_values[0], data.a, 1e-8);
  EXPECT_NEAR(r.best_values[1], data.b, 1e-8);
  EXPECT_NEAR(r.best_values[2], data.c, 1e-8);
  EXPECT_LT(r.best_cost, 1e-20);
  // best_cost is 1/2 ||r||^2 of the reported values.
  const Values final_r = data.residuals(r.best_values);
  double half_norm2 = 0.0;
  for (double v : final_r)
    half_norm2 += 0.5 * v * v;
  EXPECT_NEAR(r.best_cost, half_norm2, 1e-24);
  EXPECT_EQ(static_cast<int>(r.history.size()), r.evaluations);
  EXPECT_NEAR(
      r.history.front().cost,
      0.5 *
          [&] {
            double s = 0.0;
            for (double v : data.residuals({1.0, 2.0, 0.0}))
              s += v * v;
            return s;
          }(),
      1e-12);
}

TEST(LeastSquaresSearch, BoundActiveAtTheSolution) {
  // c >= 0.6 excludes the true c = 0.5: the solution has c on its bound, the cost stationary in
  // a and b (dcost/da = sum r_k e^{-b t_k}, dcost/db = -sum r_k a t_k e^{-b t_k}) and increasing
  // into the box in c (dcost/dc = sum r_k > 0). Reference: the two-parameter fit with c = 0.6 by
  // SciPy (least_squares, method "lm", exact Jacobian, all tolerances 1e-15):
  // a = 1.94370610454889, b = 0.806883091178054, cost 0.0158031327608741.
  const ExponentialData data;
  const auto residuals = [&](const Values& v) { return data.residuals(v); };
  const SearchResult r =
      minimize_least_squares(exponential_box(0.6), {1.0, 2.0, 1.0}, residuals, {});
  EXPECT_EQ(r.stop_reason.rfind("CONVERGENCE: ", 0), 0u) << r.stop_reason;
  EXPECT_NE(r.stop_reason.find("held on a bound: c"), std::string::npos) << r.stop_reason;
  const double a = r.best_values[0], b = r.best_values[1], c = r.best_values[2];
  EXPECT_EQ(c, 0.6);  // exactly: the bound is reached as given
  EXPECT_NEAR(a, 1.94370610454889, 1e-7);
  EXPECT_NEAR(b, 0.806883091178054, 1e-7);
  EXPECT_NEAR(r.best_cost, 0.0158031327608741, 1e-12);
  const Values res = data.residuals(r.best_values);
  double da = 0.0, db = 0.0, dc = 0.0;
  for (std::size_t k = 0; k < res.size(); ++k) {
    const double e = std::exp(-b * data.t[k]);
    da += res[k] * e;
    db -= res[k] * a * data.t[k] * e;
    dc += res[k];
  }
  EXPECT_LT(std::abs(da), 1e-6);
  EXPECT_LT(std::abs(db), 1e-6);
  EXPECT_GT(dc, 0.1);
}

TEST(LeastSquaresSearch, WithABoundActiveNoPointIsEvaluatedTwiceAndTheBudgetHolds) {
  // The active-set loop starts each solve with the Jacobian of the point the last one ended at
  // and checks the gradient's signs there: those columns are kept, not probed again, and the
  // columns of a coordinate held so far are probed only within the budget.
  const ExponentialData data;
  const auto residuals = [&](const Values& v) { return data.residuals(v); };
  const SearchResult r =
      minimize_least_squares(exponential_box(0.6), {1.0, 2.0, 1.0}, residuals, {});
  ASSERT_NE(r.stop_reason.find("held on a bound: c"), std::string::npos) << r.stop_reason;
  std::set<Values> seen;
  for (const SearchRecord& record : r.history)
    EXPECT_TRUE(seen.insert(record.values).second) << "evaluation " << record.evaluation;
  for (int budget = 7; budget <= r.evaluations + 2; ++budget) {
    LeastSquaresOptions o;
    o.max_evaluations = budget;
    const SearchResult cut =
        minimize_least_squares(exponential_box(0.6), {1.0, 2.0, 1.0}, residuals, o);
    EXPECT_LE(cut.evaluations, budget);
    EXPECT_LE(cut.best_cost, cut.history.front().cost) << "budget " << budget;
  }
}

TEST(LeastSquaresSearch, NonFiniteResidualsAreRejectedSteps) {
  // r(x) = x^2 - 9 on [0, 10] from x = 0.5: the Gauss-Newton step goes to 9.25, where the
  // residual is NaN (undefined above 4). The step must be rejected and the search reach x = 3.
  int nan_trials = 0;
  const auto residuals = [&](const Values& v) {
    if (v[0] > 4.0) {
      ++nan_trials;
      return Values{std::nan("")};
    }
    return Values{v[0] * v[0] - 9.0};
  };
  const SearchResult r = minimize_least_squares({{"x", 0.0, 10.0}}, {0.5}, residuals, {});
  EXPECT_GT(nan_trials, 0);
  EXPECT_EQ(r.stop_reason.rfind("CONVERGENCE: ", 0), 0u) << r.stop_reason;
  EXPECT_NEAR(r.best_values[0], 3.0, 1e-8);
  bool recorded_nan = false;
  for (const SearchRecord& record : r.history)
    recorded_nan = recorded_nan || std::isnan(record.cost);
  EXPECT_TRUE(recorded_nan);
  EXPECT_TRUE(std::isfinite(r.history.back().best_cost));
}

TEST(LeastSquaresSearch, RespectsTheEvaluationBudget) {
  const ExponentialData data;
  LeastSquaresOptions o;
  o.max_evaluations = 12;  // the start, one Jacobian (6) and less than one more step
  const SearchResult r = minimize_least_squares(
      exponential_box(), {1.0, 2.0, 0.0}, [&](const Values& v) { return data.residuals(v); }, o);
  EXPECT_EQ(r.stop_reason, "evaluation budget used");
  EXPECT_LE(r.evaluations, 12);
  EXPECT_EQ(static_cast<int>(r.history.size()), r.evaluations);
  EXPECT_LE(r.best_cost, r.history.front().cost);
}

TEST(LeastSquaresSearch, RejectsBadInput) {
  const ExponentialData data;
  const auto residuals = [&](const Values& v) { return data.residuals(v); };
  const auto box = exponential_box();
  const LeastSquaresOptions o;
  EXPECT_EQ(
      least_squares_invalid_argument_message([&] { minimize_least_squares({}, {}, residuals, o); }),
      "parameters: nothing to tune");
  EXPECT_EQ(least_squares_invalid_argument_message(
                [&] { minimize_least_squares(box, {1.0}, residuals, o); }),
            "initial: 1 values for 3 parameters");
  EXPECT_EQ(least_squares_invalid_argument_message([&] {
              minimize_least_squares(box, {1.0, 20.0, 0.0}, residuals, o);
            }),
            "initial.b: 20.000000 is outside [0.010000, 10.000000]");
  EXPECT_EQ(least_squares_invalid_argument_message([&] {
              minimize_least_squares(box, {1.0, 1.0, 0.0}, nullptr, o);
            }),
            "residuals: no function given");
  LeastSquaresOptions small = o;
  small.max_evaluations = 6;
  EXPECT_EQ(least_squares_invalid_argument_message([&] {
              minimize_least_squares(box, {1.0, 1.0, 0.0}, residuals, small);
            }),
            "max_evaluations: must be >= 1 + 2 n = 7 (the start and one Jacobian)");
  EXPECT_EQ(least_squares_invalid_argument_message([&] {
              minimize_least_squares(
                  box, {1.0, 1.0, 0.0}, [](const Values&) { return Values{std::nan("")}; }, o);
            }),
            "initial: the residuals are not finite at the initial values");
  EXPECT_EQ(least_squares_invalid_argument_message([&] {
              minimize_least_squares(
                  box, {1.0, 1.0, 0.0}, [](const Values&) { return Values{}; }, o);
            }),
            "residuals: the function returned no residuals");
  // Found while searching: a residual vector that changes length.
  EXPECT_EQ(least_squares_invalid_argument_message([&] {
              minimize_least_squares(
                  box, {1.0, 1.0, 0.0},
                  [](const Values& v) {
                    return v[0] == 1.0 ? Values{1.0, 2.0} : Values{1.0};
                  },
                  o);
            }),
            "residuals: returned 1 values, the first call 2");
}

}  // namespace
}  // namespace afc::tuning
