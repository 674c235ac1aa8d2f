#include "afc/design/lyapunov.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <random>

#include "../random_matrices.hpp"
#include "afc/runtime/math/companion.hpp"

namespace afc::design {
namespace {

TEST(Lyapunov, Seed000PendulumP) {
  // Lambda = companion(kappa = [1, 2]) = [0 1; -1 -2], Q = diag(10, 10)  =>  P = [15 5; 5 5].
  const Eigen::MatrixXd lambda = runtime::companion_matrix(Eigen::Vector2d(1.0, 2.0));
  const LyapunovResult r = solve_continuous_lyapunov(lambda, 10.0 * Eigen::Matrix2d::Identity());
  ASSERT_TRUE(r.ok()) << r.reason;
  const Eigen::Matrix2d expected = (Eigen::Matrix2d() << 15, 5, 5, 5).finished();
  EXPECT_LT((r.x - expected).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT(r.relative_residual, 1e-15);
  EXPECT_NEAR(r.spectral_abscissa, -1.0, 1e-7);  // double pole: eigenvalues are ill-conditioned
}

TEST(Lyapunov, ComplexPairClosedForm) {
  // A = [0 1; -100 -20] (DEPENDENCIES.md's SLICOT check): X = [2.625 0.005; 0.005 0.02525].
  const Eigen::Matrix2d a = (Eigen::Matrix2d() << 0, 1, -100, -20).finished();
  const LyapunovResult r = solve_continuous_lyapunov(a, Eigen::Matrix2d::Identity());
  ASSERT_TRUE(r.ok());
  const Eigen::Matrix2d expected = (Eigen::Matrix2d() << 2.625, 0.005, 0.005, 0.02525).finished();
  EXPECT_LT((r.x - expected).cwiseAbs().maxCoeff(), 1e-14);
  // A with a genuine complex pair: [-1 2; -3 -1].
  const Eigen::Matrix2d b = (Eigen::Matrix2d() << -1, 2, -3, -1).finished();
  const LyapunovResult rb = solve_continuous_lyapunov(b, Eigen::Matrix2d::Identity());
  ASSERT_TRUE(rb.ok());
  EXPECT_LT(rb.relative_residual, 1e-15);
  EXPECT_NEAR(rb.spectral_abscissa, -1.0, 1e-14);
}

double residual_of_random_problem(int n, unsigned seed) {
  std::mt19937 rng(seed);
  const Eigen::MatrixXd a = test::random_hurwitz(n, rng, 0.5), m = test::random_matrix(n, n, rng);
  const Eigen::MatrixXd q = m * m.transpose() + Eigen::MatrixXd::Identity(n, n);
  const LyapunovResult r = solve_continuous_lyapunov(a, q);
  EXPECT_TRUE(r.ok()) << r.reason;
  EXPECT_LT(r.spectral_abscissa, 0.0);
  EXPECT_EQ(r.x, r.x.transpose());
  // The residual is recomputed here, not taken from the solver.
  return continuous_lyapunov_residual(a, q, r.x);
}

TEST(Lyapunov, RandomStableProblemsHaveTinyRelativeResidual) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    EXPECT_LT(residual_of_random_problem(10, seed), 1e-14) << "n = 10, seed " << seed;
    EXPECT_LT(residual_of_random_problem(50, seed), 1e-14) << "n = 50, seed " << seed;
  }
}

// An upper triangular A is its own Schur form (real_schur skips the factorisation): the solution
// must be the one of the same equation in rotated coordinates, A' = V^T A V, Q' = V^T Q V,
// X = V X' V^T, which goes through the full Schur method.
TEST(Lyapunov, UpperTriangularAAgreesWithItsRotatedEquation) {
  std::mt19937 rng(17);
  for (int n : {3, 12, 40, 60}) {
    Eigen::MatrixXd a = test::random_matrix(n, n, rng, 0.3).triangularView<Eigen::StrictlyUpper>();
    std::uniform_real_distribution<double> diagonal(-2.0, -0.1);
    for (int i = 0; i < n; ++i)
      a(i, i) = diagonal(rng);
    const Eigen::MatrixXd c = test::random_matrix(n, n, rng);
    const Eigen::MatrixXd q = c.transpose() * c;
    const Eigen::MatrixXd v =
        Eigen::HouseholderQR<Eigen::MatrixXd>(test::random_matrix(n, n, rng)).householderQ();
    const Eigen::MatrixXd a_rotated = v.transpose() * a * v;
    const Eigen::MatrixXd q_rotated = (v.transpose() * q * v).eval();
    const Eigen::MatrixXd q_rotated_sym = 0.5 * (q_rotated + q_rotated.transpose());
    for (bool discrete : {false, true}) {
      // Discrete: scale A into the unit disc (spectral radius = max |a_ii| = 0.9 max|a_ii| / 2).
      const double s = discrete ? 0.45 : 1.0;
      const LyapunovResult r =
          discrete ? solve_discrete_lyapunov(s * a, q) : solve_continuous_lyapunov(a, q);
      const LyapunovResult rotated = discrete
                                         ? solve_discrete_lyapunov(s * a_rotated, q_rotated_sym)
                                         : solve_continuous_lyapunov(a_rotated, q_rotated_sym);
      ASSERT_TRUE(r.ok()) << r.reason;
      ASSERT_TRUE(rotated.ok()) << rotated.reason;
      const Eigen::MatrixXd back = v * rotated.x * v.transpose();
      EXPECT_LT((r.x - back).norm() / back.norm(), 1e-11) << "n " << n << " discrete " << discrete;
      EXPECT_LT(r.relative_residual, 1e-15);
      EXPECT_EQ((r.x - r.x.transpose()).norm(), 0.0);
      const double expected_abscissa =
          discrete ? s * a.diagonal().cwiseAbs().maxCoeff() : a.diagonal().maxCoeff();
      EXPECT_DOUBLE_EQ(r.spectral_abscissa, expected_abscissa);
      // The rotated matrix's eigenvalues carry the rounding of a non-normal QR iteration.
      EXPECT_NEAR(r.spectral_abscissa, rotated.spectral_abscissa, 1e-9);
    }
  }
}

TEST(Lyapunov, ReportsSingularAndInvalidProblems) {
  // Eigenvalues +1 and -1 sum to zero: no unique solution.
  const Eigen::Matrix2d saddle = (Eigen::Matrix2d() << 1, 0, 0, -1).finished();
  const LyapunovResult s = solve_continuous_lyapunov(saddle, Eigen::Matrix2d::Identity());
  EXPECT_EQ(s.status, SolveStatus::kSingular);
  EXPECT_EQ(s.x.size(), 0);
  EXPECT_FALSE(s.reason.empty());

  EXPECT_EQ(solve_continuous_lyapunov(Eigen::MatrixXd(2, 3), Eigen::MatrixXd(2, 2)).status,
            SolveStatus::kInvalidInput);
  EXPECT_EQ(solve_continuous_lyapunov(Eigen::Matrix2d::Identity() * -1, Eigen::Matrix3d::Identity())
                .status,
            SolveStatus::kInvalidInput);
  Eigen::Matrix2d bad = -Eigen::Matrix2d::Identity();
  bad(0, 1) = NAN;
  EXPECT_EQ(solve_continuous_lyapunov(bad, Eigen::Matrix2d::Identity()).status,
            SolveStatus::kInvalidInput);
  const Eigen::Matrix2d asymmetric = (Eigen::Matrix2d() << 1, 2, 0, 1).finished();
  EXPECT_EQ(solve_continuous_lyapunov(-Eigen::Matrix2d::Identity(), asymmetric).status,
            SolveStatus::kInvalidInput);
}

TEST(Lyapunov, UnstableButNonsingularStillSolvesAndSaysSo) {
  // Lemma 1 only ties P > 0 to a Hurwitz A; the equation itself is solvable for A = I.
  const LyapunovResult r =
      solve_continuous_lyapunov(Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Identity());
  ASSERT_TRUE(r.ok());
  EXPECT_GT(r.spectral_abscissa, 0.0);
  EXPECT_NEAR(r.x(0, 0), -0.5, 1e-15);
}

}  // namespace
}  // namespace afc::design

