#include "dare_doubling.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "blas.hpp"

extern "C" {
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetrs_(const char* trans, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t);
void dgecon_(const char* norm, const int* n, const double* a, const int* lda, const double* anorm,
             double* rcond, double* work, int* iwork, int* info, std::size_t);
}

namespace afc::design::detail {
namespace {

// Averages the two triangles in place: G_k and H_k are symmetric in exact arithmetic, and
// keeping them so stops the rounding asymmetry from growing over the iterations.
void symmetrise(Eigen::MatrixXd& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = j + 1; i < m.rows(); ++i)
      m(i, j) = m(j, i) = 0.5 * (m(i, j) + m(j, i));
}

// W_k with condition estimate below this is treated as singular (the iteration would amplify
// rounding beyond any use; the caller falls back to the QZ method).
constexpr double kSingularW = 1e-12;
// ||A_k||_F above this: the iterates diverge (A - B K cannot be made stable by this H_k).
constexpr double kDivergedA = 1e150;
// Up to this order Eigen's in-place LU is used: LAPACK's per-call overhead (dgetrf, dgecon,
// dgetrs) is several times the arithmetic of a small factorisation. Its condition is screened by
// the ratio of the smallest to the largest pivot (free once the LU is there; Eigen's estimator
// makes up to ten solves with a heap-allocated vector each): only when the ratio is below
// kSuspectPivotRatio is the exact 1-norm condition number computed, from W^{-1}. A W that is
// ill-conditioned with unsuspicious pivots is not caught here; the caller's verification of the
// solution (relative residual, stabilising closed loop) then sends the problem to QZ.
constexpr int kEigenLuUpTo = 32;
constexpr double kSuspectPivotRatio = 1e-8;

double one_norm(const Eigen::MatrixXd& m) {
  return m.cwiseAbs().colwise().sum().maxCoeff();
}

// Up to this order the whole step runs on plain loops (LU, solves, products): for a 2 x 2 to
// 4 x 4 W the dispatch, blocking and packing of the general routines cost several times the
// arithmetic (a DAREX 2.1 doubling step took 6k instructions at n = 2, 2k after); at n = 6 the
// loops were already slower than Eigen's LU and products.
constexpr int kTinyOrder = 4;

// C = op(A) op(B) + beta C for n x n column-major arrays (op(M) = M^T when its flag is set),
// beta 0 or 1; C must not alias A or B. Column updates (axpy) when A is not transposed, dot
// products of columns when it is, so that the inner loop runs over contiguous memory.
// The order is a template argument so that the compiler unrolls the short loops; at run time
// the order selects the instance (fixed_order below).
template <int n>
void tiny_product(bool transpose_a, const double* __restrict a, bool transpose_b,
                  const double* __restrict b, double beta, double* __restrict c) {
  for (int j = 0; j < n; ++j) {
    double* column = c + j * n;
    if (transpose_a) {
      for (int i = 0; i < n; ++i) {
        double sum = 0.0;
        if (transpose_b)
          for (int k = 0; k < n; ++k)
            sum += a[k + i * n] * b[j + k * n];
        else
          for (int k = 0; k < n; ++k)
            sum += a[k + i * n] * b[k + j * n];
        column[i] = beta == 0.0 ? sum : column[i] + sum;
      }
      continue;
    }
    if (beta == 0.0)
      std::fill(column, column + n, 0.0);
    for (int k = 0; k < n; ++k) {
      const double scale = transpose_b ? b[j + k * n] : b[k + j * n];
      const double* a_column = a + k * n;
      for (int i = 0; i < n; ++i)
        column[i] += a_column[i] * scale;
    }
  }
}

// In-place LU with partial pivoting, P W = L U (L unit lower triangular; row k was swapped with
// pivots[k]). Returns min |u_kk| / max |u_kk| (0 for a zero pivot).
double tiny_lu(int n, double* w, int* pivots) {
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (std::abs(w[i + k * n]) > std::abs(w[p + k * n]))
        p = i;
    pivots[k] = p;
    if (p != k)
      for (int j = 0; j < n; ++j)
        std::swap(w[k + j * n], w[p + j * n]);
    const double pivot = w[k + k * n];
    if (pivot == 0.0)
      return 0.0;
    for (int i = k + 1; i < n; ++i)
      w[i + k * n] /= pivot;
    for (int j = k + 1; j < n; ++j) {
      const double u = w[k + j * n];
      for (int i = k + 1; i < n; ++i)
        w[i + j * n] -= w[i + k * n] * u;
    }
  }
  double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  for (int k = 0; k < n; ++k) {
    smallest = std::min(smallest, std::abs(w[k + k * n]));
    largest = std::max(largest, std::abs(w[k + k * n]));
  }
  return smallest / largest;
}

