// The separation estimates of the Lyapunov, Stein and Riccati solvers: exact values where the
// operator is diagonal in an orthonormal basis (normal A), the estimator's bounds against the
// operator built entry by entry, and the closed loops of decoupled Riccati equations.
#include "separation.hpp"  // design/src

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "../random_matrices.hpp"
#include "afc/design/lyapunov.hpp"
#include "afc/design/riccati.hpp"
#include "real_schur.hpp"  // design/src

namespace afc::design {
namespace {

LyapunovOptions estimating() {
  LyapunovOptions o;
  o.estimate_separation = true;
  return o;
}

RiccatiOptions estimating_riccati() {
  RiccatiOptions o;
  o.estimate_separation = true;
  return o;
}

Eigen::MatrixXd random_orthogonal(Eigen::Index n, std::mt19937& rng) {
  return Eigen::HouseholderQR<Eigen::MatrixXd>(test::random_matrix(n, n, rng)).householderQ();
}

// U diag(d) U^T, symmetrised.
Eigen::MatrixXd rotated_diagonal(const Eigen::MatrixXd& u, const Eigen::VectorXd& d) {
  const Eigen::MatrixXd m = u * d.asDiagonal() * u.transpose();
  return 0.5 * (m + m.transpose());
}

// The operator on symmetric matrices in the estimator's orthonormal coordinates (upper triangle
// by columns, off-diagonal entries times sqrt 2), built column by column from L itself.
Eigen::MatrixXd operator_matrix(const Eigen::MatrixXd& t, bool discrete) {
  const Eigen::Index n = t.rows(), length = n * (n + 1) / 2;
  auto basis = [&](Eigen::Index k) {
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index j = 0, index = 0; j < n; ++j)
      for (Eigen::Index i = 0; i <= j; ++i, ++index)
        if (index == k)
          e(i, j) = e(j, i) = i == j ? 1.0 : 1.0 / std::sqrt(2.0);
    return e;
  };
  Eigen::MatrixXd m(length, length);
  for (Eigen::Index k = 0; k < length; ++k) {
    const Eigen::MatrixXd e = basis(k);
    const Eigen::MatrixXd image = discrete ? Eigen::MatrixXd(t.transpose() * e * t - e)
                                           : Eigen::MatrixXd(t.transpose() * e + e * t);
    for (Eigen::Index j = 0, index = 0; j < n; ++j)
      for (Eigen::Index i = 0; i <= j; ++i, ++index)
        m(index, k) = i == j ? image(i, i) : std::sqrt(2.0) * image(i, j);
  }
  return m;
}

// A normal (symmetric) A: on symmetric matrices L has the eigenvalues lambda_i + lambda_j
// (1 - lambda_i lambda_j), i <= j, with orthonormal eigenvectors, so sep is the eigenvalue gap
// exactly, and the 1-norm estimator is exact for the diagonal operator of the Schur basis.
TEST(Separation, NormalMatricesHaveTheEigenvalueGap) {
  std::mt19937 rng(41);
  for (int n : {3, 12, 40}) {
    const Eigen::MatrixXd u = random_orthogonal(n, rng);
    Eigen::VectorXd lambda(n);
    for (int i = 0; i < n; ++i)
      lambda[i] = -0.3 - 2.0 * i / n;
    Eigen::MatrixXd a = u * lambda.asDiagonal() * u.transpose();
    a = (0.5 * (a + a.transpose())).eval();
    const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(n, n);
    const LyapunovResult continuous = solve_continuous_lyapunov(a, q, estimating());
    ASSERT_TRUE(continuous.ok()) << continuous.reason;
    EXPECT_NEAR(continuous.separation, 0.6, 1e-12) << n;  // 2 * 0.3
    EXPECT_NEAR(continuous.separation, continuous.eigenvalue_gap, 1e-12) << n;
    const Eigen::MatrixXd contraction = 0.4 * a;  // eigenvalues in (-0.92, -0.12]
    const LyapunovResult discrete = solve_discrete_lyapunov(contraction, q, estimating());
    ASSERT_TRUE(discrete.ok()) << discrete.reason;
    const double largest = 0.4 * lambda[n - 1];
    EXPECT_NEAR(discrete.separation, 1.0 - largest * largest, 1e-12) << n;
    EXPECT_NEAR(discrete.separation, discrete.eigenvalue_gap, 1e-12) << n;
  }
}

// Non-normal A: the estimate 1 / est is never below 1 / ||L^{-1}||_1 (est is the 1-norm of an
// image of a unit vector) and, as LAPACK's estimator usually is, within a factor 3 of it; the
// norms are those of the operator built entry by entry in the same (Schur) coordinates. The
// separation is then far below the eigenvalue gap, which only bounds it for normal A.
TEST(Separation, EstimateBoundsTheOperatorNormOfNonNormalMatrices) {
  std::mt19937 rng(43);
  for (int n : {2, 5, 9}) {
    for (bool discrete : {false, true}) {
      Eigen::MatrixXd a = test::random_hurwitz(n, rng, 0.2, 1.0);
      a += 3.0 *
           Eigen::MatrixXd(test::random_matrix(n, n, rng).triangularView<Eigen::StrictlyUpper>());
      if (discrete) {
        const double radius =
            Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues().cwiseAbs().maxCoeff();
        a *= 0.9 / radius;
      }
      const detail::RealSchurForm f = detail::real_schur(a);
      ASSERT_TRUE(f.ok);
      const double sep = detail::estimate_symmetric_separation(
          f.t,
          discrete ? detail::LyapunovOperator::kDiscrete : detail::LyapunovOperator::kContinuous);
      const Eigen::MatrixXd inverse = operator_matrix(f.t, discrete).inverse();
      const double one_norm = inverse.cwiseAbs().colwise().sum().maxCoeff();
      EXPECT_GE(sep * one_norm, 1.0 - 1e-10) << n << discrete;
      EXPECT_LE(sep * one_norm, 3.0) << n << discrete;
      const LyapunovResult r =
          discrete ? solve_discrete_lyapunov(a, Eigen::MatrixXd::Identity(n, n), estimating())
                   : solve_continuous_lyapunov(a, Eigen::MatrixXd::Identity(n, n), estimating());
      ASSERT_TRUE(r.ok()) << r.reason;
      EXPECT_DOUBLE_EQ(r.separation, sep);
      // The 2-norm separation (the smallest singular value of L) is at most the eigenvalue gap,
      // and 1 / est at least it over sqrt(n (n + 1) / 2), est <= ||L^{-1}||_1.
      const double sep_2 = Eigen::JacobiSVD<Eigen::MatrixXd>(operator_matrix(f.t, discrete))
                               .singularValues()
                               .minCoeff();
      EXPECT_LE(sep_2, r.eigenvalue_gap * (1 + 1e-12)) << n << discrete;
      EXPECT_GE(sep * std::sqrt(n * (n + 1) / 2.0), sep_2 * (1 - 1e-12)) << n << discrete;
    }
  }
}

// A = [-1 alpha; 0 -1]: the eigenvalue gap is 2 whatever alpha, but in the coordinates
// (x11, sqrt 2 x12, x22) L = [-2 0 0; sqrt2 alpha -2 0; 0 sqrt2 alpha -2], whose inverse has the
// largest column sum 1/2 + sqrt2 alpha / 4 + alpha^2 / 4 in its first column: the estimate is its
// reciprocal, 3.9e-4 for alpha = 100.
TEST(Separation, JordanLikeBlockIsFarFromItsEigenvalueGap) {
  for (double alpha : {1.0, 10.0, 100.0}) {
    const Eigen::MatrixXd a = (Eigen::MatrixXd(2, 2) << -1, alpha, 0, -1).finished();
    const LyapunovResult r =
        solve_continuous_lyapunov(a, Eigen::MatrixXd::Identity(2, 2), estimating());
    ASSERT_TRUE(r.ok()) << r.reason;
    EXPECT_NEAR(r.eigenvalue_gap, 2.0, 1e-15);
    const double expected = 1.0 / (0.5 + std::sqrt(2.0) * alpha / 4 + alpha * alpha / 4);
    EXPECT_NEAR(r.separation, expected, 1e-12 * expected) << alpha;
  }
}

// The estimator's second operator, the inverse of L's adjoint, through the order-reversed
// transposed Schur form: T Y + Y T^T = C (T Y T^T - Y = C) on Schur forms with 2 x 2 blocks.
TEST(Separation, AdjointSolveInvertsTheAdjointOperator) {
  std::mt19937 rng(59);
  for (int n : {7, 24}) {
    Eigen::MatrixXd a = test::random_matrix(n, n, rng, 1.0 / std::sqrt(n));
    const detail::RealSchurForm f = detail::real_schur(a);
    ASSERT_TRUE(f.ok);
    int pairs = 0;
    for (const auto& block : f.blocks)
      pairs += block.size == 2 ? 1 : 0;
    ASSERT_GT(pairs, 0) << "the test needs 2 x 2 blocks";
    const Eigen::MatrixXd g = test::random_matrix(n, n, rng);
    const Eigen::MatrixXd c = g + g.transpose();
    // Shifted to be stable (continuous) and scaled to be a contraction (discrete): both solvable.
    const Eigen::MatrixXd stable = f.t - 1.5 * Eigen::MatrixXd::Identity(n, n);
    Eigen::MatrixXd y = c;
    detail::solve_adjoint(stable, detail::LyapunovOperator::kContinuous, y);
    EXPECT_LT((stable * y + y * stable.transpose() - c).norm(), 1e-12 * c.norm()) << n;
    const Eigen::MatrixXd contraction = 0.5 * f.t;
    y = c;
    detail::solve_adjoint(contraction, detail::LyapunovOperator::kDiscrete, y);
    EXPECT_LT((contraction * y * contraction.transpose() - y - c).norm(), 1e-12 * c.norm()) << n;
  }
}

TEST(Separation, NotEstimatedUnlessAsked) {
  const Eigen::MatrixXd a = -Eigen::MatrixXd::Identity(3, 3), q = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_TRUE(std::isnan(solve_continuous_lyapunov(a, q).separation));
  EXPECT_TRUE(
      std::isnan(solve_care(a, Eigen::MatrixXd::Identity(3, 1), q, Eigen::MatrixXd::Identity(1, 1))
                     .separation));
}

// Decoupled scalar CAREs rotated by an orthogonal U: A - G X = U diag(-r_i) U^T with
// r_i = sqrt(a_i^2 + g_i q_i), symmetric, so sep = 2 min r_i; n = 8 goes by the Schur method,
// n = 30 by the sign function.
TEST(Separation, CareClosedLoopOfDecoupledEquations) {
  std::mt19937 rng(47);
  std::uniform_real_distribution<double> a_dist(-3.0, 3.0), g_dist(0.2, 2.0), q_dist(0.5, 4.0);
  for (int n : {8, 30}) {
    Eigen::VectorXd a(n), g(n), q(n);
    double smallest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      a[i] = a_dist(rng), g[i] = g_dist(rng), q[i] = q_dist(rng);
      smallest = std::min(smallest, std::sqrt(a[i] * a[i] + g[i] * q[i]));
    }
    const Eigen::MatrixXd u = random_orthogonal(n, rng);
    auto rotated = [&](const Eigen::VectorXd& d) { return rotated_diagonal(u, d); };
    const RiccatiOptions o = estimating_riccati();
    const RiccatiResult r = solve_care_with_g(rotated(a), rotated(g), rotated(q), o);
    ASSERT_TRUE(r.ok()) << r.reason;
    EXPECT_NEAR(r.separation, 2.0 * smallest, 1e-10 * smallest) << n;
  }
}