namespace afc::design {
namespace {

Eigen::MatrixXd observer_matrix(const Eigen::VectorXd& ko) {
  // A - Ko C^T: shift matrix with -Ko in the first column (specs seed-001 2.4).
  const Eigen::Index n = ko.size();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i)
    a(i, i + 1) = 1.0;
  a.col(0) -= ko;
  return a;
}

// Seed 001 10.1 item 1: exact rational solutions (Q = I) of its Examples 2 and 3.
TEST(LyapunovSeeds, Seed001Examples2And3) {
  struct Case {
    Eigen::Vector2d kc, ko;
    Eigen::Matrix2d pc, po;
  };
  const Case cases[] = {
      {{169, 26},
       {80, 1600},
       (Eigen::Matrix2d() << 87.0 / 26, 1.0 / 338, 1.0 / 338, 85.0 / 4394).finished(),
       (Eigen::Matrix2d() << 1601.0 / 160, -0.5, -0.5, 8001.0 / 256000).finished()},
      {{10000, 200},
       {1100, 302500},
       (Eigen::Matrix2d() << 2001.0 / 80, 1.0 / 20000, 1.0 / 20000, 10001.0 / 4000000).finished(),
       (Eigen::Matrix2d() << 302501.0 / 2200, -0.5, -0.5, 1512501.0 / 665500000).finished()},
  };
  for (const Case& c : cases) {
    const LyapunovResult pc =
        solve_continuous_lyapunov(runtime::companion_matrix(c.kc), Eigen::Matrix2d::Identity());
    const LyapunovResult po =
        solve_continuous_lyapunov(observer_matrix(c.ko), Eigen::Matrix2d::Identity());
    ASSERT_TRUE(pc.ok() && po.ok());
    EXPECT_LT(((pc.x - c.pc).array() / c.pc.array().abs().max(1e-300)).abs().maxCoeff(), 1e-11);
    EXPECT_LT(((po.x - c.po).array() / c.po.array().abs().max(1e-300)).abs().maxCoeff(), 1e-11);
  }
}

// Seed 001 Example 1 (n = 4, Q = 1e-3 I, the gains that reproduce the printed P).
TEST(LyapunovSeeds, Seed001Example1) {
  const Eigen::Vector4d kc(5184, 2448, 433, 34), ko(100, 3750, 62500, 390625);
  const Eigen::Matrix4d q = 1e-3 * Eigen::Matrix4d::Identity();
  const LyapunovResult pc = solve_continuous_lyapunov(runtime::companion_matrix(kc), q);
  const LyapunovResult po = solve_continuous_lyapunov(observer_matrix(ko), q);
  ASSERT_TRUE(pc.ok() && po.ok());
  Eigen::Matrix4d printed_pc;
  printed_pc << 1.3881, 0.6549, 0.0955, 0, 0.6549, 0.3297, 0.0542, 0.0003, 0.0955, 0.0542, 0.0120,
      0.0001, 0, 0.0003, 0.0001, 0;
  EXPECT_LT((pc.x - printed_pc).cwiseAbs().maxCoeff(), 5e-5);  // the paper prints 4 decimals
  // The spec's values, to half a unit of their last printed digit.
  EXPECT_NEAR(po.x(0, 0), 313.511725, 5e-7);
  EXPECT_NEAR(po.x(1, 1), 0.50471375, 5e-9);
  EXPECT_NEAR(po.x(0, 2), -0.50471375, 5e-9);
  EXPECT_NEAR(po.x(2, 2), 0.0039625, 5e-8);
  EXPECT_NEAR(po.x(0, 1), -0.5e-3, 1e-12);  // P12 = -q/2 for Qo = qI
  EXPECT_NEAR(po.x(0, 3), 0.5e-3, 1e-12);   // P14 = +q/2
}

// Seed 003 3.5: Lambda_c5 = [-15 -75 -125; 1 0 0; 0 1 0], Q = I, exact P_c5.
TEST(LyapunovSeeds, Seed003ConsistentP) {
  Eigen::Matrix3d lambda;
  lambda << -15, -75, -125, 1, 0, 0, 0, 1, 0;
  const LyapunovResult r = solve_continuous_lyapunov(lambda, Eigen::Matrix3d::Identity());
  ASSERT_TRUE(r.ok());
  Eigen::Matrix3d expected;
  expected << 1903.0 / 50000, 709.0 / 10000, 1.0 / 250, 709.0 / 10000, 1957.0 / 500, 1927.0 / 400,
      1.0 / 250, 1927.0 / 400, 733.0 / 80;
  EXPECT_LT((r.x - expected).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_NEAR(r.spectral_abscissa, -5.0, 1e-4);  // triple pole at -5 (eigenvalues ill-conditioned)
}

}  // namespace
}  // namespace afc::design

