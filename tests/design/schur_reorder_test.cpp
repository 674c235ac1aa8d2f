// The windowed stable-first reordering of large real Schur forms (design/src/schur_reorder.hpp)
// checked by its defining properties on forms from LAPACK's unordered dgees: A = Z T Z^T to
// rounding, Z orthogonal, T still in standardised quasi-triangular form, the same eigenvalues,
// and those with negative real part leading.
#include "schur_reorder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "random_matrices.hpp"

extern "C" void dgees_(const char* jobvs, const char* sort,
                       int (*select)(const double*, const double*), const int* n, double* a,
                       const int* lda, int* sdim, double* wr, double* wi, double* vs,
                       const int* ldvs, double* work, const int* lwork, int* bwork, int* info,
                       std::size_t, std::size_t);

namespace {

using afc::design::detail::reorder_stable_first;
using Eigen::MatrixXd;

struct Form {
  MatrixXd t, z;
};

// LAPACK's real Schur form without ordering.
Form unordered_schur(const MatrixXd& a) {
  const int m = static_cast<int>(a.rows());
  Form f{a, MatrixXd(m, m)};
  std::vector<double> wr(m), wi(m), work(static_cast<std::size_t>(66 * m + 64));
  const int lwork = static_cast<int>(work.size());
  int sdim = 0, info = 0;
  dgees_("V", "N", nullptr, &m, f.t.data(), &m, &sdim, wr.data(), wi.data(), f.z.data(), &m,
         work.data(), &lwork, nullptr, &info, 1, 1);
  EXPECT_EQ(info, 0);
  return f;
}

// The eigenvalues of a standardised form, in diagonal order.
std::vector<std::complex<double>> block_eigenvalues(const MatrixXd& t) {
  std::vector<std::complex<double>> values;
  for (Eigen::Index i = 0; i < t.rows();) {
    if (i + 1 < t.rows() && t(i + 1, i) != 0.0) {
      const double im = std::sqrt(std::abs(t(i, i + 1))) * std::sqrt(std::abs(t(i + 1, i)));
      values.emplace_back(t(i, i), im);
      values.emplace_back(t(i, i), -im);
      i += 2;
    } else {
      values.emplace_back(t(i, i), 0.0);
      i += 1;
    }
  }
  return values;
}

void expect_standard_form(const MatrixXd& t) {
  const Eigen::Index m = t.rows();
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = j + 2; i < m; ++i)
      ASSERT_EQ(t(i, j), 0.0) << i << "," << j;
  for (Eigen::Index i = 0; i + 1 < m; ++i) {
    if (t(i + 1, i) == 0.0)
      continue;
    EXPECT_EQ(t(i, i), t(i + 1, i + 1)) << "block at " << i;
    EXPECT_LT(t(i, i + 1) * t(i + 1, i), 0.0) << "block at " << i;
    if (i + 2 < m) {
      EXPECT_EQ(t(i + 2, i + 1), 0.0) << "adjacent blocks at " << i;
    }
  }
}

// The same multiset of eigenvalues to `tolerance` (greedy nearest-neighbour matching).
void expect_same_spectrum(std::vector<std::complex<double>> ours,
                          const std::vector<std::complex<double>>& theirs, double tolerance) {
  ASSERT_EQ(ours.size(), theirs.size());
  for (const auto& lambda : theirs) {
    auto nearest = std::min_element(ours.begin(), ours.end(), [&](const auto& x, const auto& y) {
      return std::abs(x - lambda) < std::abs(y - lambda);
    });
    EXPECT_LE(std::abs(*nearest - lambda), tolerance) << "eigenvalue " << lambda;
    ours.erase(nearest);
  }
}

