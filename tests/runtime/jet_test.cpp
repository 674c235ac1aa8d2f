// The runtime compiles for ceres::Jet, and its derivatives agree with central differences.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "afc/runtime/schemes/gp_robust_fnn.hpp"

using Jet2 = ceres::Jet<double, 2>;
template class afc::runtime::GpRobustFnnController<Jet2>;

namespace afc::runtime {
namespace {

GpRobustFnnParams smooth_params() {
  GpRobustFnnParams p;
  p.order = 2;
  p.sample_time = 1e-3;
  InputPartition x{{-0.5, 0.0, 0.5}, {0.5, 0.5, 0.5}};
  InputPartition u{{-10.0, 10.0}, {20.0, 20.0}};
  p.partitions = {x, x, u};
  p.kappa = Eigen::Vector2d(1.0, 2.0);
  p.lyapunov_p = (Eigen::Matrix2d() << 15, 5, 5, 5).finished();
  p.lyapunov_q = 10.0 * Eigen::Matrix2d::Identity();
  p.initial_consequents.resize(18, 4);
  for (int i = 0; i < 18; ++i) {
    p.initial_consequents.row(i) << 0.1 * i - 0.8, 0.05 * i, -0.03 * i, 0.8 + 0.01 * i;
  }
  p.radii = Eigen::Vector4d(30, 30, 30, 15);
  p.boundary_layer = 5.0;  // smooth variable-structure term, so u is differentiable
  p.switching_gain = 2.0;
  p.nominal_point = NominalPoint::kPreviousSample;  // every block adapts and x_delta != 0
  return p;
}

// Two control steps (the second sees the adapted consequents and the previous sample), as a
// function of the first measured state.
template <typename Scalar>
Scalar second_output(const Scalar& x1, const Scalar& x2) {
  GpRobustFnnController<Scalar> c(smooth_params());
  const Scalar r[3] = {Scalar(0.05), Scalar(0.1), Scalar(-0.02)};
  const Scalar first[2] = {x1, x2};
  c.step(first, r);
  const Scalar second[2] = {Scalar(0.12), Scalar(-0.05)};
  return c.step(second, r);
}

TEST(JetDerivative, ControlStepMatchesCentralDifferences) {
  const double x1 = 0.2, x2 = -0.1;
  const Jet2 u = second_output(Jet2(x1, 0), Jet2(x2, 1));
  EXPECT_EQ(u.a, second_output(x1, x2));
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