namespace afc::design {
namespace {

TEST(DiscreteLyapunov, DiagonalClosedForm) {
  // A = diag(a): X_ij = Q_ij / (1 - a_i a_j).
  const Eigen::Vector3d a(0.5, -0.9, 0.2);
  Eigen::Matrix3d q;
  q << 2, 0.3, -0.1, 0.3, 1, 0.2, -0.1, 0.2, 3;
  const LyapunovResult r = solve_discrete_lyapunov(a.asDiagonal(), q);
  ASSERT_TRUE(r.ok()) << r.reason;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(r.x(i, j), q(i, j) / (1 - a[i] * a[j]), 1e-14);
  EXPECT_NEAR(r.spectral_abscissa, 0.9, 1e-15);
}

TEST(DiscreteLyapunov, RandomSchurStableProblems) {
  for (int n : {2, 10, 50}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      std::mt19937 rng(seed);
      Eigen::MatrixXd a = test::random_matrix(n, n, rng);
      const Eigen::MatrixXd m = test::random_matrix(n, n, rng);
      const double radius =
          Eigen::EigenSolver<Eigen::MatrixXd>(a).eigenvalues().cwiseAbs().maxCoeff();
      a *= 0.95 / radius;
      const Eigen::MatrixXd q = m * m.transpose() + Eigen::MatrixXd::Identity(n, n);
      const LyapunovResult r = solve_discrete_lyapunov(a, q);
      ASSERT_TRUE(r.ok()) << r.reason;
      EXPECT_LT(discrete_lyapunov_residual(a, q, r.x), 1e-14) << "n = " << n;
      EXPECT_NEAR(r.spectral_abscissa, 0.95, 1e-10);
      // Schur stable and Q > 0 give X > 0 (discrete Lyapunov theorem).
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(r.x).eigenvalues().minCoeff(), 0.0);
    }
  }
}

