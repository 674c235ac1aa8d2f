#include "afc/design/spr.hpp"

#include <gtest/gtest.h>

namespace afc::design {
namespace {

// Seed 002 4.4: (s + b) / (s^2 + a1 s + a0) is SPR iff 0 < b < a1; with Ko = [60, 900], a1 = 60.
TEST(StrictPositiveReal, SecondOrderWithZero) {
  const Eigen::VectorXd d = observer_polynomial(Eigen::Vector2d(60, 900));
  EXPECT_EQ(d, Eigen::Vector3d(900, 60, 1));
  for (double b : {1.0, 10.0, 59.0}) {
    const SprResult r = check_strictly_positive_real(Eigen::Vector2d(b, 1), d);
    EXPECT_TRUE(r.strictly_positive_real) << b << ": " << r.reason;
    EXPECT_GT(r.min_real_part, 0.0);
  }
  for (double b : {-1.0, 61.0, 100.0}) {
    EXPECT_FALSE(check_strictly_positive_real(Eigen::Vector2d(b, 1), d).strictly_positive_real)
        << b;
  }
}

TEST(StrictPositiveReal, ClassicCases) {
  EXPECT_TRUE(check_strictly_positive_real(Eigen::VectorXd::Ones(1), Eigen::Vector2d(2, 1))
                  .strictly_positive_real);  // 1/(s+2)
  EXPECT_FALSE(check_strictly_positive_real(Eigen::VectorXd::Ones(1), Eigen::Vector3d(1, 1, 1))
                   .strictly_positive_real);  // degree 2
  EXPECT_FALSE(check_strictly_positive_real(Eigen::VectorXd::Ones(1), Eigen::Vector2d(-1, 1))
                   .strictly_positive_real);  // unstable
  EXPECT_FALSE(check_strictly_positive_real(-Eigen::VectorXd::Ones(1), Eigen::Vector2d(1, 1))
                   .strictly_positive_real);  // negative
  EXPECT_TRUE(check_strictly_positive_real(Eigen::Vector2d(3, 1), Eigen::Vector2d(1, 1))
                  .strictly_positive_real);  // (s+3)/(s+1)
}

}  // namespace
}  // namespace afc::design