// B <- W^{-1} B (n x n) from tiny_lu's factors.
template <int n>
void tiny_solve(const double* __restrict lu, const int* __restrict pivots, double* __restrict b) {
  for (int j = 0; j < n; ++j) {
    double* column = b + j * n;
    for (int k = 0; k < n; ++k)
      std::swap(column[k], column[pivots[k]]);
    for (int k = 0; k < n; ++k)
      for (int i = k + 1; i < n; ++i)
        column[i] -= lu[i + k * n] * column[k];
    for (int k = n - 1; k >= 0; --k) {
      column[k] /= lu[k + k * n];
      for (int i = 0; i < k; ++i)
        column[i] -= lu[i + k * n] * column[k];
    }
  }
}

// Calls f(std::integral_constant<int, N>) for N = n, 1 <= n <= kTinyOrder.
template <typename F>
void fixed_order(int n, const F& f) {
  switch (n) {
    case 1:
      return f(std::integral_constant<int, 1>());
    case 2:
      return f(std::integral_constant<int, 2>());
    case 3:
      return f(std::integral_constant<int, 3>());
    default:
      return f(std::integral_constant<int, 4>());
  }
}

void tiny_solve(int n, const double* lu, const int* pivots, double* b) {
  fixed_order(n, [&](auto order) { tiny_solve<decltype(order)::value>(lu, pivots, b); });
}

// C = op(A) op(B) + beta C for n x n matrices: plain loops up to kTinyOrder, else gemm.
void product(char transa, char transb, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
             double beta, Eigen::MatrixXd& c) {
  const int n = static_cast<int>(a.rows());
  if (n <= kTinyOrder)
    fixed_order(n, [&](auto order) {
      tiny_product<decltype(order)::value>(transa == 'T', a.data(), transb == 'T', b.data(), beta,
                                           c.data());
    });
  else
    gemm(transa, transb, n, n, n, 1.0, a.data(), n, b.data(), n, beta, c.data(), n);
}

}  // namespace