TEST(DiscreteLyapunov, ReportsSingularProblems) {
  Eigen::Matrix2d a;
  a << 2.0, 0.0, 0.0, 0.5;  // 2 * 0.5 = 1
  const LyapunovResult r = solve_discrete_lyapunov(a, Eigen::Matrix2d::Identity());
  EXPECT_EQ(r.status, SolveStatus::kSingular);
  EXPECT_EQ(r.x.size(), 0);
}

}  // namespace
}  // namespace afc::design

namespace afc::design {
namespace {

TEST(Sylvester, DiagonalClosedFormAndRandomProblems) {
  // A = diag(a), B = diag(b): X_ij = C_ij / (a_i + b_j).
  const Eigen::Vector3d a(1.0, -2.0, 0.5);
  const Eigen::Vector2d b(3.0, 0.25);
  Eigen::MatrixXd c(3, 2);
  c << 1, 2, 3, 4, 5, 6;
  const LyapunovResult r = solve_sylvester(a.asDiagonal(), b.asDiagonal(), c);
  ASSERT_TRUE(r.ok()) << r.reason;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j)
      EXPECT_NEAR(r.x(i, j), c(i, j) / (a[i] + b[j]), 1e-14);
  for (int n : {5, 20, 60}) {
    std::mt19937 rng(static_cast<unsigned>(n));
    const Eigen::MatrixXd aa = test::random_hurwitz(n, rng, 0.5),
                          bb = test::random_hurwitz(n / 2 + 1, rng, 0.5);
    const Eigen::MatrixXd cc = test::random_matrix(n, n / 2 + 1, rng);
    const LyapunovResult s = solve_sylvester(aa, bb, cc);
    ASSERT_TRUE(s.ok()) << s.reason;
    EXPECT_LT(sylvester_residual(aa, bb, cc, s.x), 1e-14) << n;
  }
}

TEST(Sylvester, AgreesWithLyapunovAndReportsSingularity) {
  std::mt19937 rng(3);
  const Eigen::MatrixXd a = test::random_hurwitz(8, rng, 0.5), m = test::random_matrix(8, 8, rng);
  const Eigen::MatrixXd q = m * m.transpose();
  const LyapunovResult lyap = solve_continuous_lyapunov(a, q);
  const LyapunovResult syl = solve_sylvester(a.transpose(), a, -q);  // A^T X + X A = -Q
  ASSERT_TRUE(lyap.ok() && syl.ok());
  EXPECT_LT((lyap.x - syl.x).norm() / lyap.x.norm(), 1e-13);
  const LyapunovResult singular = solve_sylvester(
      Eigen::Matrix2d::Identity(), -Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Ones());
  EXPECT_EQ(singular.status, SolveStatus::kSingular);
  EXPECT_EQ(solve_sylvester(Eigen::Matrix2d::Identity(), Eigen::Matrix3d::Identity(),
                            Eigen::Matrix2d::Ones())
                .status,
            SolveStatus::kInvalidInput);
}

}  // namespace
}  // namespace afc::design
