// The CARE by the matrix sign function (CareMethod::kSignFunction, and kAuto above n = 16):
// closed forms, agreement with the Schur method, and the refusals and fallbacks.
#include "care_sign.hpp"  // design/src: the iteration itself, with either inverse

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "../random_matrices.hpp"
#include "afc/design/riccati.hpp"

namespace afc::design {
namespace {

RiccatiOptions with_method(CareMethod method) {
  RiccatiOptions o;
  o.care_method = method;
  return o;
}

Eigen::MatrixXd random_orthogonal(Eigen::Index n, std::mt19937& rng) {
  return Eigen::HouseholderQR<Eigen::MatrixXd>(test::random_matrix(n, n, rng)).householderQ();
}

// Decoupled scalar CAREs 2 a x - g x^2 + q = 0 rotated by an orthogonal U: A = U diag(a) U^T,
// G = U diag(g) U^T, Q = U diag(q) U^T. The stabilising root of each is the one with
// a - g x = -sqrt(a^2 + g q) < 0, x = (a + sqrt(a^2 + g q)) / g (x = -q / (2 a) when g = 0), so
// X = U diag(x) U^T. Mixed signs of g make G indefinite (an H-infinity-type equation).
struct RotatedScalarCare {
  Eigen::MatrixXd a, g, q, x;
  double abscissa = -1e300;  // max of -sqrt(a^2 + g q)
};

RotatedScalarCare rotated_scalar_care(int n, std::mt19937& rng, bool indefinite_g) {
  std::uniform_real_distribution<double> a_dist(-3.0, 3.0), g_dist(0.2, 2.0), q_dist(0.5, 4.0);
  Eigen::VectorXd a(n), g(n), q(n), x(n);
  RotatedScalarCare c;
  for (int i = 0; i < n; ++i) {
    a[i] = a_dist(rng);
    q[i] = q_dist(rng);
    g[i] = g_dist(rng);
    // Negative g with a^2 + g q >= a^2 / 2 >= 1/2: the root stays real (a solution exists).
    if (indefinite_g && i % 3 == 0) {
      a[i] = std::copysign(1.0 + std::abs(a[i]), a[i]);
      g[i] = -0.25 * g[i] * a[i] * a[i] / q[i];
    }
    const double root = std::sqrt(a[i] * a[i] + g[i] * q[i]);
    x[i] = (a[i] + root) / g[i];
    c.abscissa = std::max(c.abscissa, -root);
  }
  const Eigen::MatrixXd u = random_orthogonal(n, rng);
  c.a = u * a.asDiagonal() * u.transpose();
  c.g = u * g.asDiagonal() * u.transpose();
  c.q = u * q.asDiagonal() * u.transpose();
  c.x = u * x.asDiagonal() * u.transpose();
  for (Eigen::MatrixXd* m : {&c.g, &c.q, &c.x})
    *m = (0.5 * (*m + m->transpose())).eval();
  return c;
}

// A plant whose leading states form a mode that no input reaches and Q does not weight: those
// rows and columns of `base` are replaced by `mode`, B (drawn here) has zero rows there and Q is
// the identity elsewhere. The Hamiltonian then has the mode's eigenvalues and their mirror
// images.
struct HiddenModePlant {
  Eigen::MatrixXd a, b, q;
};

HiddenModePlant with_hidden_mode(Eigen::MatrixXd base, const Eigen::MatrixXd& mode, int inputs,
                                 std::mt19937& rng) {
  const Eigen::Index n = base.rows(), k = mode.rows();
  base.topRows(k).setZero();
  base.leftCols(k).setZero();
  base.topLeftCorner(k, k) = mode;
  Eigen::MatrixXd b = test::random_matrix(n, inputs, rng);
  b.topRows(k).setZero();
  Eigen::MatrixXd q = Eigen::MatrixXd::Identity(n, n);
  q.topLeftCorner(k, k).setZero();
  return {std::move(base), std::move(b), std::move(q)};
}

TEST(CareSign, RotatedScalarEquationsMatchTheirClosedForm) {
  std::mt19937 rng(41);
  // 150: dormqr's blocked path (its workspace query once ran the routine on a one-element
  // buffer, which only orders above about 139 overflowed).
  for (int n : {17, 24, 40, 70, 150}) {
    for (bool indefinite : {false, true}) {
      const RotatedScalarCare c = rotated_scalar_care(n, rng, indefinite);
      for (CareMethod method : {CareMethod::kSignFunction, CareMethod::kAuto}) {
        const RiccatiResult r = solve_care_with_g(c.a, c.g, c.q, with_method(method));
        ASSERT_TRUE(r.ok()) << "n " << n << ": " << r.reason;
        EXPECT_EQ(r.method, RiccatiMethod::kSignFunction) << r.fallback;
        EXPECT_GT(r.sign_iterations, 0);
        EXPECT_LT((r.x - c.x).norm() / c.x.norm(), 1e-13) << "n " << n;
        EXPECT_LT(r.relative_residual, 1e-15);
        EXPECT_NEAR(r.closed_loop_abscissa, c.abscissa, 1e-10 * std::abs(c.abscissa));
        EXPECT_LT((r.x - r.x.transpose()).norm(), 1e-15 * r.x.norm());
      }
    }
  }
}

TEST(CareSign, AgreesWithTheSchurMethodOnRandomPlants) {
  std::mt19937 rng(7);
  for (int n : {17, 30, 50}) {
    for (int trial = 0; trial < 4; ++trial) {
      // Open-loop unstable plants (abscissa +0.3) with 3 inputs and Q = C^T C of full rank, or
      // of rank 2 (odd trials: the ill-conditioned case where the unrefined sign-function
      // solution had residuals up to 170 times the Schur method's).
      const Eigen::MatrixXd a = test::random_hurwitz(n, rng, -0.3, 1.0 / std::sqrt(n));
      const Eigen::MatrixXd b = test::random_matrix(n, 3, rng);
      const Eigen::MatrixXd c =
          test::random_matrix(trial % 2 == 1 ? 2 : n, n, rng, 1.0 / std::sqrt(n));
      const Eigen::MatrixXd q = c.transpose() * c;
      const Eigen::MatrixXd r = Eigen::MatrixXd::Identity(3, 3);
      const RiccatiResult sign = solve_care(a, b, q, r, with_method(CareMethod::kSignFunction));
      const RiccatiResult schur =
          solve_care(a, b, q, r, with_method(CareMethod::kHamiltonianSchur));
      ASSERT_TRUE(sign.ok()) << sign.reason;
      ASSERT_TRUE(schur.ok()) << schur.reason;
      EXPECT_EQ(schur.method, RiccatiMethod::kHamiltonianSchur);
      EXPECT_EQ(schur.sign_iterations, 0);
      // The stabilising solution is unique: both methods find it, to its conditioning (the
      // rank-2 Q makes X ill-conditioned).
      EXPECT_LT((sign.x - schur.x).norm() / schur.x.norm(), trial % 2 == 1 ? 1e-5 : 1e-9)
          << "n " << n;
      // As accurate as the Schur method (backward error), thanks to its Newton step.
      EXPECT_LE(sign.relative_residual, 10.0 * std::max(schur.relative_residual, 1e-18))
          << "n " << n << " trial " << trial;
      // The reported abscissa is that of A - G X, recomputed here.
      const Eigen::MatrixXd closed_loop = a - b * b.transpose() * sign.x;
      const double abscissa =
          Eigen::EigenSolver<Eigen::MatrixXd>(closed_loop, false).eigenvalues().real().maxCoeff();
      EXPECT_LT(abscissa, 0.0);
      EXPECT_NEAR(sign.closed_loop_abscissa, abscissa, 1e-9 * (1.0 + std::abs(abscissa)));
    }
  }
}

// Random plants (A with entries N(0, 1/n), one or two inputs) and a rank-2 Q = C^T C: X is
// ill-conditioned, and the unrefined sign-function solution had residuals up to 170 times the
// Schur method's. The default (kAuto) must agree with the Schur method on which problems have a
// solution, and its residual must be within 10 times the Schur method's on each; at least 8 of
// the solvable ones must go by the sign function (on the others it falls back, because its
// solution did not stabilise A - G X, and the comparison is then of the Schur method with
// itself).
TEST(CareSign, LowRankWeightsAreAsAccurateAsTheSchurMethod) {
  std::mt19937 rng(99);
  int compared = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int n = 17 + 3 * (trial % 8);
    const Eigen::MatrixXd a = test::random_matrix(n, n, rng, 1.0 / std::sqrt(n));
    const Eigen::MatrixXd b = test::random_matrix(n, 1 + trial % 2, rng);
    const Eigen::MatrixXd c = test::random_matrix(2, n, rng);
    const Eigen::MatrixXd g = b * b.transpose(), q = c.transpose() * c;
    const RiccatiResult sign = solve_care_with_g(a, g, q);
    const RiccatiResult schur =
        solve_care_with_g(a, g, q, with_method(CareMethod::kHamiltonianSchur));
    // Random plants of this kind are often numerically unstabilisable: both must then refuse.
    EXPECT_EQ(sign.ok(), schur.ok())
        << "trial " << trial << ": " << sign.reason << " / " << schur.reason;
    if (!sign.ok() || !schur.ok())
      continue;
    compared += sign.method == RiccatiMethod::kSignFunction ? 1 : 0;
    EXPECT_LE(sign.relative_residual, 10.0 * std::max(schur.relative_residual, 1e-18))
        << "trial " << trial << " n " << n;
  }
  EXPECT_GE(compared, 8);
}

// A 20-state plant whose first mode (eigenvalue +1) no input reaches and Q does not weight: the
// Hamiltonian's stable eigenvector for it is [0; e1], so the stable subspace has a singular
// upper block and no stabilising solution exists.
TEST(CareSign, UncontrollableUnstableModeIsRefusedWithoutTheSchurMethod) {
  std::mt19937 rng(3);
  const int n = 20;
  const auto [a, b, q] = with_hidden_mode(test::random_hurwitz(n, rng, 0.5, 1.0 / std::sqrt(n)),
                                          Eigen::MatrixXd::Constant(1, 1, 1.0), 2, rng);
  for (CareMethod method : {CareMethod::kAuto, CareMethod::kSignFunction}) {
    const RiccatiResult r =
        solve_care(a, b, q, Eigen::MatrixXd::Identity(2, 2), with_method(method));
    EXPECT_EQ(r.status, RiccatiStatus::kNoStabilisingSolution);
    EXPECT_NE(r.reason.find("singular upper block"), std::string::npos) << r.reason;
    EXPECT_EQ(r.method, RiccatiMethod::kSignFunction);
    EXPECT_TRUE(r.x.size() == 0);
  }
  // The Schur method agrees that there is none.
  const RiccatiResult schur = solve_care(a, b, q, Eigen::MatrixXd::Identity(2, 2),
                                         with_method(CareMethod::kHamiltonianSchur));
  EXPECT_EQ(schur.status, RiccatiStatus::kNoStabilisingSolution) << schur.reason;
}

// The refusal above is confirmed by a second sign iteration with LU inverses before it stands
// (Bunch-Kaufman's basis condition numbers scatter in that range): the steps reported are those
// of both iterations, run here directly on the same scaled equation.
TEST(CareSign, SingularBasisRefusalIsConfirmedWithLuInverses) {
  std::mt19937 rng(3);
  const int n = 20;
  const auto [a, b, q] = with_hidden_mode(test::random_hurwitz(n, rng, 0.5, 1.0 / std::sqrt(n)),
                                          Eigen::MatrixXd::Constant(1, 1, 1.0), 2, rng);
  const Eigen::MatrixXd g = b * b.transpose();
  const RiccatiResult r = solve_care_with_g(a, g, q);
  ASSERT_EQ(r.status, RiccatiStatus::kNoStabilisingSolution);
  const double alpha = std::sqrt(q.norm() / g.norm());  // afc's scaling X = alpha X~
  Eigen::MatrixXd x;
  const detail::SignFunctionSolution bunch_kaufman = detail::care_from_sign_function(
      a, alpha * g, q / alpha, 25, detail::SignInverse::kBunchKaufman, x);
  const detail::SignFunctionSolution lu =
      detail::care_from_sign_function(a, alpha * g, q / alpha, 25, detail::SignInverse::kLu, x);
  ASSERT_TRUE(bunch_kaufman.singular_basis && lu.singular_basis);
  EXPECT_EQ(r.sign_iterations, bunch_kaufman.iterations + lu.iterations);
  EXPECT_EQ(r.basis_rcond, lu.basis_rcond);
}

// Both inverses of the sign iteration give the closed-form solution (before any Newton step),
// definite and indefinite G, at orders where LAPACK blocks its factorisations (n = 40, 70).
TEST(CareSign, BothInversesReachTheClosedForm) {
  std::mt19937 rng(37);
  for (int n : {18, 40, 70}) {
    for (bool indefinite : {false, true}) {
      const RotatedScalarCare c = rotated_scalar_care(n, rng, indefinite);
      for (detail::SignInverse kind :
           {detail::SignInverse::kBunchKaufman, detail::SignInverse::kLu}) {
        Eigen::MatrixXd x;
        const detail::SignFunctionSolution s =
            detail::care_from_sign_function(c.a, c.g, c.q, 25, kind, x);
        ASSERT_TRUE(s.ok) << s.why_not;
        EXPECT_LT((x - c.x).norm() / c.x.norm(), 1e-11)
            << "n " << n << (kind == detail::SignInverse::kLu ? " LU" : " Bunch-Kaufman");
        EXPECT_LE(s.iterations, 12);
      }
    }
  }
}

// An undamped, uncontrollable and unweighted oscillator (eigenvalues +-2i) puts Hamiltonian
// eigenvalues on the axis: the sign iteration cannot converge. kAuto hands the problem to the
// Schur method, which reports the axis; kSignFunction reports its own failure.
TEST(CareSign, EigenvaluesOnTheAxisFallBackToTheSchurMethod) {
  std::mt19937 rng(5);
  const int n = 18;
  const auto [a, b, q] =
      with_hidden_mode(test::random_hurwitz(n, rng, 0.5, 1.0 / std::sqrt(n)),
                       (Eigen::MatrixXd(2, 2) << 0, 2, -2, 0).finished(), 2, rng);
  const Eigen::MatrixXd r = Eigen::MatrixXd::Identity(2, 2);
  const RiccatiResult automatic = solve_care(a, b, q, r);
  EXPECT_EQ(automatic.status, RiccatiStatus::kNoStabilisingSolution);
  EXPECT_EQ(automatic.method, RiccatiMethod::kHamiltonianSchur);
  EXPECT_GT(automatic.sign_iterations, 0);
  EXPECT_NE(automatic.reason.find("imaginary axis"), std::string::npos) << automatic.reason;
  const RiccatiResult sign = solve_care(a, b, q, r, with_method(CareMethod::kSignFunction));
  EXPECT_EQ(sign.status, RiccatiStatus::kNoStabilisingSolution);
  EXPECT_NE(sign.reason.find("matrix sign function"), std::string::npos) << sign.reason;
}

// A lightly damped mode (-1e-6 +- 2i) that no input reaches and Q does not weight: a stabilising
// solution exists, but its Hamiltonian pair 1e-6 from the axis makes the sign iteration stall.
// kAuto notices the stall well before the step limit and solves by the Schur method.
TEST(CareSign, StallNearTheAxisHandsOverEarly) {
  std::mt19937 rng(31);
  const int n = 30;
  const auto [a, b, q] =
      with_hidden_mode(test::random_matrix(n, n, rng, 1.0 / std::sqrt(n)),
                       (Eigen::MatrixXd(2, 2) << -1e-6, 2, -2, -1e-6).finished(), 2, rng);
  const RiccatiResult r = solve_care(a, b, q, Eigen::MatrixXd::Identity(2, 2));
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.method, RiccatiMethod::kHamiltonianSchur);
  EXPECT_NE(r.fallback.find("stalls"), std::string::npos) << r.fallback;
  EXPECT_LT(r.sign_iterations, RiccatiOptions{}.max_sign_iterations);
  EXPECT_LT(r.relative_residual, 1e-15);
  EXPECT_NEAR(r.closed_loop_abscissa, -1e-6, 1e-9);  // the untouched mode
  // X is zero on the hidden mode and, on the other states, the solution of the CARE without it;
  // the pair 1e-6 from the axis determines X only to about 1e-9.
  const int k = n - 2;
  const RiccatiResult reduced =
      solve_care(a.bottomRightCorner(k, k), b.bottomRows(k), q.bottomRightCorner(k, k),
                 Eigen::MatrixXd::Identity(2, 2));
  ASSERT_TRUE(reduced.ok()) << reduced.reason;
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(n, n);
  expected.bottomRightCorner(k, k) = reduced.x;
  EXPECT_LT((r.x - expected).norm() / expected.norm(), 1e-8);
}

