// Internal: thin wrappers over the reference BLAS level-3 routines the matrix-equation solvers use
// (OpenBLAS at link time). Column-major, int dimensions, leading dimensions explicit; Eigen's own
// products are not vectorised past SSE2 in this build, the library's kernels are.
#pragma once

#include <Eigen/Core>
#include <cstddef>

extern "C" {
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
            const double* beta, double* c, const int* ldc, std::size_t, std::size_t);
void dsymm_(const char* side, const char* uplo, const int* m, const int* n, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta,
            double* c, const int* ldc, std::size_t, std::size_t);
void dsyr2k_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha,
             const double* a, const int* lda, const double* b, const int* ldb, const double* beta,
             double* c, const int* ldc, std::size_t, std::size_t);
}

namespace afc::design::detail {

/// Products this small are cheaper inline than through the library's call and packing overhead.
constexpr long kSmallProduct = 512;

/// C = alpha op(A) op(B) + beta C, op(A) m x k, op(B) k x n.
inline void gemm(char transa, char transb, int m, int n, int k, double alpha, const double* a,
                 int lda, const double* b, int ldb, double beta, double* c, int ldc) {
  if (m == 0 || n == 0)
    return;
  if (static_cast<long>(m) * n * k > kSmallProduct) {
    dgemm_(&transa, &transb, &m, &n, &k, &alpha, a, &lda, b, &ldb, &beta, c, &ldc, 1, 1);
    return;
  }
  using ConstMap = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  const ConstMap ma(a, transa == 'N' ? m : k, transa == 'N' ? k : m, Eigen::OuterStride<>(lda));
  const ConstMap mb(b, transb == 'N' ? k : n, transb == 'N' ? n : k, Eigen::OuterStride<>(ldb));
  Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> mc(c, m, n, Eigen::OuterStride<>(ldc));
  if (beta == 0.0)
    mc.setZero();
  else if (beta != 1.0)
    mc *= beta;
  if (transa == 'N' && transb == 'N')
    mc.noalias() += alpha * ma.lazyProduct(mb);
  else if (transa == 'N')
    mc.noalias() += alpha * ma.lazyProduct(mb.transpose());
  else if (transb == 'N')
    mc.noalias() += alpha * ma.transpose().lazyProduct(mb);
  else
    mc.noalias() += alpha * ma.transpose().lazyProduct(mb.transpose());
}

/// C = alpha op(A) op(B) + beta C for whole Eigen matrices (C is resized when beta == 0).
inline void gemm(char transa, char transb, double alpha, const Eigen::MatrixXd& a,
                 const Eigen::MatrixXd& b, double beta, Eigen::MatrixXd& c) {
  const int m = static_cast<int>(transa == 'N' ? a.rows() : a.cols());
  const int n = static_cast<int>(transb == 'N' ? b.cols() : b.rows());
  const int k = static_cast<int>(transa == 'N' ? a.cols() : a.rows());
  if (beta == 0.0)
    c.resize(m, n);
  if (k == 0) {
    if (beta == 0.0)
      c.setZero();
    else
      c *= beta;
    return;
  }
  gemm(transa, transb, m, n, k, alpha, a.data(), static_cast<int>(a.rows()), b.data(),
       static_cast<int>(b.rows()), beta, c.data(), static_cast<int>(c.rows()));
}

/// C = alpha A B + beta C (side 'L') or alpha B A + beta C (side 'R'), A symmetric with only the
/// `uplo` triangle referenced; C is m x n.
inline void symm(char side, char uplo, int m, int n, double alpha, const double* a, int lda,
                 const double* b, int ldb, double beta, double* c, int ldc) {
  if (m == 0 || n == 0)
    return;
  dsymm_(&side, &uplo, &m, &n, &alpha, a, &lda, b, &ldb, &beta, c, &ldc, 1, 1);
}

/// The `uplo` triangle of C (n x n) = alpha (op(A)^T op(B) + op(B)^T op(A)) + beta C with
/// trans 'T' (A, B k x n) or alpha (A B^T + B A^T) + beta C with trans 'N' (A, B n x k).
inline void syr2k(char uplo, char trans, int n, int k, double alpha, const double* a, int lda,
                  const double* b, int ldb, double beta, double* c, int ldc) {
  if (n == 0 || k == 0)
    return;
  dsyr2k_(&uplo, &trans, &n, &k, &alpha, a, &lda, b, &ldb, &beta, c, &ldc, 1, 1);
}

}  // namespace afc::design::detail
