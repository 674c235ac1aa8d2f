// Internal: the CARE's stabilising solution from the matrix sign function of its Hamiltonian
// (Roberts 1971; Byers 1987 for the symmetric form of the iteration and the solution from the
// sign), the first method of solve_care above the small-matrix order.
//
// Why: the Schur method spends almost all of its time in the QR iteration of the 2n x 2n
// Hamiltonian (dgees), work that runs at the speed of level-1/2 kernels. The sign iteration needs
// one 2n x 2n symmetric inverse per step (Bunch-Kaufman: a blocked factorisation, then dsytri),
// 5-14 steps on
// the benchmark problems, and the stable invariant subspace then follows from one least-squares
// solve. Measured against SLICOT's SB02MD (dgees on the same Hamiltonian) it takes 0.25-0.75 of
// its time at n = 20-100. It is not backward stable as the Schur form is, which is why the caller
// always checks the solution (residual, Newton refinement, closed-loop eigenvalues) and falls
// back to the Schur method when any check fails or the iteration does not converge.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>

namespace afc::design::detail {

/// How the sign iteration inverts its symmetric iterates.
enum class SignInverse {
  kBunchKaufman,  ///< dsytrf / dsytri: 0.57 of LU's time at order 200, less accurate
  kLu,            ///< dgetrf / dgetri on the full matrix
};

struct SignFunctionSolution {
  bool ok = false;
  std::string why_not;  ///< when !ok: why the iteration or the solve was abandoned
  int iterations = 0;
  /// Reciprocal 1-norm condition estimate of the least-squares basis (its triangular factor);
  /// NaN when the iteration failed before the basis was formed.
  double basis_rcond = std::numeric_limits<double>::quiet_NaN();
  /// The iteration converged but the basis is singular to working precision: the stable
  /// invariant subspace has a singular upper block, so there is no stabilising solution (the
  /// basis [S12; S22 + I] is singular exactly when the block Y1 of [Y1; Y2] is).
  bool singular_basis = false;
};

/// X~ of A^T X~ + X~ A - X~ G X~ + Q = 0 (the caller's scaled G and Q) from sign(H),
/// H = [A -G; -Q -A^T], computed by the Newton iteration on the symmetric W = J H
/// (W <- (c W + J W^{-1} J / c) / 2, with spectral and then determinantal scaling c until the
/// steps are small):
/// then (sign(H) + I) [I; X~] = 0 is solved for X~ in the least-squares sense (QR). X~ is
/// symmetrised. Fails (ok false) when an iterate is singular, the iteration stalls or has not
/// converged after `max_iterations` steps, or the basis is singular to working precision; X is
/// then unspecified.
SignFunctionSolution care_from_sign_function(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                                             const Eigen::MatrixXd& q, int max_iterations,
                                             SignInverse inverse, Eigen::MatrixXd& x);

}  // namespace afc::design::detail
