#include "afc/design/riccati.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "../random_matrices.hpp"

namespace afc::design {
namespace {

// The SLICOT SB02MD / Octave values of ../shared/DEPENDENCIES.md: A = [0 1; -100 -20], B = [0; 1].
TEST(Care, MatchesSlicotOnTheDependencyCheck) {
  const Eigen::Matrix2d a = (Eigen::Matrix2d() << 0, 1, -100, -20).finished();
  const Eigen::Vector2d b(0, 1);
  const RiccatiResult r =
      solve_care(a, b, Eigen::Matrix2d::Identity(), Eigen::MatrixXd::Identity(1, 1));
  ASSERT_TRUE(r.ok()) << r.reason;
  const Eigen::Matrix2d slicot =
      (Eigen::Matrix2d() << 2.62353115, 0.00499988, 0.00499988, 0.02523407).finished();
  EXPECT_LT((r.x - slicot).cwiseAbs().maxCoeff(), 5e-9);  // SLICOT's printed 8 decimals
  EXPECT_LT(r.relative_residual, 1e-15);
  const Eigen::MatrixXd k = lqr_gain(b, Eigen::MatrixXd::Identity(1, 1), r.x);
  EXPECT_NEAR(k(0, 0), 0.00499988, 5e-9);
  EXPECT_NEAR(k(0, 1), 0.02523407, 5e-9);
}

TEST(Care, ScalarClosedForm) {
  // 2 a x - x^2 b^2 / r + q = 0, stabilising root x = r (a + sqrt(a^2 + b^2 q / r)) / b^2.
  for (double a : {-2.0, 0.0, 3.0}) {
    const double b = 0.7, q = 2.0, rr = 0.5;
    const RiccatiResult r =
        solve_care(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                   Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, rr));
    ASSERT_TRUE(r.ok()) << r.reason;
    EXPECT_NEAR(r.x(0, 0), rr * (a + std::sqrt(a * a + b * b * q / rr)) / (b * b), 1e-13);
    EXPECT_LT(r.closed_loop_abscissa, 0.0);
  }
}

TEST(Care, Seed003CrossCheckWithIdentityG) {
  // specs seed-003 3.4: A = F0, G = I, Q = I.
  Eigen::Matrix3d f0;
  f0 << 1024, 64, 0, -1, 0, 0, 0, 0, 1;
  const RiccatiResult r =
      solve_care_with_g(f0, Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity());
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_NEAR(r.x(0, 0), 2039.9229, 5e-5);
  EXPECT_NEAR(r.x(0, 1), 127.36921, 5e-6);
  EXPECT_NEAR(r.x(1, 1), 9.0190395, 5e-8);
  EXPECT_NEAR(r.x(2, 2), 1.0 + std::sqrt(2.0), 1e-13);
  EXPECT_NEAR(r.x(0, 2), 0.0, 1e-12);
}

TEST(Care, RandomProblemsAreSolvedToRoundOff) {
  for (int n : {2, 10, 50}) {
    std::mt19937 rng(static_cast<unsigned>(n));
    // Spectral radius about 1 and three inputs: well-conditioned problems (a random 50-state system
    // with two inputs is nearly uncontrollable, and its X is ill-determined in any solver).
    const double scale = 1.0 / std::sqrt(n);
    const Eigen::MatrixXd a = test::random_matrix(n, n, rng, scale),
                          c = test::random_matrix(n, n, rng, scale),
                          b = test::random_matrix(n, 3, rng);
    const Eigen::MatrixXd q = c.transpose() * c;
    const RiccatiResult r = solve_care(a, b, q, Eigen::Matrix3d::Identity());
    ASSERT_TRUE(r.ok()) << r.reason;
    const Eigen::MatrixXd g = b * b.transpose();
    EXPECT_LT(care_residual(a, g, q, r.x), 1e-13) << n;
    EXPECT_LT(Eigen::EigenSolver<Eigen::MatrixXd>(a - g * r.x).eigenvalues().real().maxCoeff(),
              0.0);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(r.x).eigenvalues().minCoeff(), 0.0);
  }
}

