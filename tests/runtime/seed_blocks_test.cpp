// The blocks of seeds 001-004 against the specs' own test values (../shared/specs).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "afc/runtime/adaptation/improved_projection.hpp"
#include "afc/runtime/conditioning/gain_guards.hpp"
#include "afc/runtime/math/filtered_error.hpp"
#include "afc/runtime/observers/error_observer.hpp"
#include "afc/runtime/petri/token_layer.hpp"
#include "afc/runtime/robust/adaptive_compensator.hpp"
#include "afc/runtime/robust/delta_term.hpp"
#include "afc/runtime/robust/hinf_term.hpp"
#include "afc/runtime/rules/grid_basis.hpp"
#include "afc/runtime/type2/simplified_interval_fnn.hpp"
#include "afc/runtime/type2/type_reduction.hpp"

namespace afc::runtime {
namespace {

// Seed 004 B.9 item 6: three Gaussians exp(-0.5((x - c)/0.6)^2), c = -1.25, 0, 1.25, on each of
// four inputs (81 rules).
TEST(Seed004Basis, CentreRuleValues) {
  const InputPartition p{{-1.25, 0.0, 1.25}, {0.6, 0.6, 0.6}};
  GridBasis<double> basis({p, p, p, p}, GaussianForm::kHalfExponent);
  std::vector<double> w(81);
  const double zero[4] = {0, 0, 0, 0};
  basis.evaluate(zero, w.data());
  EXPECT_NEAR(w[40], 0.439288, 5e-7);  // rule (1, 1, 1, 1)
  EXPECT_NEAR(w[0], 7.462e-05, 5e-8);  // all-left
  double sum = 0;
  for (double v : w)
    sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-14);
  const double x0[4] = {0.5, 0.0, 0.25, 0.0};
  basis.evaluate(x0, w.data());
  EXPECT_NEAR(w[40], 0.301051, 5e-7);
}

// Seed 002 2.4: k_a = 0.4, k_b = 300, E = e^2 / 2.
TEST(Seed002Petri, DynamicThresholdTable) {
  const double e[] = {0.0, 0.01, 0.02, 0.05, 0.1, 0.2};
  const double expected[] = {0.200000, 0.198500, 0.194002, 0.162933, 0.072970, 0.000989};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(dynamic_threshold(0.5 * e[i] * e[i], 0.4, 300.0), expected[i], 5e-7) << e[i];
  }
}

TEST(Seed002Petri, TokensGateAndRenormalise) {
  // Two inputs with two sets each; memberships chosen so only sets (0, 1) reach 0.5.
  const double mu[4] = {0.9, 0.2, 0.3, 0.6};
  double raw[4];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      raw[2 * a + b] = mu[a] * mu[2 + b];
  PetriTokenLayer layer({2, 2});
  double psi[4];
  layer.apply(mu, raw, 0.5, UnfiredRuleNormalisation::kMaskedRenormalised, psi);
  EXPECT_EQ(layer.fired_count(), 1u);  // only rule (0, 1)
  EXPECT_EQ(psi[1], 1.0);
  EXPECT_EQ(psi[0] + psi[2] + psi[3], 0.0);
  layer.apply(mu, raw, 0.5, UnfiredRuleNormalisation::kMaskedFullDenominator, psi);
  EXPECT_NEAR(psi[1], raw[1] / (raw[0] + raw[1] + raw[2] + raw[3]), 1e-15);
  // No rule fires: the ungated basis is used instead, never 0/0.
  layer.apply(mu, raw, 0.95, UnfiredRuleNormalisation::kMaskedRenormalised, psi);
  EXPECT_TRUE(layer.fell_back());
  double sum = 0;
  for (double v : psi)
    sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-15);
}