// Too few sign steps allowed: kAuto falls back to the Schur method, says so in `fallback`, and
// still returns the closed-form solution.
TEST(CareSign, IterationLimitFallsBackToTheSchurMethod) {
  std::mt19937 rng(11);
  const RotatedScalarCare c = rotated_scalar_care(30, rng, false);
  RiccatiOptions o;
  o.max_sign_iterations = 2;
  const RiccatiResult r = solve_care_with_g(c.a, c.g, c.q, o);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.method, RiccatiMethod::kHamiltonianSchur);
  EXPECT_EQ(r.sign_iterations, 2);
  EXPECT_NE(r.fallback.find("did not converge in 2 steps"), std::string::npos) << r.fallback;
  EXPECT_NE(r.fallback.find("Schur method"), std::string::npos) << r.fallback;
  EXPECT_LT((r.x - c.x).norm() / c.x.norm(), 1e-13);
  o.care_method = CareMethod::kSignFunction;
  const RiccatiResult strict = solve_care_with_g(c.a, c.g, c.q, o);
  EXPECT_EQ(strict.status, RiccatiStatus::kNoStabilisingSolution);
  EXPECT_NE(strict.reason.find("did not converge"), std::string::npos) << strict.reason;
}

// G = 0 leaves A^T X + X A + Q = 0: for a Hurwitz A its solution is the Lyapunov equation's;
// Q = 0 with a Hurwitz A gives X = 0. An unstable A with G = 0 has no stabilising solution.
TEST(CareSign, DegenerateWeightsReduceToTheirClosedForms) {
  std::mt19937 rng(23);
  const int n = 24;
  const Eigen::MatrixXd a = test::random_hurwitz(n, rng, 0.4, 1.0 / std::sqrt(n));
  const Eigen::MatrixXd c = test::random_matrix(n, n, rng);
  const Eigen::MatrixXd q = c.transpose() * c, zero = Eigen::MatrixXd::Zero(n, n);
  const LyapunovResult lyapunov = solve_continuous_lyapunov(a, q);
  ASSERT_TRUE(lyapunov.ok()) << lyapunov.reason;
  const RiccatiResult no_input = solve_care_with_g(a, zero, q);
  ASSERT_TRUE(no_input.ok()) << no_input.reason;
  EXPECT_EQ(no_input.method, RiccatiMethod::kSignFunction) << no_input.fallback;
  EXPECT_LT((no_input.x - lyapunov.x).norm() / lyapunov.x.norm(), 1e-12);
  EXPECT_NEAR(no_input.closed_loop_abscissa, lyapunov.spectral_abscissa, 1e-12);

  const Eigen::MatrixXd b = test::random_matrix(n, 2, rng);
  const RiccatiResult no_weight = solve_care_with_g(a, b * b.transpose(), zero);
  ASSERT_TRUE(no_weight.ok()) << no_weight.reason;
  EXPECT_LT(no_weight.x.norm(), 1e-13);

  const Eigen::MatrixXd unstable = a + 0.8 * Eigen::MatrixXd::Identity(n, n);
  const RiccatiResult refused = solve_care_with_g(unstable, zero, q);
  EXPECT_EQ(refused.status, RiccatiStatus::kNoStabilisingSolution) << refused.reason;
}