// A lightly damped, controllable oscillator with a tiny Q: the Hamiltonian's eigenvalues lie within
// 1e-10 ||H|| of the axis, yet a stabilising solution exists (as in CAREX 2.8, which SLICOT
// solves). It is returned, verified, with a warning.
TEST(Care, NearAxisSpectraAreSolvedAndFlagged) {
  const Eigen::Matrix2d a = (Eigen::Matrix2d() << 0, 1, -1, 0).finished();
  const Eigen::Vector2d b(0, 1);
  const Eigen::Matrix2d q = 1e-22 * Eigen::Matrix2d::Identity();
  const RiccatiResult r = solve_care(a, b, q, Eigen::MatrixXd::Ones(1, 1));
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_NE(r.reason.find("warning"), std::string::npos) << r.reason;
  const Eigen::Matrix2d g = b * b.transpose();
  EXPECT_LT(care_residual(a, g, q, r.x), 1e-8);
  EXPECT_LT(Eigen::EigenSolver<Eigen::MatrixXd>(a - g * r.x).eigenvalues().real().maxCoeff(), 0.0);
  // Small-q asymptotics of this LQR problem: closed-loop poles at -sqrt(q / 2) +- i.
  EXPECT_NEAR(r.closed_loop_abscissa, -std::sqrt(0.5e-22), 0.01 * std::sqrt(0.5e-22));
}

TEST(Care, CloseMirroredPairsAboveTheSmallMatrixOrder) {
  // A lightly damped oscillator inside a 20-state plant: the Hamiltonian (order 40) goes to
  // LAPACK's Schur form and the windowed reordering, which must swap the stable pair about
  // -2e-8 +- i past its mirror image 4e-8 away (an ill-conditioned block swap). With a weight
  // much smaller than this one the pair is closer to the axis than the Schur form resolves
  // (about 1e-16 ||H||), and whether the split succeeds is a matter of rounding in any method.
  std::mt19937 rng(31);
  const int n = 20;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  a.topLeftCorner(2, 2) << 0, 1, -1, 0;
  a.bottomRightCorner(n - 2, n - 2) = afc::test::random_hurwitz(n - 2, rng, 0.5, 0.3);
  Eigen::MatrixXd b = afc::test::random_matrix(n, 2, rng);
  b.topRows(2) << 0, 0, 1, 0;
  Eigen::MatrixXd q = Eigen::MatrixXd::Identity(n, n);
  q.topLeftCorner(2, 2) *= 1e-14;
  const RiccatiResult r = solve_care(a, b, q, Eigen::MatrixXd::Identity(2, 2));
  ASSERT_TRUE(r.ok()) << r.reason;
  const Eigen::MatrixXd g = b * b.transpose();
  EXPECT_LT(care_residual(a, g, q, r.x), 1e-12);
  const double abscissa =
      Eigen::EigenSolver<Eigen::MatrixXd>(a - g * r.x).eigenvalues().real().maxCoeff();
  EXPECT_LT(abscissa, 0.0);
  EXPECT_GT(abscissa, -1e-6);  // the oscillator's pair stays close to the axis
}

TEST(Care, ReportsMissingSolutionsAndBadInput) {
  // An undamped oscillator that nothing can reach, with Q = 0: eigenvalues +-i stay on the axis.
  const Eigen::Matrix2d osc = (Eigen::Matrix2d() << 0, 1, -1, 0).finished();
  const RiccatiResult r = solve_care(osc, Eigen::Vector2d::Zero(), Eigen::Matrix2d::Zero(),
                                     Eigen::MatrixXd::Ones(1, 1));
  EXPECT_EQ(r.status, RiccatiStatus::kNoStabilisingSolution);
  EXPECT_NE(r.reason.find("imaginary axis"), std::string::npos) << r.reason;
  EXPECT_EQ(r.x.size(), 0);
  // An unstable mode the input cannot reach.
  const RiccatiResult u = solve_care(Eigen::Vector2d(1.0, -1.0).asDiagonal(), Eigen::Vector2d(0, 1),
                                     Eigen::Matrix2d::Identity(), Eigen::MatrixXd::Ones(1, 1));
  EXPECT_EQ(u.status, RiccatiStatus::kNoStabilisingSolution) << u.reason;
  EXPECT_EQ(solve_care(osc, Eigen::Vector2d(0, 1), Eigen::Matrix2d::Identity(),
                       -Eigen::MatrixXd::Ones(1, 1))
                .reason,
            "R must be positive definite");
  EXPECT_EQ(solve_care(osc, Eigen::Vector3d(0, 1, 0), Eigen::Matrix2d::Identity(),
                       Eigen::MatrixXd::Ones(1, 1))
                .status,
            RiccatiStatus::kInvalidInput);
}

TEST(Dare, ScalarClosedForm) {
  // b^2 x^2 - (a^2 r - r + q b^2) x - q r = 0, positive root.
  for (double a : {0.5, 1.0, 1.8}) {
    const double b = 0.6, q = 1.5, rr = 0.4;
    const RiccatiResult r =
        solve_dare(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                   Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, rr));
    ASSERT_TRUE(r.ok()) << r.reason;
    const double p = a * a * rr - rr + q * b * b;
    EXPECT_NEAR(r.x(0, 0), (p + std::sqrt(p * p + 4 * b * b * q * rr)) / (2 * b * b), 1e-12);
    EXPECT_LT(r.closed_loop_abscissa, 1.0);
  }
}

