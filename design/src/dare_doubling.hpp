// Internal: the structure-preserving doubling algorithm (SDA) for the DARE in its G form
//   A^T X (I + G X)^{-1} A - X + Q = 0,  G = B R^{-1} B^T,
// which is the DESIGN.md DARE when R > 0 (push-through identity). Chu, Fan, Lin & Wang,
// "Structure-preserving algorithms for periodic discrete-time algebraic Riccati equations",
// Int. J. Control 77 (2004); Lin & Xu, SIAM J. Matrix Anal. Appl. 28 (2006) for its convergence:
//   W_k = I + G_k H_k,
//   A_{k+1} = A_k W_k^{-1} A_k,  G_{k+1} = G_k + A_k W_k^{-1} G_k A_k^T,
//   H_{k+1} = H_k + A_k^T H_k W_k^{-1} A_k,               A_0 = A, G_0 = G, H_0 = Q,
// H_k -> X quadratically at the rate rho(A - B K)^(2^k). Needs no inverse of A (unlike the
// Schur method on the symplectic matrix) and only n x n LU solves and products (no 2n x 2n
// eigenvalue problem), so it is several times cheaper than the Schur or QZ method.
#pragma once

#include <Eigen/Core>
#include <string>

namespace afc::design::detail {

struct DoublingResult {
  bool converged = false;
  int iterations = 0;
  Eigen::MatrixXd x;   ///< H_k of the last iteration (symmetric), valid when converged
  std::string reason;  ///< why it stopped, when not converged
};

/// Runs the doubling iteration until the update of H_k falls below machine precision relative
/// to H_k (converged), W_k is numerically singular, A_k grows without bound (no stabilising
/// solution, or G, Q not semidefinite) or `max_iterations` pass. The caller verifies the result.
DoublingResult solve_dare_by_doubling(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                                      const Eigen::MatrixXd& q, int max_iterations);

}  // namespace afc::design::detail