// The basis condition numbers of the rotated scalar CAREs, where both bases are known: the Schur
// method's orthonormal basis of span [I; X~] has Y1 = (I + X~^2)^{-1/2} V (V orthogonal), so
// kappa_2(Y1)^2 = (1 + max x~^2) / (1 + min x~^2); the sign function's least-squares basis
// [S12; S22 + I] has, mode by mode (sign = H / r, r = sqrt(a^2 + g q)), the singular values
// sqrt((g~ / r)^2 + (1 - a / r)^2). The reported 1-norm values lie within n of 1 / kappa_2.
TEST(CareSign, BasisConditionNumbersMatchTheirClosedForms) {
  std::mt19937 rng(29);
  for (int n : {8, 24}) {
    // g over four decades spreads x over about as many: the bases are ill-conditioned enough
    // (kappa 50-5000) that the bounds discriminate.
    std::uniform_real_distribution<double> a_dist(-3.0, 3.0), log_g(-3.0, 1.0), q_dist(0.5, 4.0);
    Eigen::VectorXd a(n), g(n), q(n);
    for (int i = 0; i < n; ++i)
      a[i] = a_dist(rng), g[i] = std::pow(10.0, log_g(rng)), q[i] = q_dist(rng);
    const Eigen::MatrixXd u = random_orthogonal(n, rng);
    const Eigen::MatrixXd am = u * a.asDiagonal() * u.transpose();
    Eigen::MatrixXd gm = u * g.asDiagonal() * u.transpose(),
                    qm = u * q.asDiagonal() * u.transpose();
    gm = (0.5 * (gm + gm.transpose())).eval();
    qm = (0.5 * (qm + qm.transpose())).eval();
    const double alpha = std::sqrt(qm.norm() / gm.norm());  // afc's scaling X = alpha X~
    double schur_max = 0, schur_min = 1e300, sign_max = 0, sign_min = 1e300;
    for (int i = 0; i < n; ++i) {
      const double r = std::sqrt(a[i] * a[i] + g[i] * q[i]);
      const double x_scaled = (a[i] + r) / g[i] / alpha;
      schur_max = std::max(schur_max, 1 + x_scaled * x_scaled);
      schur_min = std::min(schur_min, 1 + x_scaled * x_scaled);
      const double singular = std::hypot(alpha * g[i] / r, 1 - a[i] / r);
      sign_max = std::max(sign_max, singular);
      sign_min = std::min(sign_min, singular);
    }
    const double schur_kappa = std::sqrt(schur_max / schur_min), sign_kappa = sign_max / sign_min;
    const RiccatiResult schur =
        solve_care_with_g(am, gm, qm, with_method(CareMethod::kHamiltonianSchur));
    const RiccatiResult sign =
        solve_care_with_g(am, gm, qm, with_method(CareMethod::kSignFunction));
    ASSERT_TRUE(schur.ok() && sign.ok()) << schur.reason << sign.reason;
    EXPECT_GT(std::min(schur_kappa, sign_kappa), 5.0 * n) << "the test needs spread bases";
    EXPECT_GE(schur.basis_rcond, 1.0 / (n * schur_kappa)) << n;
    EXPECT_LE(schur.basis_rcond, n / schur_kappa) << n;
    EXPECT_GE(sign.basis_rcond, 1.0 / (n * sign_kappa)) << n;
    EXPECT_LE(sign.basis_rcond, n / sign_kappa) << n;
  }
}

// Up to n = 16 kAuto keeps the small-matrix Schur method; kSignFunction still applies there.
TEST(CareSign, SmallOrdersStayWithTheSchurMethodUnlessAsked) {
  std::mt19937 rng(13);
  const RotatedScalarCare c = rotated_scalar_care(8, rng, true);
  const RiccatiResult automatic = solve_care_with_g(c.a, c.g, c.q);
  ASSERT_TRUE(automatic.ok()) << automatic.reason;
  EXPECT_EQ(automatic.method, RiccatiMethod::kHamiltonianSchur);
  EXPECT_EQ(automatic.sign_iterations, 0);
  const RiccatiResult sign =
      solve_care_with_g(c.a, c.g, c.q, with_method(CareMethod::kSignFunction));
  ASSERT_TRUE(sign.ok()) << sign.reason;
  EXPECT_EQ(sign.method, RiccatiMethod::kSignFunction);
  EXPECT_LT((sign.x - c.x).norm() / c.x.norm(), 1e-13);
  EXPECT_LT((automatic.x - c.x).norm() / c.x.norm(), 1e-13);
}

}  // namespace
}  // namespace afc::design