TEST(Dare, RandomProblemsAreSolvedToRoundOff) {
  for (int n : {2, 10, 30}) {
    std::mt19937 rng(static_cast<unsigned>(100 + n));
    const Eigen::MatrixXd a = test::random_matrix(n, n, rng, 1.0 / std::sqrt(n)),
                          b = test::random_matrix(n, 2, rng);
    const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(n, n), rr = Eigen::Matrix2d::Identity();
    const RiccatiResult r = solve_dare(a, b, q, rr);
    ASSERT_TRUE(r.ok()) << r.reason;
    EXPECT_LT(dare_residual(a, b, q, rr, r.x), 1e-13) << n;
    EXPECT_LT(r.closed_loop_abscissa, 1.0);
  }
}

TEST(Care, SchurFormNewtonStepOnlyLowersTheResidual) {
  // Newton steps start from the Hamiltonian's Schur form; forcing them (threshold 0) must keep
  // the Schur solution (to round-off) and never raise its residual.
  for (int n : {3, 12, 40}) {
    std::mt19937 rng(static_cast<unsigned>(300 + n));
    // Well conditioned (inputs on about half the states, Q > I): X is determined to round-off.
    const int inputs = n / 2 + 1;
    const Eigen::MatrixXd a = test::random_matrix(n, n, rng, 1.0 / std::sqrt(n)),
                          b = test::random_matrix(n, inputs, rng),
                          c = test::random_matrix(n, n, rng, 1.0 / std::sqrt(n));
    const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(n, n) + c.transpose() * c,
                          rr = Eigen::MatrixXd::Identity(inputs, inputs);
    RiccatiOptions schur_only, always;
    schur_only.refinement_threshold = 1.0;
    always.refinement_threshold = 0.0;
    // The Schur method at every order (kAuto would take the sign function at n = 40).
    schur_only.care_method = always.care_method = CareMethod::kHamiltonianSchur;
    const RiccatiResult plain = solve_care(a, b, q, rr, schur_only),
                        refined = solve_care(a, b, q, rr, always);
    ASSERT_TRUE(plain.ok() && refined.ok()) << plain.reason << refined.reason;
    EXPECT_EQ(plain.newton_steps, 0);
    EXPECT_LE(refined.relative_residual, plain.relative_residual) << n;
    EXPECT_LT(refined.relative_residual, 1e-15) << n;
    EXPECT_LT((refined.x - plain.x).norm(), 1e-12 * plain.x.norm()) << n;
  }
}

TEST(Dare, DoublingAgreesWithTheGeneralisedSchurMethod) {
  // n = 1..4 run the fixed-order loops, 6 and 10 Eigen's LU, 40 LAPACK's.
  for (int n : {1, 2, 3, 4, 6, 10, 40}) {
    std::mt19937 rng(static_cast<unsigned>(200 + n));
    const Eigen::MatrixXd a = test::random_matrix(n, n, rng, 1.2 / std::sqrt(n)),
                          b = test::random_matrix(n, 3, rng), c = test::random_matrix(n, n, rng);
    const Eigen::MatrixXd q = c.transpose() * c, rr = Eigen::Matrix3d::Identity();
    RiccatiOptions doubling, qz;
    doubling.dare_method = DareMethod::kDoubling;
    qz.dare_method = DareMethod::kGeneralisedSchur;
    const RiccatiResult x_sda = solve_dare(a, b, q, rr, doubling),
                        x_qz = solve_dare(a, b, q, rr, qz);
    ASSERT_TRUE(x_sda.ok()) << x_sda.reason;
    ASSERT_TRUE(x_qz.ok()) << x_qz.reason;
    // Doubling forms no subspace basis; QZ reports its Y1's reciprocal condition number.
    EXPECT_TRUE(std::isnan(x_sda.basis_rcond));
    EXPECT_GT(x_qz.basis_rcond, 1e-14);
    EXPECT_LE(x_qz.basis_rcond, 1.0);
    EXPECT_EQ(x_sda.method, RiccatiMethod::kDoubling);
    EXPECT_EQ(x_qz.method, RiccatiMethod::kGeneralisedSchur);
    EXPECT_GT(x_sda.doubling_steps, 0);
    EXPECT_TRUE(x_sda.fallback.empty() && x_qz.fallback.empty()) << x_sda.fallback;
    EXPECT_LT((x_sda.x - x_qz.x).norm(), 1e-12 * x_qz.x.norm()) << n;
    EXPECT_LT(dare_residual(a, b, q, rr, x_sda.x), 1e-14) << n;
    EXPECT_NEAR(x_sda.closed_loop_abscissa, x_qz.closed_loop_abscissa, 1e-10) << n;
  }
}

