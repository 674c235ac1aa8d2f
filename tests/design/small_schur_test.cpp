// The small-matrix real Schur form (design/src/small_schur.hpp) checked by its defining
// properties: A = U T U^T to rounding, U orthogonal, T quasi-triangular in LAPACK's standardised
// form, the eigenvalues those of Eigen's independent eigenvalue solver, and with stable_first the
// eigenvalues with negative real part leading.
#include "small_schur.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "random_matrices.hpp"

namespace {

using afc::design::detail::kSmallSchurMaxOrder;

// Many trials at the papers' orders, fewer above (where each costs more and adds less).
int trials_at(int order) {
  return order <= 8 ? 40 : 6;
}
using afc::design::detail::small_real_schur;
using Eigen::MatrixXd;

struct Schur {
  bool ok = false;
  MatrixXd t, u;
  std::vector<std::complex<double>> eigenvalues;
  int stable = -1;
};

Schur schur(const MatrixXd& a, bool stable_first, bool vectors = true) {
  const int m = static_cast<int>(a.rows());
  Schur s;
  s.t = a;
  s.u.resize(m, m);
  std::vector<double> wr(m), wi(m);
  s.ok = small_real_schur(m, s.t.data(), vectors ? s.u.data() : nullptr, wr.data(), wi.data(),
                          stable_first, &s.stable);
  for (int i = 0; i < m; ++i)
    s.eigenvalues.emplace_back(wr[i], wi[i]);
  return s;
}

// The two spectra agree as multisets to `tolerance` (greedy matching of nearest neighbours).
void expect_same_spectrum(std::vector<std::complex<double>> ours, const Eigen::VectorXcd& theirs,
                          double tolerance) {
  ASSERT_EQ(ours.size(), static_cast<std::size_t>(theirs.size()));
  for (Eigen::Index k = 0; k < theirs.size(); ++k) {
    auto nearest = std::min_element(ours.begin(), ours.end(), [&](const auto& x, const auto& y) {
      return std::abs(x - theirs[k]) < std::abs(y - theirs[k]);
    });
    EXPECT_LE(std::abs(*nearest - theirs[k]), tolerance) << "eigenvalue " << theirs[k];
    ours.erase(nearest);
  }
}

// T quasi-upper-triangular with standardised 2 x 2 blocks (equal diagonal, b c < 0) and exact
// zeros below the blocks; the eigenvalues reported in block order.
void expect_standard_form(const Schur& s) {
  const Eigen::Index m = s.t.rows();
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = j + 2; i < m; ++i)
      EXPECT_EQ(s.t(i, j), 0.0) << i << "," << j;
  for (Eigen::Index i = 0; i < m;) {
    if (i + 1 < m && s.t(i + 1, i) != 0.0) {
      EXPECT_EQ(s.t(i, i), s.t(i + 1, i + 1));
      EXPECT_LT(s.t(i, i + 1) * s.t(i + 1, i), 0.0);
      if (i + 2 < m) {
        EXPECT_EQ(s.t(i + 2, i + 1), 0.0);
      }
      EXPECT_EQ(s.eigenvalues[i].real(), s.t(i, i));
      EXPECT_GT(s.eigenvalues[i].imag(), 0.0);
      EXPECT_EQ(s.eigenvalues[i + 1], std::conj(s.eigenvalues[i]));
      i += 2;
    } else {
      EXPECT_EQ(s.eigenvalues[i], std::complex<double>(s.t(i, i), 0.0));
      i += 1;
    }
  }
}

void expect_schur_of(const MatrixXd& a, const Schur& s) {
  const Eigen::Index m = a.rows();
  const double eps = std::numeric_limits<double>::epsilon();
  const double scale = std::max(a.norm(), 1e-300);
  EXPECT_LE((s.u * s.t * s.u.transpose() - a).norm(), 20.0 * m * eps * scale);
  EXPECT_LE((s.u.transpose() * s.u - MatrixXd::Identity(m, m)).norm(), 20.0 * m * eps);
  expect_standard_form(s);
  // Eigenvalues to the accuracy the conditioning allows: these random matrices are far from
  // defective, so 1e-9 relative is a loose bound that still catches a wrong block.
  expect_same_spectrum(s.eigenvalues, Eigen::EigenSolver<MatrixXd>(a, false).eigenvalues(),
                       1e-9 * scale);
}