// Seed 002 5.5: gamma = 5, m = 1, zeta = 1.5, psi = [0.6, 0.4].
TEST(Seed002Projection, UnitTestVectors) {
  struct Row {
    double theta0, e_o, u_i, sign;  // tau = sign * e_o * psi * u_i (sign -1 for f and g, +1 for D)
    double s;
    double out0, out1;
  };
  const Row rows[] = {
      {0.5, -0.1, 1.0, -1.0, 0.0, 0.3, 0.2},   // f, inside
      {1.2, -0.1, 1.0, -1.0, 0.7, 0.09, 0.2},  // f, band, outward
      {1.2, 0.1, 1.0, -1.0, 0.0, -0.3, -0.2},  // f, band, inward
      {1.6, -0.1, 1.0, -1.0, 1.0, 0.0, 0.2},   // f, beyond zeta m
      {1.2, -0.1, 2.0, -1.0, 0.7, 0.18, 0.4},  // g with u_I = 2
      {1.2, 0.1, 1.0, 1.0, 0.7, 0.09, 0.2},    // D with the sign of (31) corrected
  };
  const Eigen::Vector2d psi(0.6, 0.4);
  for (const Row& r : rows) {
    const Eigen::Vector2d theta(r.theta0, 0.0);
    Eigen::Vector2d rate = 5.0 * (r.sign * r.e_o * r.u_i) * psi;
    const double s = apply_improved_projection(theta, rate, ProjectionBand{1.0, 1.5},
                                               ImprovedProjectionMode::kRecommended);
    EXPECT_NEAR(s, r.s, 1e-15) << r.theta0;
    EXPECT_NEAR(rate[0], r.out0, 1e-15) << r.theta0;
    EXPECT_NEAR(rate[1], r.out1, 1e-15) << r.theta0;
  }
  // zeta = 1 on the sphere: s = 1 and the motion is tangential; zeta = 2 at 1.2: s = 0.2.
  Eigen::Vector2d rate(0.3, 0.2);
  apply_improved_projection(Eigen::Vector2d(1.0, 0.0), rate, ProjectionBand{1.0, 1.0},
                            ImprovedProjectionMode::kRecommended);
  EXPECT_NEAR(rate[0], 0.0, 1e-16);
  rate << 0.3, 0.2;
  EXPECT_NEAR(apply_improved_projection(Eigen::Vector2d(1.2, 0.0), rate, ProjectionBand{1.0, 2.0},
                                        ImprovedProjectionMode::kRecommended),
              0.2, 1e-15);
  EXPECT_NEAR(rate[0], 0.24, 1e-15);
  // Beyond zeta m and pointing inward: the literal law still removes the radial part.
  rate << -0.3, 0.2;
  EXPECT_EQ(apply_improved_projection(Eigen::Vector2d(1.6, 0.0), rate, ProjectionBand{1.0, 1.5},
                                      ImprovedProjectionMode::kRecommended),
            0.0);
  rate << -0.3, 0.2;
  EXPECT_EQ(apply_improved_projection(Eigen::Vector2d(1.6, 0.0), rate, ProjectionBand{1.0, 1.5},
                                      ImprovedProjectionMode::kPaperLiteral),
            1.0);
  EXPECT_NEAR(rate[0], 0.0, 1e-16);
}

