#include "afc/runtime/schemes/gp_robust_fnn.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <random>

#include "runtime/allocation_counter.hpp"

namespace afc::runtime {

// Every member compiles for float too (small targets).
template class GpRobustFnnController<float>;

namespace {

// n = 2 with one fuzzy set per input (h = 1, so w = 1): the control law reduces to closed form.
GpRobustFnnParams single_rule_params() {
  GpRobustFnnParams p;
  p.order = 2;
  p.sample_time = 1e-3;
  p.partitions = {{{0.0}, {1.0}}, {{0.0}, {1.0}}, {{0.0}, {1.0}}};
  p.kappa = Eigen::Vector2d(1.0, 2.0);
  p.lyapunov_p = (Eigen::Matrix2d() << 15, 5, 5, 5).finished();
  p.lyapunov_q = 10.0 * Eigen::Matrix2d::Identity();
  p.initial_consequents = (Eigen::MatrixXd(1, 4) << 0.3, -0.2, 0.1, 0.9).finished();
  p.learning_rate = 10.0;
  p.zeta = 2.0;
  p.radii = Eigen::Vector4d(30, 30, 30, 15);
  p.switching_gain = 20.0;
  p.b_hat_floor = 0.05;
  return p;
}

GpRobustFnnParams grid_params() {
  GpRobustFnnParams p = single_rule_params();
  const double mx = M_PI / 6;
  InputPartition x{{-mx, -mx / 2, 0, mx / 2, mx}, std::vector<double>(5, mx / 2)};
  InputPartition u{{-50, -25, 0, 25, 50}, std::vector<double>(5, 25.0)};
  p.partitions = {x, x, u};
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> theta(-2, 2), gain(0.8, 1.0);
  p.initial_consequents.resize(125, 4);
  for (int i = 0; i < 125; ++i) {
    for (int k = 0; k < 3; ++k)
      p.initial_consequents(i, k) = theta(rng);
    p.initial_consequents(i, 3) = gain(rng);
  }
  return p;
}

TEST(GpRobustFnn, SingleRuleControlLawAndUpdateInClosedForm) {
  const GpRobustFnnParams p = single_rule_params();
  GpRobustFnnController<double> c(p);
  const double x[] = {0.1, -0.2};
  const double r[] = {0.05, 0.3, -0.4};  // r, r', r''
  const double e1 = 0.05 - 0.1, e2 = 0.3 + 0.2;
  const double e_delta = 5 * e1 + 5 * e2;  // last row of P times e
  const double expected_u = (-0.3 + 20.0 * (e_delta > 0 ? 1 : -1) - 0.4 + (1 * e1 + 2 * e2)) / 0.9;
  EXPECT_NEAR(c.step(x, r), expected_u, 1e-13);
  EXPECT_EQ(c.faults(), 0u);
  // Affine nominal point: x_delta = 0, u_delta = u. One Euler step of (41)-(43), inside the balls.
  const auto& theta = c.consequents();
  EXPECT_NEAR(theta(0, 0), 0.3 - 1e-3 * 10.0 * e_delta, 1e-15);
  EXPECT_NEAR(theta(0, 1), -0.2, 1e-15);
  EXPECT_NEAR(theta(0, 2), 0.1, 1e-15);
  EXPECT_NEAR(theta(0, 3), 0.9 - 1e-3 * 10.0 * expected_u * e_delta, 1e-13);
}

TEST(GpRobustFnn, GainFloorGuardsTheDivision) {
  GpRobustFnnParams p = single_rule_params();
  p.initial_consequents(0, 3) = -0.5;  // b_hat < 0 would flip the control direction
  GpRobustFnnController<double> c(p);
  const double x[] = {0.0, 0.0};
  const double r[] = {0.0, 0.0, 1.0};
  EXPECT_NEAR(c.step(x, r), (-0.3 + 1.0) / 0.05, 1e-12);
  EXPECT_TRUE(c.faults() & kFaultGainFloorActive);
}

TEST(GpRobustFnn, NonFiniteInputsHoldTheOutputAndRecover) {
  GpRobustFnnController<double> c(grid_params());
  const double x[] = {0.1, 0.0};
  const double r[] = {0.0, 0.1, 0.0};
  const double u = c.step(x, r);
  const Eigen::MatrixXd before = c.consequents();
  for (double bad : {NAN, INFINITY, -INFINITY}) {
    const double xb[] = {bad, 0.0};
    EXPECT_EQ(c.step(xb, r), u);
    EXPECT_TRUE(c.faults() & kFaultNonFiniteInput);
    const double rb[] = {0.0, 0.1, bad};
    EXPECT_EQ(c.step(x, rb), u);
    EXPECT_TRUE(c.faults() & kFaultNonFiniteInput);
  }
  EXPECT_EQ(c.consequents(), before);  // no adaptation on bad samples
  EXPECT_TRUE(std::isfinite(c.step(x, r)));
  EXPECT_EQ(c.faults() & kFaultNonFiniteInput, 0u);
}

TEST(GpRobustFnn, ProjectionKeepsEveryBlockInsideZetaTimesRadiusUnderAnyInputs) {
  for (double zeta : {1.0, 1.5, 2.0}) {
    GpRobustFnnParams p = grid_params();
    p.zeta = zeta;
    p.radii = Eigen::Vector4d(14, 14, 14, 11);  // tight, so the bounds are reached
    p.learning_rate = 500.0;
    p.nominal_point = NominalPoint::kPreviousSample;  // all four blocks adapt
    GpRobustFnnController<double> c(p);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> big(-3.0, 3.0);
    bool reached = false;
    for (int step = 0; step < 20000; ++step) {
      const double x[] = {big(rng), big(rng)};
      const double r[] = {big(rng), big(rng), big(rng)};
      c.step(x, r);
      for (int k = 0; k < 4; ++k) {
        ASSERT_LE(c.consequent_norm(k), zeta * p.radii[k]) << "zeta " << zeta << " block " << k;
        reached = reached || c.consequent_norm(k) > zeta * p.radii[k] * 0.999;
      }
      ASSERT_GE(c.sigma().minCoeff(), 0.0);
    }
    EXPECT_TRUE(reached) << "the test never pushed a block to its bound";
  }
}

TEST(GpRobustFnn, StepDoesNotAllocate) {
  if (!afc::test::kCountsAllocations)
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  for (NominalPoint policy :
       {NominalPoint::kAffine, NominalPoint::kPreviousSample, NominalPoint::kPreviousInput}) {
    GpRobustFnnParams p = grid_params();
    p.nominal_point = policy;
    p.b_hat_projection = true;
    GpRobustFnnController<double> c(p);
    double x[] = {0.1, 0.0};
    const double r[] = {0.0, 0.1, 0.0};
    const long before = afc::test::allocations();
    for (int i = 0; i < 100000; ++i) {
      x[0] = 0.1 * std::sin(1e-3 * i);
      c.step(x, r);
    }
    EXPECT_EQ(afc::test::allocations() - before, 0);
  }
  // The counter does see allocations (so the zero above is meaningful).
  const long before = afc::test::allocations();
  Eigen::VectorXd probe(1000);
  probe.setZero();
  EXPECT_GT(afc::test::allocations() - before, 0);
}

TEST(GpRobustFnn, ValidationNamesTheParameter) {
  GpRobustFnnParams p = single_rule_params();
  p.zeta = 2.5;
  try {
    GpRobustFnnController<double> c(p);
    FAIL() << "accepted zeta = 2.5";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("zeta:", 0), 0u) << e.what();
  }
  p = single_rule_params();
  p.initial_consequents(0, 0) = 100.0;  // outside zeta * m_theta_0 = 60
  EXPECT_THROW(GpRobustFnnController<double> c(p), std::invalid_argument);
  p = single_rule_params();
  p.b_hat_floor = 0.0;
  EXPECT_THROW(GpRobustFnnController<double> c(p), std::invalid_argument);
}

}  // namespace
}  // namespace afc::runtime

