#include "quasi_triangular.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "blas.hpp"

namespace afc::design::detail {
namespace {

/// Blocks up to this order go to the unblocked kernels; larger ones are split.
constexpr int kLeaf = 16;

// A column-major view: element (i, j) at p[i + j * ld].
struct View {
  double* p;
  int ld;
  double& operator()(int i, int j) const { return p[i + static_cast<std::ptrdiff_t>(j) * ld]; }
  View at(int i, int j) const { return {&(*this)(i, j), ld}; }
};
struct ConstView {
  const double* p;
  int ld;
  double operator()(int i, int j) const { return p[i + static_cast<std::ptrdiff_t>(j) * ld]; }
  ConstView at(int i, int j) const { return {p + i + static_cast<std::ptrdiff_t>(j) * ld, ld}; }
};

// 2 where a 2x2 diagonal block (complex pair) starts at i, else 1.
int block_size(ConstView t, int n, int i) {
  return i + 1 < n && t(i + 1, i) != 0.0 ? 2 : 1;
}

// Where to split an order-n quasi-triangular matrix: near the middle, never inside a 2x2 block.
int split_point(ConstView t, int n) {
  const int half = n / 2;
  return t(half, half - 1) != 0.0 ? half + 1 : half;
}

// Solves K z = r (order d <= 4) by Gaussian elimination with complete pivoting; pivots below
// eps * max|K| are raised to that size (as LAPACK's dlasy2 does), so that a nearly singular block
// gives a large but finite answer. K and r are destroyed.
void solve_small(double k[4][4], double r[4], int d, double z[4]) {
  double kmax = 0.0;
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j)
      kmax = std::max(kmax, std::abs(k[i][j]));
  const double smallest =
      std::max(std::numeric_limits<double>::epsilon() * kmax, std::numeric_limits<double>::min());
  int column_of[4] = {0, 1, 2, 3};
  for (int s = 0; s < d; ++s) {
    int pi = s, pj = s;
    for (int i = s; i < d; ++i)
      for (int j = s; j < d; ++j)
        if (std::abs(k[i][j]) > std::abs(k[pi][pj]))
          pi = i, pj = j;
    if (pi != s) {
      for (int j = 0; j < d; ++j)
        std::swap(k[s][j], k[pi][j]);
      std::swap(r[s], r[pi]);
    }
    if (pj != s) {
      for (int i = 0; i < d; ++i)
        std::swap(k[i][s], k[i][pj]);
      std::swap(column_of[s], column_of[pj]);
    }
    if (std::abs(k[s][s]) < smallest)
      k[s][s] = smallest;
    for (int i = s + 1; i < d; ++i) {
      const double f = k[i][s] / k[s][s];
      for (int j = s + 1; j < d; ++j)
        k[i][j] -= f * k[s][j];
      r[i] -= f * r[s];
    }
  }
  double y[4];
  for (int i = d - 1; i >= 0; --i) {
    double v = r[i];
    for (int j = i + 1; j < d; ++j)
      v -= k[i][j] * y[j];
    y[i] = v / k[i][i];
  }
  for (int i = 0; i < d; ++i)
    z[column_of[i]] = y[i];
}

// A^T Y + Y B = C, m, n <= kLeaf: column blocks of Y left to right, row blocks top to bottom,
// every coupling term subtracted before the p x q block (p, q in {1, 2}) is solved.
void sylvester_kernel(int m, int n, ConstView a, ConstView b, View c) {
  for (int j = 0; j < n;) {
    const int q = block_size(b, n, j);
    for (int cc = 0; cc < q; ++cc)
      for (int l = 0; l < j; ++l) {
        const double blj = b(l, j + cc);
        if (blj != 0.0)
          for (int r = 0; r < m; ++r)
            c(r, j + cc) -= c(r, l) * blj;
      }
    for (int i = 0; i < m;) {
      const int p = block_size(a, m, i), d = p * q;
      if (d == 1) {  // two real eigenvalues: a scalar equation
        double s = c(i, j);
        for (int kk = 0; kk < i; ++kk)
          s -= a(kk, i) * c(kk, j);
        const double pivot = a(i, i) + b(j, j);
        c(i, j) = s / (pivot != 0.0 ? pivot : std::numeric_limits<double>::min());
        ++i;
        continue;
      }
      double k[4][4] = {}, rhs[4], z[4];
      for (int cc = 0; cc < q; ++cc)
        for (int rr = 0; rr < p; ++rr) {
          double s = c(i + rr, j + cc);
          for (int kk = 0; kk < i; ++kk)
            s -= a(kk, i + rr) * c(kk, j + cc);
          rhs[cc * p + rr] = s;
          // Row cc*p+rr of kron(I, A_ii^T) + kron(B_jj^T, I).
          for (int r2 = 0; r2 < p; ++r2)
            k[cc * p + rr][cc * p + r2] += a(i + r2, i + rr);
          for (int c2 = 0; c2 < q; ++c2)
            k[cc * p + rr][c2 * p + rr] += b(j + c2, j + cc);
        }
      solve_small(k, rhs, d, z);
      for (int cc = 0; cc < q; ++cc)
        for (int rr = 0; rr < p; ++rr)
          c(i + rr, j + cc) = z[cc * p + rr];
      i += p;
    }
    j += q;
  }
}

// A^T Y B - Y = C, m, n <= kLeaf. For column block j, E = Y_{:,<j} B_{<j,j} is known and
// (A^T Y B)_{:,j} = A^T E + A^T Y_{:,j} B_jj; within the column the rows above i are known too.
void stein_kernel(int m, int n, ConstView a, ConstView b, View c) {
  double e[2 * kLeaf];
  for (int j = 0; j < n;) {
    const int q = block_size(b, n, j);
    for (int cc = 0; cc < q; ++cc) {
      double* ec = e + cc * m;
      std::fill(ec, ec + m, 0.0);
      for (int l = 0; l < j; ++l) {
        const double blj = b(l, j + cc);
        if (blj != 0.0)
          for (int r = 0; r < m; ++r)
            ec[r] += c(r, l) * blj;
      }
      for (int r = 0; r < m; ++r) {
        double s = 0.0;
        for (int kk = 0; kk <= std::min(r + 1, m - 1); ++kk)  // A is zero below its subdiagonal
          s += a(kk, r) * ec[kk];
        c(r, j + cc) -= s;
      }
    }
    for (int i = 0; i < m;) {
      const int p = block_size(a, m, i), d = p * q;
      if (d == 1) {
        double f = 0.0;
        for (int kk = 0; kk < i; ++kk)
          f += a(kk, i) * c(kk, j);
        const double pivot = a(i, i) * b(j, j) - 1.0;
        c(i, j) =
            (c(i, j) - f * b(j, j)) / (pivot != 0.0 ? pivot : std::numeric_limits<double>::min());
        ++i;
        continue;
      }
      double f[4] = {}, k[4][4], rhs[4], z[4];
      for (int cc = 0; cc < q; ++cc)
        for (int rr = 0; rr < p; ++rr)
          for (int kk = 0; kk < i; ++kk)
            f[cc * p + rr] += a(kk, i + rr) * c(kk, j + cc);
      for (int cc = 0; cc < q; ++cc)
        for (int rr = 0; rr < p; ++rr) {
          double s = c(i + rr, j + cc);
          for (int c2 = 0; c2 < q; ++c2)
            s -= f[c2 * p + rr] * b(j + c2, j + cc);
          rhs[cc * p + rr] = s;
          // Row cc*p+rr of kron(B_jj^T, A_ii^T) - I.
          for (int c2 = 0; c2 < q; ++c2)
            for (int r2 = 0; r2 < p; ++r2)
              k[cc * p + rr][c2 * p + r2] =
                  a(i + r2, i + rr) * b(j + c2, j + cc) - (c2 == cc && r2 == rr ? 1.0 : 0.0);
        }
      solve_small(k, rhs, d, z);
      for (int cc = 0; cc < q; ++cc)
        for (int rr = 0; rr < p; ++rr)
          c(i + rr, j + cc) = z[cc * p + rr];
      i += p;
    }
    j += q;
  }
}

// Copies the upper triangle of the n x n block C into its lower triangle.
void mirror_upper(int n, View c) {
  for (int j = 0; j < n; ++j)
    for (int i = j + 1; i < n; ++i)
      c(i, j) = c(j, i);
}

// A^T Y + Y B = C. Splitting A = [A11 A12; 0 A22] gives Y1 from A11 and then
// A22^T Y2 + Y2 B = C2 - A12^T Y1; splitting B likewise gives C2 - Y1 B12.
void sylvester_recursive(int m, int n, ConstView a, ConstView b, View c) {
  if (m <= kLeaf && n <= kLeaf) {
    sylvester_kernel(m, n, a, b, c);
    return;
  }
  if (m >= n) {
    const int m1 = split_point(a, m), m2 = m - m1;
    sylvester_recursive(m1, n, a, b, c);
    gemm('T', 'N', m2, n, m1, -1.0, a.at(0, m1).p, a.ld, c.p, c.ld, 1.0, c.at(m1, 0).p, c.ld);
    sylvester_recursive(m2, n, a.at(m1, m1), b, c.at(m1, 0));
  } else {
    const int n1 = split_point(b, n), n2 = n - n1;
    sylvester_recursive(m, n1, a, b, c);
    gemm('N', 'N', m, n2, n1, -1.0, c.p, c.ld, b.at(0, n1).p, b.ld, 1.0, c.at(0, n1).p, c.ld);
    sylvester_recursive(m, n2, a, b.at(n1, n1), c.at(0, n1));
  }
}

// A^T Y B - Y = C. Splitting A: C2 -= A12^T (Y1 B); splitting B: C2 -= A^T (Y1 B12). The product
// in parentheses goes to `work` (m n doubles), which the nested calls reuse afterwards.
void stein_recursive(int m, int n, ConstView a, ConstView b, View c, double* work) {
  if (m <= kLeaf && n <= kLeaf) {
    stein_kernel(m, n, a, b, c);
    return;
  }
  if (m >= n) {
    const int m1 = split_point(a, m), m2 = m - m1;
    stein_recursive(m1, n, a, b, c, work);
    gemm('N', 'N', m1, n, n, 1.0, c.p, c.ld, b.p, b.ld, 0.0, work, m1);
    gemm('T', 'N', m2, n, m1, -1.0, a.at(0, m1).p, a.ld, work, m1, 1.0, c.at(m1, 0).p, c.ld);
    stein_recursive(m2, n, a.at(m1, m1), b, c.at(m1, 0), work);
  } else {
    const int n1 = split_point(b, n), n2 = n - n1;
    stein_recursive(m, n1, a, b, c, work);
    gemm('N', 'N', m, n2, n1, 1.0, c.p, c.ld, b.at(0, n1).p, b.ld, 0.0, work, m);
    gemm('T', 'N', m, n2, m, -1.0, a.p, a.ld, work, m, 1.0, c.at(0, n1).p, c.ld);
    stein_recursive(m, n2, a, b.at(n1, n1), c.at(0, n1), work);
  }
}

// T^T Y + Y T = C on the upper triangle. With T = [T11 T12; 0 T22]: Y11 from T11, then
// T11^T Y12 + Y12 T22 = C12 - Y11 T12, then T22^T Y22 + Y22 T22 = C22 - T12^T Y12 - Y12^T T12.
void lyapunov_recursive(int n, ConstView t, View c) {
  if (n <= kLeaf) {
    mirror_upper(n, c);
    sylvester_kernel(n, n, t, t, c);
    return;
  }
  const int n1 = split_point(t, n), n2 = n - n1;
  lyapunov_recursive(n1, t, c);
  symm('L', 'U', n1, n2, -1.0, c.p, c.ld, t.at(0, n1).p, t.ld, 1.0, c.at(0, n1).p, c.ld);
  sylvester_recursive(n1, n2, t, t.at(n1, n1), c.at(0, n1));
  syr2k('U', 'T', n2, n1, -1.0, t.at(0, n1).p, t.ld, c.at(0, n1).p, c.ld, 1.0, c.at(n1, n1).p,
        c.ld);
  lyapunov_recursive(n2, t.at(n1, n1), c.at(n1, n1));
}

// T^T Y T - Y = C on the upper triangle. With W = Y11 T12: T11^T Y12 T22 - Y12 = C12 - T11^T W,
// and with Z = W / 2 + Y12 T22: T22^T Y22 T22 - Y22 = C22 - T12^T Z - Z^T T12.
void stein_symmetric_recursive(int n, ConstView t, View c, double* work) {
  if (n <= kLeaf) {
    mirror_upper(n, c);
    stein_kernel(n, n, t, t, c);
    return;
  }
  const int n1 = split_point(t, n), n2 = n - n1;
  stein_symmetric_recursive(n1, t, c, work);
  double* w = work;  // n1 x n2, alive until the update of C22
  symm('L', 'U', n1, n2, 1.0, c.p, c.ld, t.at(0, n1).p, t.ld, 0.0, w, n1);
  gemm('T', 'N', n1, n2, n1, -1.0, t.p, t.ld, w, n1, 1.0, c.at(0, n1).p, c.ld);
  stein_recursive(n1, n2, t, t.at(n1, n1), c.at(0, n1), work + n1 * n2);
  gemm('N', 'N', n1, n2, n2, 1.0, c.at(0, n1).p, c.ld, t.at(n1, n1).p, t.ld, 0.5, w, n1);
  syr2k('U', 'T', n2, n1, -1.0, t.at(0, n1).p, t.ld, w, n1, 1.0, c.at(n1, n1).p, c.ld);
  stein_symmetric_recursive(n2, t.at(n1, n1), c.at(n1, n1), work);
}

}  // namespace

void solve_quasi_triangular_sylvester(const Eigen::MatrixXd& s, const Eigen::MatrixXd& t,
                                      Eigen::MatrixXd& c) {
  sylvester_recursive(static_cast<int>(s.rows()), static_cast<int>(t.rows()),
                      {s.data(), static_cast<int>(s.rows())},
                      {t.data(), static_cast<int>(t.rows())},
                      {c.data(), static_cast<int>(c.rows())});
}

void solve_quasi_triangular_lyapunov(const Eigen::MatrixXd& t, Eigen::MatrixXd& c) {
  const int n = static_cast<int>(t.rows());
  lyapunov_recursive(n, {t.data(), n}, {c.data(), n});
  mirror_upper(n, {c.data(), n});
}

void solve_quasi_triangular_stein(const Eigen::MatrixXd& t, Eigen::MatrixXd& c) {
  const int n = static_cast<int>(t.rows());
  std::vector<double> work(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  stein_symmetric_recursive(n, {t.data(), n}, {c.data(), n}, work.data());
  mirror_upper(n, {c.data(), n});
}

}  // namespace afc::design::detail