TEST(SmallSchur, RandomMatricesOfEveryOrderFactorExactly) {
  std::mt19937 rng(11);
  for (int m = 1; m <= kSmallSchurMaxOrder; ++m) {
    for (int trial = 0; trial < trials_at(m); ++trial) {
      SCOPED_TRACE("order " + std::to_string(m) + " trial " + std::to_string(trial));
      const MatrixXd a = afc::test::random_matrix(m, m, rng, trial % 2 ? 1.0 : 1e3);
      const Schur s = schur(a, false);
      ASSERT_TRUE(s.ok);
      expect_schur_of(a, s);
    }
  }
}

TEST(SmallSchur, StableFirstOrdersHamiltoniansLikeTheCareNeedsThem) {
  // H = [A -G; -Q -A^T] with G, Q >= 0 from a stabilisable, detectable pair: n stable and n
  // unstable eigenvalues, mirrored in the imaginary axis.
  std::mt19937 rng(12);
  for (int n = 1; n <= kSmallSchurMaxOrder / 2; ++n) {
    for (int trial = 0; trial < trials_at(2 * n); ++trial) {
      SCOPED_TRACE("n " + std::to_string(n) + " trial " + std::to_string(trial));
      const MatrixXd a = afc::test::random_matrix(n, n, rng);
      const MatrixXd b = afc::test::random_matrix(n, n, rng);
      const MatrixXd c = afc::test::random_matrix(n, n, rng);
      MatrixXd h(2 * n, 2 * n);
      h << a, -b * b.transpose(), -c.transpose() * c, -a.transpose();
      const Schur s = schur(h, true);
      ASSERT_TRUE(s.ok);
      expect_schur_of(h, s);
      EXPECT_EQ(s.stable, n);
      for (int i = 0; i < 2 * n; ++i)
        EXPECT_EQ(s.eigenvalues[i].real() < 0.0, i < n) << s.eigenvalues[i];
    }
  }
}

TEST(SmallSchur, StableFirstKeepsEveryMixOfBlocks) {
  // Random matrices with a random number of stable eigenvalues, real and complex, in random
  // positions: the ordering must move 1 x 1 and 2 x 2 blocks past each other in all four ways.
  std::mt19937 rng(13);
  for (int m = 2; m <= kSmallSchurMaxOrder; ++m) {
    for (int trial = 0; trial < trials_at(m); ++trial) {
      SCOPED_TRACE("order " + std::to_string(m) + " trial " + std::to_string(trial));
      const MatrixXd a = afc::test::random_matrix(m, m, rng);
      const Schur s = schur(a, true);
      ASSERT_TRUE(s.ok);
      expect_schur_of(a, s);
      const Eigen::VectorXcd reference = Eigen::EigenSolver<MatrixXd>(a, false).eigenvalues();
      const int stable = static_cast<int>((reference.real().array() < 0.0).count());
      EXPECT_EQ(s.stable, stable);
      for (int i = 0; i < m; ++i)
        EXPECT_EQ(s.eigenvalues[i].real() < 0.0, i < stable) << s.eigenvalues[i];
    }
  }
}

TEST(SmallSchur, EigenvaluesWithoutVectorsMatch) {
  std::mt19937 rng(14);
  for (int m = 1; m <= kSmallSchurMaxOrder; ++m) {
    const MatrixXd a = afc::test::random_matrix(m, m, rng);
    const Schur s = schur(a, false, false);
    ASSERT_TRUE(s.ok);
    expect_same_spectrum(s.eigenvalues, Eigen::EigenSolver<MatrixXd>(a, false).eigenvalues(),
                         1e-9 * a.norm());
  }
}