DoublingResult solve_dare_by_doubling(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                                      const Eigen::MatrixXd& q, int max_iterations) {
  DoublingResult result;
  const int n = static_cast<int>(a.rows());
  // Every work array is sized once here; the loop below does not allocate.
  Eigen::MatrixXd ak = a, gk = g, hk = q;
  Eigen::MatrixXd w(n, n), w_inv_a(n, n), w_inv_g(n, n), h_w_inv_a(n, n), update(n, n),
      a_next(n, n), w_inv;
  std::vector<int> pivots(static_cast<std::size_t>(n)), iwork(static_cast<std::size_t>(n));
  std::vector<double> work(static_cast<std::size_t>(4 * n));
  Eigen::PartialPivLU<Eigen::MatrixXd> small_lu(n <= kEigenLuUpTo ? n : 0);
  const double eps = std::numeric_limits<double>::epsilon();
  int info = 0;
  for (int k = 0; k < max_iterations; ++k) {
    result.iterations = k + 1;
    // W = I + G_k H_k, factorised once for both solves.
    w.setIdentity();
    product('N', 'N', gk, hk, 1.0, w);
    if (n <= kTinyOrder) {
      const double w_norm = one_norm(w);
      const double pivot_ratio = tiny_lu(n, w.data(), pivots.data());
      bool singular = !(pivot_ratio >= kSingularW);
      if (!singular && pivot_ratio < kSuspectPivotRatio) {
        w_inv.setIdentity(n, n);
        tiny_solve(n, w.data(), pivots.data(), w_inv.data());
        singular = !(1.0 / (w_norm * one_norm(w_inv)) >= kSingularW);
      }
      if (singular) {
        result.reason = "I + G_k H_k is numerically singular at doubling step " + std::to_string(k);
        return result;
      }
      w_inv_a = ak;
      w_inv_g = gk;
      tiny_solve(n, w.data(), pivots.data(), w_inv_a.data());
      tiny_solve(n, w.data(), pivots.data(), w_inv_g.data());
    } else if (n <= kEigenLuUpTo) {
      small_lu.compute(w);
      const auto pivots_abs = small_lu.matrixLU().diagonal().cwiseAbs();
      const double pivot_ratio = pivots_abs.minCoeff() / pivots_abs.maxCoeff();
      bool singular = !(pivot_ratio >= kSingularW);
      if (!singular && pivot_ratio < kSuspectPivotRatio) {
        w_inv = small_lu.inverse();
        singular = !(1.0 / (one_norm(w) * one_norm(w_inv)) >= kSingularW);
      }
      if (singular) {
        result.reason = "I + G_k H_k is numerically singular at doubling step " + std::to_string(k);
        return result;
      }
      w_inv_a.noalias() = small_lu.solve(ak);
      w_inv_g.noalias() = small_lu.solve(gk);
    } else {
      const double w_norm = w.cwiseAbs().colwise().sum().maxCoeff();
      dgetrf_(&n, &n, w.data(), &n, pivots.data(), &info);
      double rcond = 0.0;
      if (info == 0)
        dgecon_("1", &n, w.data(), &n, &w_norm, &rcond, work.data(), iwork.data(), &info, 1);
      if (info != 0 || !(rcond >= kSingularW)) {
        result.reason = "I + G_k H_k is numerically singular at doubling step " + std::to_string(k);
        return result;
      }
      w_inv_a = ak;
      w_inv_g = gk;
      dgetrs_("N", &n, &n, w.data(), &n, pivots.data(), w_inv_a.data(), &n, &info, 1);
      dgetrs_("N", &n, &n, w.data(), &n, pivots.data(), w_inv_g.data(), &n, &info, 1);
    }
    // H += A_k^T (H_k W^{-1} A_k); the size of this update decides convergence.
    product('N', 'N', hk, w_inv_a, 0.0, h_w_inv_a);
    product('T', 'N', ak, h_w_inv_a, 0.0, update);
    hk += update;
    symmetrise(hk);
    const double h_update = update.norm(), h_norm = hk.norm();
    // G += (A_k W^{-1} G_k) A_k^T, reusing h_w_inv_a as scratch.
    product('N', 'N', ak, w_inv_g, 0.0, h_w_inv_a);
    product('N', 'T', h_w_inv_a, ak, 1.0, gk);
    symmetrise(gk);
    // A_{k+1} = A_k W^{-1} A_k.
    product('N', 'N', ak, w_inv_a, 0.0, a_next);
    std::swap(ak, a_next);
    if (!hk.allFinite() || !(ak.norm() < kDivergedA)) {
      result.reason = "the doubling iterates diverge (step " + std::to_string(k) + ")";
      return result;
    }
    if (h_update <= eps * h_norm) {
      result.converged = true;
      result.x = std::move(hk);
      return result;
    }
  }
  result.reason = "the doubling iteration did not converge in " + std::to_string(max_iterations) +
                  " steps (closed-loop spectral radius near 1?)";
  return result;
}

}  // namespace afc::design::detail
