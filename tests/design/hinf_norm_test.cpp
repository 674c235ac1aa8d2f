#include "afc/design/hinf_norm.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "../random_matrices.hpp"

namespace afc::design {
namespace {

TEST(HInfinityNorm, FirstOrderLagPeaksAtDc) {
  const HInfinityNormResult r =
      hinf_norm(Eigen::MatrixXd::Constant(1, 1, -2.0), Eigen::MatrixXd::Ones(1, 1),
                Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1));
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_NEAR(r.norm, 0.5, 1e-12);
  EXPECT_EQ(r.peak_frequency, 0.0);
}

TEST(HInfinityNorm, LightlyDampedSecondOrderClosedForm) {
  // w_n^2 / (s^2 + 2 z w_n s + w_n^2): peak 1 / (2 z sqrt(1 - z^2)) at w_n sqrt(1 - 2 z^2).
  for (double zeta : {0.01, 0.1, 0.5}) {
    const double wn = 3.0;
    Eigen::Matrix2d a;
    a << 0, 1, -wn * wn, -2 * zeta * wn;
    const Eigen::Vector2d b(0, wn * wn);
    const Eigen::RowVector2d c(1, 0);
    const HInfinityNormResult r = hinf_norm(a, b, c, Eigen::MatrixXd::Zero(1, 1));
    ASSERT_TRUE(r.ok) << r.reason;
    const double expected = 1.0 / (2 * zeta * std::sqrt(1 - zeta * zeta));
    EXPECT_NEAR(r.norm / expected, 1.0, 1e-9) << zeta;
    EXPECT_NEAR(r.peak_frequency, wn * std::sqrt(1 - 2 * zeta * zeta), 1e-3 * wn) << zeta;
    EXPECT_LE(r.norm, r.upper_bound);
  }
}

TEST(HInfinityNorm, RandomMimoSystemsAgreeWithADenseSweep) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 5; ++trial) {
    const int n = 6, m = 2, p = 3;
    const Eigen::MatrixXd a = test::random_hurwitz(n, rng, 0.3), b = test::random_matrix(n, m, rng),
                          c = test::random_matrix(p, n, rng),
                          d = test::random_matrix(p, m, rng, 0.1);
    const HInfinityNormResult r = hinf_norm(a, b, c, d);
    ASSERT_TRUE(r.ok) << r.reason;
    double sweep = 0.0;
    for (int k = 0; k <= 20000; ++k)
      sweep =
          std::max(sweep, frequency_response_gain(a, b, c, d, 1e-3 * std::pow(1e7, k / 20000.0)));
    EXPECT_GE(r.norm * (1 + 1e-9), sweep);  // nothing on the grid beats it
    EXPECT_LE(r.norm, sweep * 1.01);        // and the grid gets close to it
    EXPECT_NEAR(frequency_response_gain(a, b, c, d, r.peak_frequency), r.norm, 1e-12 * r.norm);
  }
}

TEST(HInfinityNorm, RejectsUnstableSystems) {
  const HInfinityNormResult r =
      hinf_norm(Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Ones(1, 1),
                Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("not Hurwitz"), std::string::npos);
}

}  // namespace
}  // namespace afc::design
