// Membership shapes, robust modifications, input conditioning: closed forms and invariants.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "afc/runtime/adaptation/modifications.hpp"
#include "afc/runtime/conditioning/bounds.hpp"
#include "afc/runtime/conditioning/regularised_inverse.hpp"
#include "afc/runtime/membership/shapes.hpp"

namespace afc::runtime {
namespace {

TEST(MembershipShapes, ClosedFormValues) {
  EXPECT_EQ(triangular_membership(0.5, 0.0, 1.0, 3.0), 0.5);
  EXPECT_EQ(triangular_membership(2.0, 0.0, 1.0, 3.0), 0.5);
  EXPECT_EQ(triangular_membership(1.0, 0.0, 1.0, 3.0), 1.0);
  EXPECT_EQ(triangular_membership(-1.0, 0.0, 1.0, 3.0), 0.0);
  EXPECT_EQ(triangular_membership(0.0, 0.0, 0.0, 2.0), 1.0);  // left shoulder
  EXPECT_EQ(trapezoidal_membership(0.5, 0.0, 1.0, 2.0, 4.0), 0.5);
  EXPECT_EQ(trapezoidal_membership(1.5, 0.0, 1.0, 2.0, 4.0), 1.0);
  EXPECT_EQ(trapezoidal_membership(3.0, 0.0, 1.0, 2.0, 4.0), 0.5);
  EXPECT_EQ(trapezoidal_membership(5.0, 0.0, 1.0, 2.0, 4.0), 0.0);
  EXPECT_DOUBLE_EQ(bell_membership(3.0, 2.0, 1.5, 1.0), 0.5);  // |z - c| = a gives 1/2 for any b
  EXPECT_DOUBLE_EQ(bell_membership(5.0, 2.0, 1.0, 1.0), 1.0 / 5.0);
  EXPECT_DOUBLE_EQ(sigmoid_membership(1.0, 3.0, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(sigmoid_membership(2.0, 1.0, 1.0), 1.0 / (1.0 + std::exp(-1.0)));
  EXPECT_DOUBLE_EQ(gaussian_membership(1.0, 0.0, 1.0, false), std::exp(-1.0));
  EXPECT_DOUBLE_EQ(gaussian_membership(1.0, 0.0, 1.0, true), std::exp(-0.5));
}

TEST(MembershipShapes, IntervalGaussianIsOrdered) {
  for (double z = -3.0; z <= 3.0; z += 0.25) {
    const auto m = interval_gaussian_uncertain_width(z, 0.5, 0.4, 0.8, true);
    EXPECT_GT(m.lower, 0.0);
    EXPECT_LE(m.lower, m.upper);
    EXPECT_LE(m.upper, 1.0);
  }
  const auto at_centre = interval_gaussian_uncertain_width(0.5, 0.5, 0.4, 0.8, true);
  EXPECT_EQ(at_centre.lower, 1.0);
  EXPECT_EQ(at_centre.upper, 1.0);
}

TEST(Modifications, LeakageLaws) {
  const Eigen::Vector2d theta(2.0, -1.0);
  Eigen::Vector2d g(0.5, 0.5);
  apply_sigma_modification(theta, g, 2.0, 0.1);
  EXPECT_TRUE(g.isApprox(Eigen::Vector2d(0.5 - 0.4, 0.5 + 0.2)));
  g << 0.5, 0.5;
  apply_e_modification(theta, g, 2.0, 0.1, 3.0);
  EXPECT_TRUE(g.isApprox(Eigen::Vector2d(0.5 - 1.2, 0.5 + 0.6)));
}

TEST(Modifications, SwitchingSigmaIsContinuousAndZeroInside) {
  const double m = 1.0, sigma_bar = 0.3;
  auto sigma_at = [&](double norm) {
    Eigen::Vector2d theta(norm, 0.0), g(0.0, 0.0);
    return apply_switching_sigma(theta, g, 1.0, m, sigma_bar, 1.0);
  };
  EXPECT_EQ(sigma_at(0.9), 0.0);
  EXPECT_EQ(sigma_at(1.0), 0.0);
  EXPECT_NEAR(sigma_at(1.5), 0.15, 1e-15);
  EXPECT_NEAR(sigma_at(2.0), sigma_bar, 1e-15);
  EXPECT_EQ(sigma_at(3.0), sigma_bar);
}

TEST(Modifications, ProjectionsNeverPushOutward) {
  std::mt19937 rng(2);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Vector3d theta(normal(rng), normal(rng), normal(rng)),
        g(normal(rng), normal(rng), normal(rng));
    theta *= 2.0 / theta.norm();  // on the sphere of radius 2
    Eigen::Vector3d projected = g;
    const bool acted = apply_ball_projection(theta, projected, 2.0 * (1.0 - 1e-12));
    EXPECT_EQ(acted, theta.dot(g) > 0.0);
    EXPECT_LE(theta.dot(projected), 1e-14);
  }
  Eigen::Vector3d theta(1.0, -1.0, 0.3), g(0.5, -0.5, 0.5);
  EXPECT_EQ(apply_box_projection(theta, g, -1.0, 1.0), 2);
  EXPECT_EQ(g, Eigen::Vector3d(0.0, 0.0, 0.5));
  Eigen::Vector3d out(3.0, -4.0, 0.2);
  clamp_to_box(out, -1.0, 1.0);
  EXPECT_EQ(out, Eigen::Vector3d(1.0, -1.0, 0.2));
}

TEST(Conditioning, BoundsAndRateLimit) {
  EXPECT_EQ(saturate(5.0, 2.0), 2.0);
  EXPECT_EQ(saturate(-5.0, 2.0), -2.0);
  EXPECT_EQ(saturate(1.0, 2.0), 1.0);
  EXPECT_NEAR(smooth_bound(1e-8, 150.0), 1e-8, 1e-20);  // slope 1 at the origin
  EXPECT_LT(std::abs(smooth_bound(1e6, 150.0)), 150.0 + 1e-12);
  EXPECT_NEAR(smooth_bound(150.0, 150.0), 150.0 * std::tanh(1.0), 1e-12);
  EXPECT_NEAR(tanh_term(0.1, 2.0, 0.1), 2.0 * std::tanh(1.0), 1e-15);
  RateLimiter<double> limit(10.0, 0.01);  // at most 0.1 per call
  EXPECT_DOUBLE_EQ(limit(1.0), 0.1);
  EXPECT_DOUBLE_EQ(limit(1.0), 0.2);
  EXPECT_DOUBLE_EQ(limit(0.15), 0.15);
  EXPECT_DOUBLE_EQ(limit(-1.0), 0.05);
}

TEST(Conditioning, RegularisedRightInverseMatchesItsDefinition) {
  std::mt19937 rng(4);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd g(2, 3);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j)
      g(i, j) = normal(rng);
  const Eigen::Vector2d v(0.7, -1.3);
  RegularisedRightInverse<double> inverse(2, 1e-3);
  Eigen::VectorXd u(3);
  ASSERT_TRUE(inverse.apply(g, v, u));
  const Eigen::MatrixXd gram = 1e-3 * Eigen::MatrixXd::Identity(2, 2) + g * g.transpose();
  const Eigen::VectorXd expected = g.transpose() * gram.ldlt().solve(v);
  EXPECT_LT((u - expected).norm(), 1e-13);
  // G u = v - eps (eps I + G G^T)^{-1} v: a right inverse up to the regularisation.
  EXPECT_LT((g * u - (v - 1e-3 * gram.ldlt().solve(v))).norm(), 1e-13);

  // A singular G: the result stays bounded, ||u|| <= ||v|| / (2 sqrt(eps)).
  Eigen::MatrixXd singular(2, 2);
  singular << 1.0, 2.0, 2.0, 4.0;
  RegularisedRightInverse<double> guarded(2, 1e-4);
  Eigen::VectorXd w(2);
  ASSERT_TRUE(guarded.apply(singular, v, w));
  EXPECT_LE(w.norm(), v.norm() / (2.0 * std::sqrt(1e-4)) + 1e-9);
}

}  // namespace
}  // namespace afc::runtime
