#include <gtest/gtest.h>

#include <cmath>

#include "afc/design/plants/inverted_pendulum.hpp"

namespace afc::design {
namespace {

// Sanity values of specs/seed-000-004.md A.10 item 4 (F = right-hand side of x2', d = 0).
TEST(InvertedPendulum, Seed000SanityValues) {
  const InvertedPendulum ex2({1.0, 0.1, 0.5, 9.8});
  const InvertedPendulum ex3({10.0, 1.0, 3.0, 9.8});
  const double zero[] = {0.0, 0.0};
  const double x02[] = {0.2, 0.2};
  const double tilted[] = {M_PI / 30.0, 0.0};
  EXPECT_EQ(ex2.f(zero), 0.0);
  EXPECT_NEAR(ex2.g(zero), 1.463415, 5e-7);
  EXPECT_NEAR(ex3.g(zero), 1.0 / 41.0, 1e-15);
  EXPECT_NEAR(ex2.f(x02), 3.124536, 5e-7);
  EXPECT_NEAR(ex3.f(x02), 0.520283, 5e-7);
  EXPECT_NEAR(ex2.g(x02), 1.430114, 5e-7);
  EXPECT_NEAR(ex3.g(x02), 0.023835, 5e-7);
  EXPECT_NEAR(ex2.f(tilted), 1.647683, 5e-7);
  EXPECT_NEAR(ex3.f(tilted), 0.274614, 5e-7);
  // a_1 = dF/dx1 at 0 by central differences: 15.775610 and 107.8/41.
  const double h = 1e-6, plus[] = {h, 0.0}, minus[] = {-h, 0.0};
  EXPECT_NEAR((ex2.f(plus) - ex2.f(minus)) / (2 * h), 15.775610, 1e-5);
  EXPECT_NEAR((ex3.f(plus) - ex3.f(minus)) / (2 * h), 107.8 / 41.0, 1e-6);
  // Static balancing u at x1 = pi/30: f + g u = 0  =>  u = -(M + m) g tan x1.
  EXPECT_NEAR(-ex2.f(tilted) / ex2.g(tilted), -1.133024, 5e-7);
  EXPECT_NEAR(-ex3.f(tilted) / ex3.g(tilted), -11.330237, 5e-7);
}

TEST(InvertedPendulum, CompanionFormDerivative) {
  const InvertedPendulum p({1.0, 0.1, 0.5, 9.8});
  const double x[] = {0.2, 0.2};
  double dx[2];
  const double u = 1.5, d = 0.3;
  PlantInput in;
  in.u = &u;
  in.d = &d;
  p.derivative(x, in, dx);
  EXPECT_EQ(dx[0], 0.2);
  EXPECT_NEAR(dx[1], p.f(x) + p.g(x) * 1.5 + 0.3, 1e-15);
  EXPECT_THROW(InvertedPendulum({0.0, 0.1, 0.5, 9.8}), std::invalid_argument);
}

}  // namespace
}  // namespace afc::design