// Seed 001 10.1 item 7: the ST2FNN golden vector.
TEST(Seed001St2fnn, GoldenVector) {
  const PairPartition pair{{-1, 0, 1}, {-1, 0, 1}, {0.4, 0.4, 0.4}, {0.8, 0.8, 0.8}};
  SimplifiedIntervalFnn<double> net({pair, pair});
  ASSERT_EQ(net.rule_count(), 9u);
  std::vector<double> theta(20);
  for (int j = 0; j < 9; ++j) {
    theta[j] = 0.1 * (j + 1);
    theta[9 + j] = 0.1 * (j + 1) - 0.3;
  }
  theta[18] = 0.3;
  theta[19] = 0.6;
  const double z[4] = {0.3, -0.2, 0.1, 0.5};
  std::vector<double> grad(20);
  const double y = net.evaluate(z, theta.data(), grad.data());
  EXPECT_NEAR(net.upper_firing().sum() * net.firing_scale(), 1.6986185972, 1e-10);
  EXPECT_NEAR(net.lower_firing().sum() * net.firing_scale(), 0.3213613202, 1e-10);
  EXPECT_NEAR(net.right_output(), 0.5393582529, 1e-10);
  EXPECT_NEAR(net.left_output(), 0.2381179080, 1e-10);
  EXPECT_NEAR(y, 0.3887380804, 1e-10);
  EXPECT_NEAR(grad[18], -0.0055372549, 1e-10);
  EXPECT_NEAR(grad[19], 0.0069459309, 1e-10);
  // y is linear in the weights: sum_j w_j dy/dw_j = y.
  double linear = 0;
  for (int j = 0; j < 18; ++j)
    linear += theta[j] * grad[j];
  EXPECT_NEAR(linear, y, 1e-15);
  // Central differences for every parameter.
  for (int k = 0; k < 20; ++k) {
    std::vector<double> plus = theta, minus = theta;
    plus[k] += 1e-6;
    minus[k] -= 1e-6;
    const double fd =
        (net.evaluate(z, plus.data(), nullptr) - net.evaluate(z, minus.data(), nullptr)) / 2e-6;
    EXPECT_NEAR(grad[k], fd, 1e-9) << k;
  }
  // All weights 1 give y = 1 for any input.
  std::vector<double> ones(20, 1.0);
  ones[18] = 0.3;
  ones[19] = 0.6;
  EXPECT_NEAR(net.evaluate(z, ones.data(), nullptr), 1.0, 1e-15);
}

TEST(TypeReduction, KarnikMendelEqualsTheExhaustiveSearch) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0), weight(-3.0, 3.0);
  std::vector<std::size_t> order(40);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + trial % 40;
    std::vector<double> lo(n), hi(n), w(n);
    for (std::size_t j = 0; j < n; ++j) {
      const double a = unit(rng), b = unit(rng);
      lo[j] = std::min(a, b);
      hi[j] = std::max(a, b);
      w[j] = weight(rng);
    }
    for (CentroidEnd end : {CentroidEnd::kLeft, CentroidEnd::kRight}) {
      const double exact =
          centroid_end_exhaustive(lo.data(), hi.data(), w.data(), n, end, order.data());
      int iterations = 0;
      const double km =
          centroid_end_karnik_mendel(lo.data(), hi.data(), w.data(), n, end, order.data(),
                                     static_cast<int>(n) + 1, &iterations);
      EXPECT_NEAR(km, exact, 1e-12) << "n = " << n;
      EXPECT_LE(iterations, static_cast<int>(n) + 1);
    }
    const double yl = centroid_end_exhaustive(lo.data(), hi.data(), w.data(), n, CentroidEnd::kLeft,
                                              order.data());
    const double yr = centroid_end_exhaustive(lo.data(), hi.data(), w.data(), n,
                                              CentroidEnd::kRight, order.data());
    const double nt = nie_tan_output(lo.data(), hi.data(), w.data(), n);
    EXPECT_LE(yl, yr + 1e-15);
    EXPECT_GE(nt, yl - 1e-12);  // the average firing is one admissible choice
    EXPECT_LE(nt, yr + 1e-12);
  }
  // With no footprint of uncertainty all three give the type-1 centroid.
  const double f[3] = {0.2, 0.5, 0.3}, w[3] = {-1.0, 0.5, 2.0};
  const double type1 = (0.2 * -1.0 + 0.5 * 0.5 + 0.3 * 2.0) / 1.0;
  EXPECT_NEAR(centroid_end_exhaustive(f, f, w, 3, CentroidEnd::kLeft, order.data()), type1, 1e-15);
  EXPECT_NEAR(centroid_end_karnik_mendel(f, f, w, 3, CentroidEnd::kRight, order.data(), 4), type1,
              1e-15);
  EXPECT_NEAR(nie_tan_output(f, f, w, 3), type1, 1e-15);
}

