// The plants of seeds 001-004 against the specs' check values (../shared/specs).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include "afc/design/plants/coupled_pendulums.hpp"
#include "afc/design/plants/flexible_joint.hpp"
#include "afc/design/plants/gyroscope.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/plants/robots.hpp"

namespace afc::design {
namespace {

Eigen::Matrix2d gain_of(const CompanionPlant& p, const Eigen::Vector4d& x) {
  double g[4];
  p.input_gain(0.0, x.data(), g);
  return (Eigen::Matrix2d() << g[0], g[1], g[2], g[3]).finished();
}

Eigen::Vector2d drift_of(const CompanionPlant& p, const Eigen::Vector4d& x, double t = 0.0) {
  double f[2];
  p.drift(t, x.data(), f);
  return {f[0], f[1]};
}

// specs seed-000-004 B.9 items 1-4.
TEST(PlanarArm, Seed004CheckValues) {
  const PlanarArm arm(PlanarArmParams::seed004());
  EXPECT_LT((arm.constants() - Eigen::Vector4d(3.12, 0.75, std::sqrt(3.0) / 2, 0.5)).norm(), 1e-14);
  const Eigen::Matrix2d m0 = arm.mass_matrix(0.0);
  EXPECT_LT((m0 - (Eigen::Matrix2d() << 4.852051, 1.616025, 1.616025, 0.75).finished())
                .cwiseAbs()
                .maxCoeff(),
            5e-7);
  EXPECT_LT((gain_of(arm, {0, 0, 0, 0}) -
             (Eigen::Matrix2d() << 0.729927, -1.572774, -1.572774, 4.722191).finished())
                .cwiseAbs()
                .maxCoeff(),
            5e-7);
  const Eigen::Vector4d x0(0.5, 0, 0.25, 0);
  EXPECT_LT(
      (arm.mass_matrix(0.25) - (Eigen::Matrix2d() << 5.045610, 1.712805, 1.712805, 0.75).finished())
          .cwiseAbs()
          .maxCoeff(),
      5e-7);
  EXPECT_EQ(drift_of(arm, x0), Eigen::Vector2d(0, 0));
  const Eigen::Vector4d x(0.5, 0.3, 0.25, -0.2);
  EXPECT_LT(
      (gain_of(arm, x) - (Eigen::Matrix2d() << 0.881827, -2.013863, -2.013863, 5.932473).finished())
          .cwiseAbs()
          .maxCoeff(),
      5e-7);
  EXPECT_LT((drift_of(arm, x) - Eigen::Vector2d(-0.029911, 0.100733)).cwiseAbs().maxCoeff(), 5e-7);
  // sigma_0 = min over q2 of lambda_min(M^-1) = 1 / 5.734415 at q2 = pi/6.
  const double lambda =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(arm.mass_matrix(M_PI / 6)).eigenvalues()(1);
  EXPECT_NEAR(lambda, 5.734415, 5e-6);
}

// specs seed-001 10.1 item 5 (lce = 0.6).
TEST(PlanarArm, Seed001CheckValues) {
  const PlanarArm arm(PlanarArmParams::seed001());
  EXPECT_LT((arm.constants() - Eigen::Vector4d(3.34, 0.97, 1.0392305, 0.6)).cwiseAbs().maxCoeff(),
            5e-8);
  const Eigen::Matrix2d h = arm.mass_matrix(0.0);
  EXPECT_NEAR(h.determinant(), 1.2189, 5e-5);
  const Eigen::Matrix2d g = gain_of(arm, {0, 0, 0, 0});
  EXPECT_NEAR(g(0, 0), 0.795799, 5e-7);  // H22 / det
  EXPECT_NEAR(g(1, 1), 4.445370, 5e-7);  // H11 / det
  double lo = 1e9, hi = 0;
  for (int k = 0; k < 3600; ++k) {
    const double det = arm.mass_matrix(2 * M_PI * k / 3600).determinant();
    lo = std::min(lo, det), hi = std::max(hi, det);
  }
  EXPECT_NEAR(lo, 0.8589, 5e-4);
  EXPECT_NEAR(hi, 2.2989, 5e-4);
}

// specs seed-002 9.1 item 6.
TEST(UniformRodArm, Seed002CheckValues) {
  const UniformRodArm arm({});
  EXPECT_LT(
      (arm.mass_matrix(0.0) - (Eigen::Matrix2d() << 1.105, 0.28, 0.28, 0.08).finished()).norm(),
      1e-14);
  EXPECT_NEAR(arm.mass_matrix(0.0).determinant(), 0.01, 1e-15);
  EXPECT_LT(
      (gain_of(arm, {0, 0, 0, 0}) - (Eigen::Matrix2d() << 8, -28, -28, 110.5).finished()).norm(),
      1e-11);
  EXPECT_NEAR(arm.mass_matrix(0.1 * M_PI).determinant(), 0.0138197, 5e-8);
  EXPECT_LT((gain_of(arm, {0, 0, 0.1 * M_PI, 0}) -
             (Eigen::Matrix2d() << 5.78885, -19.5527, -19.5527, 78.5419).finished())
                .cwiseAbs()
                .maxCoeff(),
            5e-4);
  EXPECT_NEAR(arm.mass_matrix(M_PI / 2).determinant(), 0.05, 1e-15);
  for (double th2 : {0.0, 0.7, 2.0})
    EXPECT_NEAR(arm.mass_matrix(th2).determinant(), 0.05 - 0.04 * std::pow(std::cos(th2), 2),
                1e-15);
  EXPECT_LT((arm.gravity_torque(0, 0) - Eigen::Vector2d(9.31, 1.96)).norm(), 1e-13);
  EXPECT_LT(
      (arm.gravity_torque(0.2, 0.3) - Eigen::Vector2d(8.92355, 1.72006)).cwiseAbs().maxCoeff(),
      5e-6);
  // At rest the drift is gravity alone: F = -M^-1 Gr.
  const Eigen::Vector4d x(0.2, 0, 0.3, 0);
  EXPECT_LT(
      (drift_of(arm, x) + arm.mass_matrix(0.3).inverse() * arm.gravity_torque(0.2, 0.3)).norm(),
      1e-12);
}

// specs seed-002 9.1 item 4: the same cart-pole as seed 000, written the other way.
TEST(InvertedPendulum, Seed002CheckValues) {
  const InvertedPendulum p({1.0, 0.1, 0.5, 9.8});
  const double points[][4] = {{0, 0, 0, 1.463415},          {0.1, 0, 1.573785, 1.455043},
                              {0.2, 0, 3.125104, 1.430114}, {0.2, 1.0, 3.110899, 1.430114},
                              {0.3, 0, 4.632410, 1.389176}, {-0.2, 0.5, -3.121553, 1.430114}};
  for (const auto& row : points) {
    EXPECT_NEAR(p.f(row), row[2], 5e-7) << row[0] << "," << row[1];
    EXPECT_NEAR(p.g(row), row[3], 5e-7) << row[0] << "," << row[1];
  }
}

// specs seed-002 9.1 item 5.
TEST(FixedSpringPendulums, Seed002CheckValues) {
  const FixedSpringPendulums p({});
  EXPECT_NEAR(p.self_gain(), 58.76, 1e-12);
  EXPECT_NEAR(p.coupling(), 0.04, 1e-14);
  EXPECT_NEAR(p.input_scale(), 6.0, 1e-14);
  EXPECT_LT((gain_of(p, {0, 0, 0, 0}) - 6.0 * Eigen::Matrix2d::Identity()).norm(), 1e-14);
  // Linearised open loop: x'' = [[a11, kappa], [kappa, a11]] x, poles +-sqrt(a11 +- kappa).
  EXPECT_NEAR(std::sqrt(p.self_gain() - p.coupling()), 7.663, 5e-4);
  EXPECT_NEAR(std::sqrt(p.self_gain() + p.coupling()), 7.668, 5e-4);
  const Eigen::Vector2d f = drift_of(p, {0.1, 2.0, -0.05, 0.0});
  EXPECT_NEAR(f[0], 58.76 * 0.1 - 0.2 * std::sin(0.1) * 4.0 + 0.04 * -0.05, 1e-13);
  EXPECT_NEAR(f[1], 58.76 * -0.05 + 0.04 * 0.1, 1e-13);
}

// specs seed-001 8.3 (A18 defaults).
TEST(MovingSpringPendulums, Seed001Constants) {
  const MovingSpringPendulums p({});
  EXPECT_LT((gain_of(p, {0, 0, 0, 0}) - 0.2 * Eigen::Matrix2d::Identity()).norm(), 1e-15);
  // At t = 0: a = 0, carts at 0 and L = 2, spring factor k (0 - 0.5)/(0.5 * 10) = -0.1.
  const Eigen::Vector2d f = drift_of(p, {0.1, 0.0, 0.0, 0.0}, 0.0);
  EXPECT_NEAR(f[0], 19.6 * 0.1 + -0.1 * (0.0 - 0.0 + 2.0), 1e-13);
  EXPECT_NEAR(f[1], -0.1 * (0.0 - 2.0), 1e-13);
}

// specs seed-001 10.1 item 4: eq. (48) follows exactly from (47) and the map (49).
TEST(FlexibleJoint, CompanionFormIsTheSameRobot) {
  const FlexibleJointParams params;  // unit parameters, J = 1
  const FlexibleJointRobot physical(params);
  const FlexibleJointCompanion companion(params);
  const double z_check[4] = {0.3, -0.4, 0.7, 1.1};
  EXPECT_NEAR(companion.f(z_check),
              -(2 + 9.8 * std::cos(0.3)) * 0.7 + 9.8 * (0.16 - 1) * std::sin(0.3), 1e-13);
  EXPECT_EQ(companion.g(z_check), 1.0);
  const double states[][4] = {{0.3, -0.4, 0.1, 0.6}, {-1.2, 0.8, 0.4, -2.0}, {2.5, 0.0, 2.0, 0.3}};
  for (const auto& x : states) {
    const double u = 0.7;
    PlantInput in;
    in.u = &u;
    double dx[4], z[4], x_back[4];
    physical.derivative(x, in, dx);
    physical.to_companion(x, z);
    physical.from_companion(z, x_back);
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(x_back[i], x[i], 1e-13);
    // d/dt z along the physical motion, by a central difference in time of z(x + dx dt).
    const double h = 1e-6;
    double xp[4], xm[4], zp[4], zm[4];
    for (int i = 0; i < 4; ++i)
      xp[i] = x[i] + h * dx[i], xm[i] = x[i] - h * dx[i];
    physical.to_companion(xp, zp);
    physical.to_companion(xm, zm);
    double dz[4];
    companion.derivative(z, in, dz);
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR((zp[i] - zm[i]) / (2 * h), dz[i], 1e-6) << i;
  }
}

// specs seed-003 8.1: the gyroscope's kinematics and delayed torque (E1 = E2 = J = 1, I = 2).
TEST(Gyroscope, Seed003KinematicsTable) {
  const GyroscopeParams p;
  const double table[][4] = {{0.0, 0.5, 0.0, 0.0},
                             {0.5, 0.532600, 0.032600, -0.135995},
                             {1.0, 0.649223, 0.149223, -0.354672},
                             {2.0, 1.712759, 1.212759, -2.667465}};
  for (const auto& row : table) {
    EXPECT_NEAR(precession_rate(p, row[0]), row[1], 5e-7) << row[0];
    EXPECT_NEAR(spin_rate(p, row[0]), row[2], 5e-7) << row[0];
    EXPECT_NEAR(delayed_disturbance(p, row[0]), row[3], 5e-7) << row[0];
    EXPECT_NEAR(delayed_disturbance(p, row[0]),
                -std::sin(row[0]) / std::pow(1 + std::cos(row[0]), 2), 1e-14);
  }
  // The surrogate reads theta(t - h) and integrates psi' = theta.
  const GyroscopeSurrogate surrogate(p);
  ASSERT_EQ(surrogate.delays(), std::vector<double>{0.02});
  const double x[3] = {0.3, -0.1, 0.9}, delayed_state[3] = {1.0, 0.0, 0.0};
  const double* delayed[1] = {delayed_state};
  const double tau = 0.4, w = 0.2;
  PlantInput in;
  in.u = &tau;
  in.d = &w;
  in.delayed = delayed;
  double dx[3];
  surrogate.derivative(x, in, dx);
  EXPECT_EQ(dx[0], -0.1);
  EXPECT_NEAR(dx[1], 0.4 - 0.354672 + 0.2, 5e-7);
  EXPECT_EQ(dx[2], 0.3);
}

}  // namespace
}  // namespace afc::design
