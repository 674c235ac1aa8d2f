#include "afc/design/lyapunov.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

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
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(n, n), m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      a(i, j) = normal(rng), m(i, j) = normal(rng);
  // Shift to make A stable (and non-normal, with complex eigenvalues).
  const double abscissa = Eigen::EigenSolver<Eigen::MatrixXd>(a).eigenvalues().real().maxCoeff();
  a -= (abscissa + 0.5) * Eigen::MatrixXd::Identity(n, n);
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