// Decoupled scalar DAREs rotated by U, with B = I and R = r I: x_i solves
// x^2 + (r - q - a^2 r) x - q r = 0, the closed loop is U diag(a_i r / (r + x_i)) U^T, and
// sep = min_{i <= j} |1 - lambda_i lambda_j|.
TEST(Separation, DareClosedLoopOfDecoupledEquations) {
  std::mt19937 rng(53);
  std::uniform_real_distribution<double> a_dist(-2.0, 2.0), q_dist(0.5, 4.0);
  const double r = 0.7;
  for (int n : {4, 20}) {
    Eigen::VectorXd a(n), q(n), lambda(n);
    for (int i = 0; i < n; ++i) {
      a[i] = a_dist(rng), q[i] = q_dist(rng);
      const double p = r - q[i] - a[i] * a[i] * r;
      const double x = 0.5 * (-p + std::sqrt(p * p + 4.0 * q[i] * r));
      lambda[i] = a[i] * r / (r + x);
    }
    double expected = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j)
        expected = std::min(expected, std::abs(1.0 - lambda[i] * lambda[j]));
    const Eigen::MatrixXd u = random_orthogonal(n, rng);
    auto rotated = [&](const Eigen::VectorXd& d) { return rotated_diagonal(u, d); };
    const RiccatiOptions o = estimating_riccati();
    const RiccatiResult result = solve_dare(rotated(a), Eigen::MatrixXd::Identity(n, n), rotated(q),
                                            r * Eigen::MatrixXd::Identity(n, n), o);
    ASSERT_TRUE(result.ok()) << result.reason;
    EXPECT_NEAR(result.separation, expected, 1e-10 * expected) << n;
  }
}

}  // namespace
}  // namespace afc::design
