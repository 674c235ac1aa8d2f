// The runtime compiles for ceres::Jet, and its derivatives agree with central differences.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "afc/runtime/schemes/gp_robust_fnn.hpp"
#include "afc/examples/paper_parameters.hpp"

using Jet2 = ceres::Jet<double, 2>;
template class afc::runtime::GpRobustFnnController<Jet2>;

namespace afc::runtime {
namespace {

// Two control steps (the second sees the adapted consequents and the previous sample), as a
// function of the first measured state.
template <typename Scalar>
Scalar second_output(const Scalar& x1, const Scalar& x2) {
  GpRobustFnnController<Scalar> c(examples::seed000_smooth_params());
  const Scalar r[3] = {Scalar(0.05), Scalar(0.1), Scalar(-0.02)};
  const Scalar first[2] = {x1, x2};
  c.step(first, r);
  const Scalar second[2] = {Scalar(0.12), Scalar(-0.05)};
  return c.step(second, r);
}

TEST(JetDerivative, ControlStepMatchesCentralDifferences) {
  const double x1 = 0.2, x2 = -0.1;
  const Jet2 u = second_output(Jet2(x1, 0), Jet2(x2, 1));
  EXPECT_NEAR(u.a, second_output(x1, x2), 1e-13 * std::abs(u.a));  // Jet's exp may round apart
  const double h = 1e-6;
  const double d1 = (second_output(x1 + h, x2) - second_output(x1 - h, x2)) / (2 * h);
  const double d2 = (second_output(x1, x2 + h) - second_output(x1, x2 - h)) / (2 * h);
  ASSERT_GT(std::abs(d1), 1e-3);
  ASSERT_GT(std::abs(d2), 1e-3);
  EXPECT_NEAR(u.v[0], d1, 1e-6 * std::abs(d1));
  EXPECT_NEAR(u.v[1], d2, 1e-6 * std::abs(d2));
}

}  // namespace
}  // namespace afc::runtime

#include "afc/runtime/schemes/hybrid_petri_fnn.hpp"
#include "afc/runtime/schemes/observer_it2_fnn.hpp"

template class afc::runtime::ObserverIt2FnnController<Jet2>;
template class afc::runtime::HybridPetriFnnController<Jet2>;

namespace afc::runtime {
namespace {

// Three steps of a MIMO scheme: the first sees x[0] = a, the next two also x[index_b] = b.
// Returns u_0 of the last step.
template <typename Scalar, typename Controller, typename Params>
Scalar third_output(const Params& params, const Scalar& a, const Scalar& b, std::size_t index_b,
                    const std::vector<double>& x0, const std::vector<double>& r) {
  Controller c(params);
  std::vector<Scalar> x(x0.begin(), x0.end()), rs(r.begin(), r.end());
  Scalar u[2];
  x[0] = a;
  c.step(x.data(), rs.data(), u);
  x[index_b] = b;
  c.step(x.data(), rs.data(), u);
  c.step(x.data(), rs.data(), u);
  return u[0];
}

template <typename Make>
void expect_jet_matches_differences(Make f, double a, double b) {
  const Jet2 u = f(Jet2(a, 0), Jet2(b, 1));
  const double h = 1e-6;
  const double d1 = (f(a + h, b) - f(a - h, b)) / (2 * h);
  const double d2 = (f(a, b + h) - f(a, b - h)) / (2 * h);
  // Jet's tanh and exp may round differently from libm's in the last bit.
  EXPECT_NEAR(u.a, f(a, b), 1e-13 * std::abs(u.a));
  ASSERT_GT(std::abs(d1), 1e-3);
  EXPECT_NEAR(u.v[0], d1, 1e-6 * std::abs(d1) + 1e-9);
  EXPECT_NEAR(u.v[1], d2, 1e-6 * std::abs(d2) + 1e-9);
}

TEST(JetDerivative, Seed001StepMatchesCentralDifferences) {
  auto p = examples::seed001_example2_params();
  p.smoothing = 0.05;  // tanh instead of sgn: u is differentiable in x
  p.compensator = CompensatorForm::kExact;
  const std::vector<double> x0 = {0.1, 0.2, -0.1, 0.3}, r = {0, 1, 0, 0, 1, 0};
  auto f = [&](auto a, auto b) {
    using S = decltype(a);
    if constexpr (std::is_same_v<S, double>) {
      return third_output<double, ObserverIt2FnnController<double>>(p, a, b, 2, x0, r);
    } else {
      return third_output<Jet2, ObserverIt2FnnController<Jet2>>(p, a, b, 2, x0, r);
    }
  };
  expect_jet_matches_differences(f, 0.1, -0.1);
}

TEST(JetDerivative, Seed002StepMatchesCentralDifferences) {
  auto p = examples::seed002_case1_params(0.3);
  p.varpi = Eigen::VectorXd::Constant(1, 0.5);  // stay inside the boundary layer (linear)
  const std::vector<double> x0 = {0.15, 0.0}, r = {0.1, 0.05, -0.1};
  auto f = [&](auto a, auto b) {
    using S = decltype(a);
    if constexpr (std::is_same_v<S, double>) {
      return third_output<double, HybridPetriFnnController<double>>(p, a, b, 0, x0, r);
    } else {
      return third_output<Jet2, HybridPetriFnnController<Jet2>>(p, a, b, 0, x0, r);
    }
  };
  // The only measured state is the output: a is its first sample, b the next two.
  expect_jet_matches_differences(f, 0.15, 0.12);
}

}  // namespace
}  // namespace afc::runtime