TEST(SmallSchur, StructuredMatrices) {
  // Already triangular, zero, a rotation (exact complex pair), a Jordan block (defective: the
  // eigenvalues are accurate only to about sqrt(eps)), a companion matrix with known roots
  // 1, 2, 3, 4, and a permutation (eigenvalues on the unit circle).
  MatrixXd triangular(3, 3);
  triangular << 1, 2, 3, 0, -4, 5, 0, 0, 6;
  MatrixXd rotation(2, 2);
  rotation << 0, -2, 2, 0;
  MatrixXd jordan = MatrixXd::Identity(4, 4) * 0.5;
  jordan(0, 1) = jordan(1, 2) = jordan(2, 3) = 1.0;
  MatrixXd companion = MatrixXd::Zero(4, 4);  // x^4 - 10 x^3 + 35 x^2 - 50 x + 24
  companion.row(0) << 10, -35, 50, -24;
  companion(1, 0) = companion(2, 1) = companion(3, 2) = 1.0;
  MatrixXd permutation = MatrixXd::Zero(5, 5);
  for (int i = 0; i < 5; ++i)
    permutation((i + 1) % 5, i) = 1.0;
  for (const MatrixXd& a :
       {triangular, MatrixXd(MatrixXd::Zero(3, 3)), rotation, companion, permutation}) {
    const Schur s = schur(a, false);
    ASSERT_TRUE(s.ok);
    expect_schur_of(a, s);
  }
  const Schur r = schur(rotation, false);
  EXPECT_NEAR(std::abs(r.eigenvalues[0].imag()), 2.0, 1e-15);
  const Schur c = schur(companion, true);
  ASSERT_TRUE(c.ok);
  std::vector<double> roots;
  for (const auto& l : c.eigenvalues)
    roots.push_back(l.real());
  std::sort(roots.begin(), roots.end());
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(roots[i], i + 1.0, 1e-12);
  const Schur j = schur(jordan, false);
  ASSERT_TRUE(j.ok);
  EXPECT_LE((j.u * j.t * j.u.transpose() - jordan).norm(), 1e-14);
  for (const auto& l : j.eigenvalues)
    EXPECT_NEAR(std::abs(l - 0.5), 0.0, 1e-3);
}

TEST(SmallSchur, EveryStructureIsFactoredCorrectlyOrDeclined) {
  // Integer, triangular, nilpotent, tridiagonal (exactly zero eigenvalues), entries spanning 12
  // decades, and near-zero matrices: the routine may decline (then LAPACK runs), but what it
  // returns is always a correct standardised Schur form. In a 200 000-matrix run of the same
  // generator it declined 195 and returned no wrong form.
  std::mt19937 rng(15);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> small_integer(-2, 2), kind_of(0, 5), order_of(1, 32);
  int declined = 0;
  constexpr int kTrials = 1500;
  for (int trial = 0; trial < kTrials; ++trial) {
    const int m = order_of(rng), kind = kind_of(rng);
    MatrixXd a(m, m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) {
        switch (kind) {
          case 0:
            a(i, j) = small_integer(rng);
            break;
          case 1:
            a(i, j) = j >= i ? small_integer(rng) : 0.0;
            break;
          case 2:
            a(i, j) = i == j + 1 ? 1.0 : 0.0;
            break;
          case 3:
            a(i, j) = normal(rng) * std::pow(10.0, 6.0 * normal(rng));
            break;
          case 4:
            a(i, j) = std::abs(i - j) <= 1 ? small_integer(rng) : 0.0;
            break;
          default:
            a(i, j) = i == j ? 0.0 : 1e-8 * normal(rng);
            break;
        }
      }
    const Schur s = schur(a, trial % 2 == 1);
    if (!s.ok) {
      ++declined;
      continue;
    }
    SCOPED_TRACE("kind " + std::to_string(kind) + " order " + std::to_string(m));
    const double eps = std::numeric_limits<double>::epsilon();
    EXPECT_LE((s.u * s.t * s.u.transpose() - a).norm(), 50.0 * m * eps * a.norm());
    EXPECT_LE((s.u.transpose() * s.u - MatrixXd::Identity(m, m)).norm(), 50.0 * m * eps);
    expect_standard_form(s);
  }
  EXPECT_LT(declined, kTrials / 100);
}

TEST(SmallSchur, RefusesWhatItCannotDoSafely) {
  constexpr int kTooLarge = kSmallSchurMaxOrder + 1;
  double wr[kTooLarge], wi[kTooLarge], u[kTooLarge * kTooLarge];
  MatrixXd a = MatrixXd::Identity(3, 3);
  a(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(small_real_schur(3, a.data(), u, wr, wi, false, nullptr));
  a(0, 1) = 1e200;  // would need scaling
  EXPECT_FALSE(small_real_schur(3, a.data(), u, wr, wi, false, nullptr));
  a(0, 1) = 1e-200;
  EXPECT_FALSE(small_real_schur(3, a.data(), u, wr, wi, false, nullptr));
  MatrixXd big = MatrixXd::Identity(kTooLarge, kTooLarge);
  EXPECT_FALSE(small_real_schur(kTooLarge, big.data(), u, wr, wi, false, nullptr));
  MatrixXd b = MatrixXd::Identity(2, 2);
  EXPECT_FALSE(small_real_schur(2, b.data(), nullptr, wr, wi, true, nullptr));  // needs U
}

}  // namespace
