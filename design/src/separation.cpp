#include "separation.hpp"

#include <cmath>
#include <cstddef>
#include <vector>

#include "quasi_triangular.hpp"

// LAPACK (Fortran): the reverse-communication 1-norm estimator.
extern "C" {
void dlacn2_(const int* n, double* v, double* x, int* isgn, double* est, int* kase, int* isave);
}

namespace afc::design::detail {
namespace {

const double kSqrt2 = std::sqrt(2.0);

// Symmetric n x n matrices <-> vectors of length n (n + 1) / 2: the upper triangle column by
// column, off-diagonal entries times sqrt 2 (an isometry from the Frobenius norm).
void to_vector(const Eigen::MatrixXd& m, double* v) {
  const Eigen::Index n = m.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < j; ++i)
      *v++ = kSqrt2 * m(i, j);
    *v++ = m(j, j);
  }
}

void to_matrix(const double* v, Eigen::MatrixXd& m) {
  const Eigen::Index n = m.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < j; ++i)
      m(i, j) = m(j, i) = *v++ / kSqrt2;
    m(j, j) = *v++;
  }
}

void solve(const Eigen::MatrixXd& t, LyapunovOperator kind, Eigen::MatrixXd& c) {
  if (kind == LyapunovOperator::kContinuous)
    solve_quasi_triangular_lyapunov(t, c);
  else
    solve_quasi_triangular_stein(t, c);
}

}  // namespace

void solve_adjoint(const Eigen::MatrixXd& t, LyapunovOperator kind, Eigen::MatrixXd& c) {
  // The adjoint of L is T X + X T^T (continuous) or T X T^T - X: the same operator for
  // R = P T^T P, P the order-reversing permutation, which is again upper quasi-triangular with
  // the same 2 x 2 blocks: L*(X) = P L_R(P X P) P.
  const Eigen::Index n = t.rows();
  Eigen::MatrixXd reversed(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      reversed(i, j) = t(n - 1 - j, n - 1 - i);
  Eigen::MatrixXd flipped = c.reverse();
  solve(reversed, kind, flipped);
  c = flipped.reverse();
}

double estimate_symmetric_separation(const Eigen::MatrixXd& t, LyapunovOperator kind) {
  const int n = static_cast<int>(t.rows());
  const int length = n * (n + 1) / 2;
  if (n == 0)
    return 0.0;
  std::vector<double> v(static_cast<std::size_t>(length)), x(v.size());
  std::vector<int> signs(v.size());
  int isave[3] = {0, 0, 0}, kase = 0;
  double est = 0.0;
  Eigen::MatrixXd c(n, n);
  for (;;) {
    dlacn2_(&length, v.data(), x.data(), signs.data(), &est, &kase, isave);
    if (kase == 0)
      break;
    to_matrix(x.data(), c);
    if (kase == 1)  // x <- L^{-1} x
      solve(t, kind, c);
    else  // x <- L^{-*} x
      solve_adjoint(t, kind, c);
    if (!c.allFinite())
      return 0.0;
    to_vector(c, x.data());
  }
  return est > 0.0 ? 1.0 / est : 0.0;
}

}  // namespace afc::design::detail
