// Internal: the real Schur form A = U T U^T with its diagonal block structure and eigenvalues,
// shared by the Schur-based matrix-equation solvers.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

namespace afc::design::detail {

/// LAPACK workspace without a size query. Up to order kSkipWorkspaceQueryUpTo the query (which
/// costs about as much as a small factorisation) is skipped: LAPACK's blocking starts at larger
/// orders (dgehrd blocks from 128, dhseqr leaves dlahqr at 75), and 66 m + 64 doubles exceed the
/// workspaces dgees, dgges and dgeev want there. Above it the query decides.
constexpr int kSkipWorkspaceQueryUpTo = 64;
constexpr int workspace_without_query(int m) {
  return 66 * m + 64;
}

struct DiagonalBlock {
  Eigen::Index start;
  Eigen::Index size;  ///< 1, or 2 for a complex-conjugate pair
};

struct RealSchurForm {
  bool ok = false;
  Eigen::MatrixXd t;  ///< quasi-upper-triangular
  Eigen::MatrixXd u;  ///< orthogonal
  std::vector<DiagonalBlock> blocks;
  std::vector<std::complex<double>> eigenvalues;  ///< in block order
  /// U is the identity: A was upper triangular already (all entries below the diagonal exactly
  /// zero), so T = A and callers can skip the transformations by U.
  bool identity_u = false;
};

/// The real Schur form of A: A itself when it is upper triangular (no factorisation: such as the
/// papers' chains of integrators and any A given in triangular coordinates), else the small-matrix
/// routines up to order 32 and LAPACK dgees above or when they decline.
RealSchurForm real_schur(const Eigen::MatrixXd& a);

/// Eigenvalues of a square M, no vectors: the small-matrix QR iteration up to order 32
/// (small_schur.hpp), LAPACK dgeev above or when it declines. All NaN when the iteration does not
/// converge, so that a stability test on them fails instead of passing.
std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& m);

/// Empty when A (n x n, non-empty) and Q (n x n, symmetric, both finite) are valid inputs of a
/// Lyapunov equation; else the reason.
std::string check_lyapunov_inputs(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q);

}  // namespace afc::design::detail
