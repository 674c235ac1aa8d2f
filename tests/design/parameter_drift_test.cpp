// Seed 000 Example 1: the gradient law drifts exactly as eqs. (31)-(32) say; the generalized
// projection law (33)-(34) keeps ||a_hat|| <= zeta m_a.
#include "afc/design/examples/parameter_drift.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "afc/design/sim/rk4.hpp"

namespace afc::design {
namespace {

Eigen::VectorXd initial_state() {
  return (Eigen::VectorXd(4) << 1.0, 1.0, 0.5, 0.5).finished();
}

TEST(ParameterDrift, GradientLawMatchesTheClosedForms) {
  ParameterDriftLoop loop;  // a = (1, 1), gamma = 1/14, gradient law
  Eigen::VectorXd s = initial_state();
  Rk4Workspace w(4);
  const double h = 1e-3;
  long step = 0;
  for (double t_check : {1.0, 10.0, 100.0}) {
    const long target = std::lround(t_check / h);
    for (; step < target; ++step)
      rk4_step(loop, static_cast<double>(step) * h, h, s, w);
    const double x = std::pow(1.0 + t_check, -3.0 / 7.0);
    const double a_hat = 0.5 * std::pow(1.0 + t_check, 1.0 / 7.0);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(s[i], x, 1e-6 * x) << "x" << i + 1 << " at t = " << t_check;
      EXPECT_NEAR(s[2 + i], a_hat, 1e-6 * a_hat) << "a" << i + 1 << "_hat at t = " << t_check;
    }
  }
  // a_hat has passed the true value 1 (at t = 127 exactly) and keeps growing: drift.
  EXPECT_NEAR(s[2], 0.966722, 1e-6);
}

// Largest ||a_hat(t)|| over t in [0, horizon] under the generalized projection law.
double largest_estimate_norm(double zeta, double m_a, double h, double horizon,
                             Eigen::VectorXd* end) {
  ParameterDriftLoop loop;
  loop.law = runtime::AdaptationLaw::kGeneralizedProjection;
  loop.band = {m_a, zeta};
  Eigen::VectorXd s = initial_state();
  Rk4Workspace w(4);
  double largest = 0.0;
  const long steps = std::lround(horizon / h);
  for (long step = 0; step < steps; ++step) {
    rk4_step(loop, static_cast<double>(step) * h, h, s, w);
    largest = std::max(largest, std::hypot(s[2], s[3]));
    if (!s.allFinite())
      return INFINITY;
  }
  if (end)
    *end = s;
  return largest;
}

TEST(ParameterDrift, GeneralizedProjectionBoundsTheEstimate) {
  const double m_a = 1.5;  // >= ||a|| = sqrt(2), as the law assumes
  // Without projection a_hat reaches 0.5 * 1001^(1/7) = 1.3415 per entry (norm 1.897) by t = 1000.
  // zeta = 1.5 and 2 bound the norm by 2.25 and 3; the estimate stays inside without touching.
  for (double zeta : {1.5, 2.0}) {
    EXPECT_LE(largest_estimate_norm(zeta, m_a, 1e-3, 1000.0, nullptr), zeta * m_a) << zeta;
  }
  // zeta = 1 is exact gradient projection: the norm is held at m_a. In continuous time the bound
  // is exact; the vector field switches on the sphere, so RK4 overshoots it by O(h) there and the
  // band term (c > 1 outside) pulls back. Check that the overshoot is tiny and shrinks with h.
  Eigen::VectorXd end;
  const double coarse = largest_estimate_norm(1.0, m_a, 1e-3, 1000.0, &end) / m_a - 1.0;
  const double fine = largest_estimate_norm(1.0, m_a, 5e-4, 1000.0, nullptr) / m_a - 1.0;
  EXPECT_LT(coarse, 1e-6);
  EXPECT_LT(fine, 0.6 * coarse);
  EXPECT_NEAR(std::hypot(end[2], end[3]), m_a, 1e-6 * m_a);
  // Drift is prevented but x decays only slowly (specs A.5: x_i ~ 0.29 at t = 1e3).
  EXPECT_NEAR(end[0], 0.29, 0.02);
}

}  // namespace
}  // namespace afc::design