// Reorders the Schur form `f` of `a` and checks every defining property.
void expect_reordered(const MatrixXd& a, Form f) {
  const int m = static_cast<int>(a.rows());
  const double eps = std::numeric_limits<double>::epsilon();
  const auto before = block_eigenvalues(f.t);
  const int stable = static_cast<int>(std::count_if(
      before.begin(), before.end(), [](const auto& lambda) { return lambda.real() < 0.0; }));
  int stable_rows = -1;
  ASSERT_TRUE(reorder_stable_first(m, f.t.data(), f.z.data(), &stable_rows));
  EXPECT_EQ(stable_rows, stable);
  const double scale = std::max(a.norm(), 1e-300);
  EXPECT_LE((f.z * f.t * f.z.transpose() - a).norm(), 50.0 * m * eps * scale);
  EXPECT_LE((f.z.transpose() * f.z - MatrixXd::Identity(m, m)).norm(), 50.0 * m * eps);
  expect_standard_form(f.t);
  const auto after = block_eigenvalues(f.t);
  // The swaps move eigenvalues by rounding only (these test spectra are well separated).
  expect_same_spectrum(after, before, 1e-9 * scale);
  for (int i = 0; i < m; ++i)
    EXPECT_EQ(after[i].real() < 0.0, i < stable) << "row " << i << ": " << after[i];
}

TEST(SchurReorder, HamiltoniansOfCareOrdersSplitInHalf) {
  // H = [A -G; -Q -A^T]: n stable and n unstable eigenvalues, interleaved by the QR iteration.
  std::mt19937 rng(21);
  for (int n : {17, 20, 33, 50, 64, 100}) {
    SCOPED_TRACE("n " + std::to_string(n));
    const MatrixXd a = afc::test::random_matrix(n, n, rng, 1.0 / std::sqrt(n));
    const MatrixXd b = afc::test::random_matrix(n, n, rng, 1.0 / std::sqrt(n));
    const MatrixXd c = afc::test::random_matrix(n, n, rng, 1.0 / std::sqrt(n));
    MatrixXd h(2 * n, 2 * n);
    h << a, -b * b.transpose(), -c.transpose() * c, -a.transpose();
    expect_reordered(h, unordered_schur(h));
  }
}

TEST(SchurReorder, RandomMatricesWithEveryShareOfStableEigenvalues) {
  // Shifts move the share of stable eigenvalues from none to all; real and complex blocks pass
  // each other in all four ways, and window edges fall on both rows of 2 x 2 blocks.
  std::mt19937 rng(22);
  for (int m : {33, 40, 65, 97, 150}) {
    const MatrixXd base = afc::test::random_matrix(m, m, rng, 1.0 / std::sqrt(m));
    for (double shift : {-2.0, -0.5, 0.0, 0.3, 2.0}) {
      SCOPED_TRACE("order " + std::to_string(m) + " shift " + std::to_string(shift));
      const MatrixXd a = base + shift * MatrixXd::Identity(m, m);
      expect_reordered(a, unordered_schur(a));
    }
  }
}

// An upper triangular T (Z = I) with the given diagonal and, where `pairs`, standardised 2 x 2
// blocks [d b; -b d] on consecutive entries of equal d.
Form triangular_form(const std::vector<double>& diagonal, const std::vector<bool>& pair_start,
                     std::mt19937& rng) {
  const int m = static_cast<int>(diagonal.size());
  Form f{afc::test::random_matrix(m, m, rng).triangularView<Eigen::StrictlyUpper>(),
         MatrixXd::Identity(m, m)};
  for (int i = 0; i < m; ++i)
    f.t(i, i) = diagonal[i];
  for (int i = 0; i + 1 < m; ++i) {
    if (pair_start[i]) {
      f.t(i + 1, i + 1) = f.t(i, i);
      f.t(i, i + 1) = 0.7;
      f.t(i + 1, i) = -0.7;
      ++i;
    }
  }
  return f;
}