// Seed 004 B.9 item 7: s(0) = [-11.5, -5.25] for lambda = 25.
TEST(Seed004FilteredError, BinomialWeights) {
  const double e1[2] = {-0.5, 1.0}, e2[2] = {-0.25, 1.0};
  EXPECT_DOUBLE_EQ(filtered_error(e1, 2, 25.0), -11.5);
  EXPECT_DOUBLE_EQ(filtered_error(e2, 2, 25.0), -5.25);
  // r = 4: (d/dt + 2)^3 = e''' + 6 e'' + 12 e' + 8 e.
  const double e[4] = {1.0, 10.0, 100.0, 1000.0};
  EXPECT_DOUBLE_EQ(filtered_error(e, 4, 2.0), 8.0 + 120.0 + 600.0 + 1000.0);
  EXPECT_DOUBLE_EQ(filtered_error_feedforward(e, 5.0, 4, 2.0),
                   5.0 + 8.0 * 10.0 + 12.0 * 100.0 + 6.0 * 1000.0);
}

TEST(Seed004DeltaTerm, WeightDirectionAndGuard) {
  const Eigen::Vector2d s(0.3, -0.4), u_c(10.0, -20.0), u_0(1.0, 2.0);
  const Eigen::Vector2d ef(0.2, 0.2);
  const Eigen::Matrix2d eg = 0.2 * Eigen::Matrix2d::Ones();
  const double w = DeltaRobustTerm::weight(s, u_c, u_0, ef, eg, 1e-3);
  EXPECT_NEAR(w, 0.3 * (0.2 + 0.2 * 30.0) + 0.4 * (0.2 + 0.2 * 30.0) + 1e-3 * std::abs(0.3 - 0.8),
              1e-15);
  Eigen::Vector2d u_r;
  DeltaRobustTerm term;
  term.apply(s, 2.0, w, u_r);
  EXPECT_NEAR(u_r.dot(s), 2.0 * w, 1e-13);  // along +s with |u_r^T s| = delta W
  term.apply(Eigen::Vector2d(0.0, 0.0), 2.0, w, u_r);
  EXPECT_EQ(u_r, Eigen::Vector2d(0.0, 0.0));
}

// Seed 003 8.1: rho = 0.5 gives K(0) = 4, rho = 0.1 gives 100; Gamma = 2, eps = 0.8:
// vartheta' = 1.25 ||s||^2.
TEST(Seed003HInfinity, GainAndDelayEstimate) {
  HInfinityDelayTerm<double> term(0.5, Eigen::VectorXd::Constant(1, 0.8),
                                  Eigen::MatrixXd::Constant(1, 1, 2.0), 1e-3);
  EXPECT_DOUBLE_EQ(term.gain(), 4.0);
  EXPECT_DOUBLE_EQ(HInfinityDelayTerm<double>(0.1, Eigen::VectorXd::Constant(1, 0.8),
                                              Eigen::MatrixXd::Constant(1, 1, 2.0), 1e-3)
                       .gain(),
                   100.0);
  term.update(4.0);  // ||s||^2 = 4 for one millisecond
  EXPECT_NEAR(term.estimate()[0], 1e-3 * 1.25 * 4.0, 1e-18);
  EXPECT_NEAR(term.gain(), 4.0 + 0.5 * 1.25 * 5e-3, 1e-15);
}

// Seed 002 4.2: Kc = [144, 24], Ko = [60, 900]: error poles -12 (double), observer poles -30.
TEST(ErrorObserver, ConvergesToTheTrueErrorAtTheObserverRate) {
  const Eigen::Vector2d kc(144.0, 24.0), ko(60.0, 900.0);
  const double dt = 1e-4;
  ErrorObserver<double> observer(kc, ko, dt);
  // True error of the ideally controlled loop: e' = Ac e, integrated with the same Euler step.
  Eigen::Matrix2d ac;
  ac << 0, 1, -144, -24;
  Eigen::Vector2d e(0.2, -1.0);
  double first = 0.0;
  for (int k = 0; k < 5000; ++k) {
    observer.update(e[0]);
    if (k == 0)
      first = std::abs(observer.innovation());
    e += dt * ac * e;
  }
  // After 0.5 s the (s + 30)^2 observer error has decayed by far more than e^{-12}.
  EXPECT_LT((observer.estimate() - e).norm(), 1e-6 * first);
}

