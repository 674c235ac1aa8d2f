#include "afc/runtime/adaptation/generalized_projection.hpp"

#include <gtest/gtest.h>

#include <random>

namespace afc::runtime {
namespace {

TEST(GeneralizedProjection, InactiveInsideTheBallOrWhenPointingInward) {
  Eigen::Vector3d theta(0.5, 0.2, -0.1);  // ||theta|| < m = 1
  Eigen::Vector3d g(3.0, 1.0, 2.0);
  const Eigen::Vector3d original = g;
  EXPECT_EQ(apply_generalized_projection(theta, g, ProjectionBand{1.0, 1.5}, 10.0), 0.0);
  EXPECT_EQ(g, original);

  theta << 1.2, 0.0, 0.0;  // in the band, update points inward
  g << -1.0, 0.5, 0.0;
  const Eigen::Vector3d inward = g;
  EXPECT_EQ(apply_generalized_projection(theta, g, ProjectionBand{1.0, 1.5}, 10.0), 0.0);
  EXPECT_EQ(g, inward);
}

TEST(GeneralizedProjection, ZetaOneIsExactGradientProjectionOnTheSphere) {
  // Eq. (21): on ||theta|| = m with an outward update, theta' = (I - n n^T) g, so theta^T theta' =
  // 0.
  Eigen::Vector3d theta(0.6, 0.0, 0.8);  // ||theta|| = 1 = m
  Eigen::Vector3d g(1.0, 2.0, 3.0);
  const Eigen::Vector3d unit = theta.normalized();
  const Eigen::Vector3d projected = g - unit * unit.dot(g);
  const double sigma = apply_generalized_projection(theta, g, ProjectionBand{1.0, 1.0}, 10.0);
  EXPECT_GT(sigma, 0.0);
  EXPECT_NEAR((g - projected).norm(), 0.0, 1e-15);
  EXPECT_NEAR(theta.dot(g), 0.0, 1e-15);
}

TEST(GeneralizedProjection, RadialGrowthVanishesAtTheOuterRadius) {
  // On the active branch d/dt ||theta||^2/2 = theta^T g (1 - c), c = ||theta||/m - (zeta - 1).
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  for (double zeta : {1.0, 1.3, 2.0}) {
    for (double radius_fraction : {1.0, 1.2, 1.5, 2.0}) {
      if (radius_fraction > zeta)
        continue;
      Eigen::VectorXd theta(5), g(5);
      for (int i = 0; i < 5; ++i)
        theta[i] = normal(rng), g[i] = normal(rng);
      theta *= 2.0 * radius_fraction / theta.norm();  // m = 2
      if (theta.dot(g) < 0)
        g = -g;
      const double outward = theta.dot(g);
      const double c = radius_fraction - (zeta - 1.0);
      const double sigma = apply_generalized_projection(theta, g, ProjectionBand{2.0, zeta}, 4.0);
      EXPECT_GE(sigma, 0.0);
      EXPECT_NEAR(theta.dot(g), outward * (1.0 - c), 1e-12);
      EXPECT_NEAR(sigma, outward / (4.0 * theta.squaredNorm()) * c, 1e-15);
      if (radius_fraction == zeta) {
        EXPECT_NEAR(theta.dot(g), 0.0, 1e-12);
      }
    }
  }
}

TEST(GeneralizedProjection, ClipKeepsNormAtMostTheOuterRadiusExactly) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 1000; ++trial) {
    Eigen::VectorXd theta(125);
    for (int i = 0; i < theta.size(); ++i)
      theta[i] = normal(rng);
    theta *= 30.0 * (1.0 + 1e-3 * std::abs(normal(rng))) / theta.norm();
    clip_to_ball(theta, 30.0);
    ASSERT_LE(theta.norm(), 30.0);
    ASSERT_GT(theta.norm(), 30.0 * (1.0 - 1e-14));
  }
}

}  // namespace
}  // namespace afc::runtime