TEST(SchurReorder, AllStableAtTheBottomMoveTheWholeWay) {
  // Unstable first, stable last: every stable block crosses every unstable one (the windowed
  // path, many passes of it).
  std::mt19937 rng(23);
  for (int m : {40, 120}) {
    std::vector<double> diagonal(m);
    std::vector<bool> pairs(m, false);
    for (int i = 0; i < m; ++i)
      diagonal[i] = i < m / 2 ? 1.0 + 0.01 * i : -1.0 - 0.01 * i;
    for (int i = 3; i + 1 < m; i += 7)
      pairs[i] = true;
    const Form f = triangular_form(diagonal, pairs, rng);
    const MatrixXd a = f.t;  // Z = I: A is T itself
    SCOPED_TRACE("order " + std::to_string(m));
    expect_reordered(a, f);
  }
}

TEST(SchurReorder, NearlyOrderedFormsAndTrivialOnes) {
  // Stable first except one stable block at the bottom (few swaps: the direct path); already
  // ordered, all stable and none stable (nothing moves: T and Z unchanged exactly).
  std::mt19937 rng(24);
  const int m = 90;
  std::vector<double> diagonal(m);
  std::vector<bool> pairs(m, false);
  for (int i = 0; i < m; ++i)
    diagonal[i] = i < 60 ? -1.0 - 0.01 * i : 1.0 + 0.01 * i;
  diagonal[m - 2] = -3.0;
  pairs[m - 2] = true;
  pairs[10] = true;
  const Form nearly = triangular_form(diagonal, pairs, rng);
  expect_reordered(nearly.t, nearly);

  for (double sign : {-1.0, 1.0}) {
    std::vector<double> same(m);
    for (int i = 0; i < m; ++i)
      same[i] = sign * (1.0 + 0.01 * i);
    Form f = triangular_form(same, pairs, rng);
    const Form original = f;
    int stable_rows = -1;
    ASSERT_TRUE(reorder_stable_first(m, f.t.data(), f.z.data(), &stable_rows));
    EXPECT_EQ(stable_rows, sign < 0.0 ? m : 0);
    EXPECT_EQ(f.t, original.t);
    EXPECT_EQ(f.z, original.z);
  }
}

TEST(SchurReorder, IllConditionedSwapsAreRefusedOrStillASchurForm) {
  // A stable pair -d +- i below an unstable pair +d +- i, d from 1e-4 down to 1e-15, coupled
  // by O(1) entries: the swap's Sylvester equation has separation about 2 d. The reordering may
  // refuse (false) but a form it returns must still be a Schur form of A with orthogonal Z.
  std::mt19937 rng(25);
  const double eps = std::numeric_limits<double>::epsilon();
  int refused = 0, trials = 0;
  for (double d : {1e-4, 1e-8, 1e-12, 1e-15}) {
    for (int trial = 0; trial < 5; ++trial, ++trials) {
      const int m = 40;
      std::vector<double> diagonal(m);
      std::vector<bool> pairs(m, false);
      for (int i = 0; i < m; ++i)
        diagonal[i] = i < m - 4 ? -1.0 - 0.01 * i : (i < m - 2 ? d : -d);
      pairs[m - 4] = pairs[m - 2] = true;
      Form f = triangular_form(diagonal, pairs, rng);
      f.t(m - 4, m - 3) = 1.0 + trial;  // the pairs differ in shape, not only in position
      f.t(m - 3, m - 4) = -1.0 / (1.0 + trial);
      const MatrixXd a = f.t;
      int stable_rows = -1;
      if (!reorder_stable_first(m, f.t.data(), f.z.data(), &stable_rows)) {
        ++refused;
        continue;
      }
      SCOPED_TRACE("d " + std::to_string(d) + " trial " + std::to_string(trial));
      EXPECT_LE((f.z * f.t * f.z.transpose() - a).norm(), 50.0 * m * eps * a.norm());
      EXPECT_LE((f.z.transpose() * f.z - MatrixXd::Identity(m, m)).norm(), 50.0 * m * eps);
      expect_standard_form(f.t);
    }
  }
  // The well-separated cases at least must be ordered, not refused.
  EXPECT_LT(refused, trials);
}

}  // namespace