#include "afc/runtime/schemes/feedback_linearisation.hpp"
#include "afc/runtime/schemes/mimo_regularised_fuzzy.hpp"

namespace afc::runtime {
namespace {

struct DiagonalArmModel {
  void drift(const double* x, double* f) const { f[0] = -x[0], f[1] = -x[2]; }
  void input_gain(const double*, double* g) const { g[0] = 2, g[1] = 0.5, g[2] = 0.1, g[3] = 1; }
};

TEST(OtherSchemes, StepDoesNotAllocate) {
  if (!afc::test::kCountsAllocations)
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  MimoRegularisedFuzzyParams p;
  p.outputs = 2;
  const InputPartition mf{{-1.25, 0.0, 1.25}, {0.6, 0.6, 0.6}};
  p.partitions = {mf, mf, mf, mf};
  p.lambda = Eigen::Vector2d(25, 25);
  p.k0 = Eigen::Vector2d(15, 15);
  p.theta_f0 = Eigen::MatrixXd::Zero(81, 2);
  p.theta_g0 = Eigen::MatrixXd::Zero(81, 4);
  p.theta_g0.col(0).setOnes();
  p.theta_g0.col(3).setOnes();
  p.epsbar_f = Eigen::Vector2d(0.2, 0.2);
  p.epsbar_g = 0.2 * Eigen::Matrix2d::Ones();
  p.input_bound = 150.0;
  MimoRegularisedFuzzyController<double> mimo(p);
  FeedbackLinearisation<DiagonalArmModel> baseline(DiagonalArmModel{}, Eigen::Vector2d(25, 25),
                                                   Eigen::Vector2d(15, 15));
  double x[4] = {0.5, 0.0, 0.25, 0.0};
  const double r[6] = {0.0, 1.0, 0.0, 0.0, 1.0, 0.0};
  double u[2];
  const long before = afc::test::allocations();
  for (int i = 0; i < 100000; ++i) {
    x[0] = 0.5 * std::cos(1e-3 * i);
    mimo.step(x, r, u);
    baseline.step(x, r, u);
  }
  EXPECT_EQ(afc::test::allocations() - before, 0);
  EXPECT_EQ(mimo.faults(), 0u);
  // Non-finite measurements hold the previous inputs.
  mimo.step(x, r, u);
  const double previous = u[0];
  x[1] = NAN;
  mimo.step(x, r, u);
  EXPECT_TRUE(mimo.faults() & kFaultNonFiniteInput);
  EXPECT_EQ(u[0], previous);
}

// Ten outputs (more than any seed): G = diag(1..10), F = 0, so u_i = nu_i / (i + 1) exactly.
struct TenOutputModel {
  void drift(const double*, double* f) const {
    for (int i = 0; i < 10; ++i)
      f[i] = 0.0;
  }
  void input_gain(const double*, double* g) const {
    for (int i = 0; i < 100; ++i)
      g[i] = 0.0;
    for (int i = 0; i < 10; ++i)
      g[i * 10 + i] = i + 1.0;
  }
};

TEST(FeedbackLinearisationBaseline, SolvesForTenOutputsAndRefusesMismatchedGains) {
  const Eigen::VectorXd lambda = Eigen::VectorXd::Constant(10, 3.0);
  const Eigen::VectorXd k0 = Eigen::VectorXd::Constant(10, 2.0);
  FeedbackLinearisation<TenOutputModel> baseline(TenOutputModel{}, lambda, k0);
  double x[20], r[30], u[10];
  for (int i = 0; i < 10; ++i) {
    x[2 * i] = 0.1 * i, x[2 * i + 1] = -0.05 * i;
    r[3 * i] = 0.2, r[3 * i + 1] = 0.0, r[3 * i + 2] = 0.5;
  }
  baseline.step(x, r, u);
  EXPECT_EQ(baseline.faults(), 0u);
  for (int i = 0; i < 10; ++i) {
    const double e = r[3 * i] - x[2 * i], e_dot = r[3 * i + 1] - x[2 * i + 1];
    const double nu = r[3 * i + 2] + 3.0 * e_dot + 2.0 * (e_dot + 3.0 * e);
    EXPECT_NEAR(u[i], nu / (i + 1.0), 1e-15) << "output " << i;
  }
  EXPECT_THROW(FeedbackLinearisation<TenOutputModel>(TenOutputModel{}, lambda,
                                                     Eigen::VectorXd::Constant(9, 2.0)),
               std::invalid_argument);
}

}  // namespace
}  // namespace afc::runtime