TEST(GainGuards, DivisorsStayAwayFromZero) {
  EXPECT_EQ(epsilon_sign_guard(0.0, 1e-3), 1e-3);
  EXPECT_EQ(epsilon_sign_guard(-0.5, 1e-3), -0.501);
  EXPECT_EQ(mu_switch_guard(0.05, 0.5, 0.1), 0.55);
  EXPECT_EQ(mu_switch_guard(0.3, 0.5, 0.1), 0.3);
  for (double g = -0.1; g <= 0.1; g += 0.001)
    EXPECT_GE(mu_switch_guard(g, 0.5, 0.1), 0.4 - 1e-15);
}

// Far outside the sets every true firing strength underflows; the rescaled network still returns
// a convex combination of its weights (its defining property, specs 3.8) with q = 1 too.
TEST(Seed001St2fnn, FarInputsStayFiniteAndConvex) {
  const PairPartition pair{{-1, 0, 1}, {-1, 0, 1}, {0.4, 0.4, 0.4}, {0.8, 0.8, 0.8}};
  SimplifiedIntervalFnn<double> net({pair, pair});
  std::vector<double> theta(20);
  for (int j = 0; j < 18; ++j)
    theta[static_cast<std::size_t>(j)] = -3.0 + 0.35 * j;
  double gradient[20];
  for (double q : {0.0, 0.5, 1.0}) {
    theta[18] = theta[19] = q;
    for (double far : {5.0, 60.0, 1e4}) {
      const double z[4] = {far, -far, 0.3, far};
      const double y = net.evaluate(z, theta.data(), gradient);
      ASSERT_TRUE(std::isfinite(y)) << far << " q " << q;
      EXPECT_GE(y, -3.0 - 1e-12);
      EXPECT_LE(y, -3.0 + 0.35 * 17 + 1e-12);
      for (double g : gradient)
        EXPECT_TRUE(std::isfinite(g));
    }
  }
}

TEST(Seed001Compensator, FormsAndBounds) {
  CompensatorBounds<double> b;
  b.update(0.5, 2.0, 0.1, 0.1, 0.1, 10.0, 1e-3);
  EXPECT_NEAR(b.e_f, 5e-5, 1e-18);
  EXPECT_NEAR(b.e_g, 1e-4, 1e-18);
  b.e_f = 10.0;
  b.update(0.5, 2.0, 0.1, 0.1, 0.1, 10.0, 1e-3);
  EXPECT_EQ(b.e_f, 10.0);  // frozen at the cap
  CompensatorBounds<double> c;
  c.e_f = 1.0;
  c.e_g = 0.5;
  c.d = 0.2;
  const double s = 0.1, x = 0.02, u = 2.0, eps = 1e-3;
  const double bounds = 1.0 + 0.5 * 2.0 + 0.2;
  EXPECT_NEAR(adaptive_compensator(s, x, u, c, eps, 1.0, CompensatorForm::kLiteral),
              -(bounds + x / (s + eps)) + eps * u, 1e-15);
  EXPECT_NEAR(adaptive_compensator(s, x, u, c, eps, 1.0, CompensatorForm::kExact),
              -bounds - x / (s + eps) + eps * u, 1e-15);
  EXPECT_NEAR(adaptive_compensator(-s, -x, u, c, eps, 1.0, CompensatorForm::kRobust),
              (bounds + x / (s + eps)) + eps * u, 1e-15);
  // The exact form satisfies the inequality the proof needs, s u_s <= -|s| bounds - X + s eps u
  // up to the eps shift.
  const double us = adaptive_compensator(s, x, u, c, eps, 1.0, CompensatorForm::kExact);
  EXPECT_LE(s * us, -std::abs(s) * bounds - x * s / (s + eps) + s * eps * u + 1e-15);
}

}  // namespace
}  // namespace afc::runtime
