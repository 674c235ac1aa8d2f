#include "dare_doubling.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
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
    gemm('N', 'N', n, n, n, 1.0, gk.data(), n, hk.data(), n, 1.0, w.data(), n);
    if (n <= kEigenLuUpTo) {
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
    gemm('N', 'N', n, n, n, 1.0, hk.data(), n, w_inv_a.data(), n, 0.0, h_w_inv_a.data(), n);
    gemm('T', 'N', n, n, n, 1.0, ak.data(), n, h_w_inv_a.data(), n, 0.0, update.data(), n);
    hk += update;
    symmetrise(hk);
    const double h_update = update.norm(), h_norm = hk.norm();
    // G += (A_k W^{-1} G_k) A_k^T, reusing h_w_inv_a as scratch.
    gemm('N', 'N', n, n, n, 1.0, ak.data(), n, w_inv_g.data(), n, 0.0, h_w_inv_a.data(), n);
    gemm('N', 'T', n, n, n, 1.0, h_w_inv_a.data(), n, ak.data(), n, 1.0, gk.data(), n);
    symmetrise(gk);
    // A_{k+1} = A_k W^{-1} A_k.
    gemm('N', 'N', n, n, n, 1.0, ak.data(), n, w_inv_a.data(), n, 0.0, a_next.data(), n);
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