TEST(Dare, RefinementToTheEndKeepsTheSolution) {
  // refinement_threshold = 0: Newton-Hewer steps (Stein equation by squared Smith, Schur form as
  // fallback) run while the residual falls; X stays the stabilising solution QZ finds.
  for (int n : {2, 5}) {
    std::mt19937 rng(static_cast<unsigned>(300 + n));
    const Eigen::MatrixXd a = test::random_matrix(n, n, rng, 1.1 / std::sqrt(n)),
                          b = test::random_matrix(n, 2, rng);
    const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(n, n), rr = Eigen::Matrix2d::Identity();
    RiccatiOptions always, qz;
    always.refinement_threshold = 0.0;
    qz.dare_method = DareMethod::kGeneralisedSchur;
    const RiccatiResult refined = solve_dare(a, b, q, rr, always),
                        reference = solve_dare(a, b, q, rr, qz);
    ASSERT_TRUE(refined.ok() && reference.ok()) << refined.reason << reference.reason;
    EXPECT_LT(refined.relative_residual, 1e-15) << n;
    EXPECT_NEAR(refined.relative_residual, dare_residual(a, b, q, rr, refined.x), 1e-30) << n;
    EXPECT_LT((refined.x - reference.x).norm(), 1e-12 * reference.x.norm()) << n;
    EXPECT_LT(refined.closed_loop_abscissa, 1.0);
  }
}

TEST(Dare, SingularAIsSolved) {
  // A = [0 1; 0 0] (nilpotent, singular: the symplectic-matrix Schur method needs A^{-1}),
  // B = [0; 1], Q = I, R = 1. The DARE reduces to x11 = 1, x12 = 0, x22 = 1 + x11 = 2:
  // A^T X A = [0 0; 0 x11] and A^T X B = [0; x12] = 0 make the feedback term vanish.
  const Eigen::Matrix2d a = (Eigen::Matrix2d() << 0, 1, 0, 0).finished();
  const Eigen::Vector2d b(0, 1);
  for (const DareMethod method : {DareMethod::kAuto, DareMethod::kGeneralisedSchur}) {
    RiccatiOptions options;
    options.dare_method = method;
    const RiccatiResult r =
        solve_dare(a, b, Eigen::Matrix2d::Identity(), Eigen::MatrixXd::Ones(1, 1), options);
    ASSERT_TRUE(r.ok()) << r.reason;
    EXPECT_LT((r.x - (Eigen::Matrix2d() << 1, 0, 0, 2).finished()).norm(), 1e-14);
    EXPECT_LT(r.closed_loop_abscissa, 1.0);
  }
}

TEST(Dare, FallsBackToQzWhenDoublingStops) {
  std::mt19937 rng(77);
  const Eigen::MatrixXd a = test::random_matrix(6, 6, rng, 0.6), b = test::random_matrix(6, 2, rng);
  const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(6, 6), rr = Eigen::Matrix2d::Identity();
  RiccatiOptions one_step;
  one_step.max_doubling_steps = 1;  // too few to converge
  const RiccatiResult r = solve_dare(a, b, q, rr, one_step);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.method, RiccatiMethod::kGeneralisedSchur);
  EXPECT_EQ(r.doubling_steps, 1);
  EXPECT_NE(r.fallback.find("did not converge"), std::string::npos) << r.fallback;
  EXPECT_LT(dare_residual(a, b, q, rr, r.x), 1e-14);
  // Doubling alone reports that it stopped instead of returning its unconverged iterate.
  one_step.dare_method = DareMethod::kDoubling;
  const RiccatiResult alone = solve_dare(a, b, q, rr, one_step);
  EXPECT_EQ(alone.status, RiccatiStatus::kNoStabilisingSolution);
  EXPECT_TRUE(alone.x.size() == 0);
  EXPECT_NE(alone.reason.find("did not converge"), std::string::npos) << alone.reason;
}

TEST(Dare, NoStabilisingSolutionIsReportedByBothMethods) {
  // A = 1 with B = 0: the unit-circle eigenvalue cannot be moved.
  const RiccatiResult r = solve_dare(Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1),
                                     Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1));
  EXPECT_EQ(r.status, RiccatiStatus::kNoStabilisingSolution);
  EXPECT_EQ(r.x.size(), 0);
  EXPECT_NE(r.reason.find("doubling"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace afc::design
