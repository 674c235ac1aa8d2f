// Continuous Lyapunov equation A^T X + X A + Q = 0 (DESIGN.md convention; seed 000 eq. (40)).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>

namespace afc::design {

enum class SolveStatus {
  kOk,
  kInvalidInput,  ///< non-square, mismatched sizes, non-finite entries, Q not symmetric
  kSingular,      ///< lambda_i(A) + lambda_j(A) ~ 0: no unique solution
};

struct LyapunovOptions {
  /// Iterative refinement steps (each reuses the Schur form; stops early once the residual stops
  /// falling). Zero gives plain Bartels-Stewart.
  int refinement_steps = 2;
  /// Refine only while the relative residual is above this (the plain solve usually lands near
  /// 5e-16 already; each refinement step costs about 40 % of a solve). 0 always refines.
  double refinement_threshold = 1e-14;
  /// min |lambda_i + lambda_j| / ||A||_F below this is reported as singular.
  double singularity_tolerance = 1e-13;
  /// Also estimate the separation (LyapunovResult::separation, SB03MD's SEP): about five more
  /// quasi-triangular solves (Lyapunov and Stein equations; not the Sylvester equation).
  bool estimate_separation = false;
};

/// Solution and diagnostics. X is empty unless status == kOk.
struct LyapunovResult {
  SolveStatus status = SolveStatus::kInvalidInput;
  std::string reason;  ///< human-readable cause when status != kOk
  Eigen::MatrixXd x;
  /// ||A^T X + X A + Q||_F / (2 ||A||_F ||X||_F + ||Q||_F)
  double relative_residual = 0.0;
  /// min_{i,j} |lambda_i(A) + lambda_j(A)|: the eigenvalue gap of the Lyapunov operator. It bounds
  /// the separation from above (equal for normal A), so a small value warns of ill-conditioning.
  double eigenvalue_gap = 0.0;
  /// With LyapunovOptions::estimate_separation: an estimate of sep = min ||L(X)||_F / ||X||_F
  /// over symmetric X != 0 for L(X) = A^T X + X A (A^T X A - X), the reciprocal of the norm of
  /// L^{-1} that bounds the forward error (||dX|| <= ||dQ|| / sep for a perturbation dQ of Q).
  /// sep itself is at most the eigenvalue gap (equal for a symmetric A, where the estimate is
  /// exact as well) and can be far smaller for a non-normal A. LAPACK's 1-norm estimator of
  /// L^{-1}, usually within a factor 3 of the 1-norm value. NaN when not estimated (also when the
  /// equation was refused as singular); 0 when one of its solves overflowed.
  double separation = std::numeric_limits<double>::quiet_NaN();
  /// Continuous: max Re lambda(A) (< 0: Hurwitz, and then X > 0 whenever Q > 0, Lemma 1).
  /// Discrete: the spectral radius max |lambda(A)| (< 1: Schur stable).
  double spectral_abscissa = 0.0;
  int refinement_steps = 0;

  bool ok() const { return status == SolveStatus::kOk; }
};

/// Bartels-Stewart: real Schur form A = U T U^T (LAPACK dgees), then the quasi-triangular equation
/// T^T Y + Y T = -U^T Q U solved by a recursive blocked algorithm (BLAS level-3 couplings, 1x1 and
/// 2x2 diagonal blocks in the kernel), X = U Y U^T, followed by iterative refinement on the
/// residual. Cost O(n^3). Q must be symmetric; X then is, exactly.
LyapunovResult solve_continuous_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                         const LyapunovOptions& options = {});

/// The relative residual used above, for any candidate X.
double continuous_lyapunov_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                    const Eigen::MatrixXd& x);

/// Discrete Lyapunov (Stein) equation A^T X A - X + Q = 0 by the same method: real Schur form,
/// T^T Y T - Y = -U^T Q U solved block by block, refinement. The eigenvalue gap is
/// min |1 - lambda_i lambda_j| and `spectral_abscissa` holds the spectral radius.
LyapunovResult solve_discrete_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                       const LyapunovOptions& options = {});

/// Sylvester equation A X + X B = C (A n x n, B m x m, C n x m) by Bartels-Stewart on the real
/// Schur forms of A and B, with refinement. Singular when A and -B share an eigenvalue; the
/// eigenvalue gap is min |lambda_i(A) + mu_j(B)| and `spectral_abscissa` is not set (NaN).
LyapunovResult solve_sylvester(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                               const Eigen::MatrixXd& c, const LyapunovOptions& options = {});
/// ||A X + X B - C||_F / ((||A||_F + ||B||_F) ||X||_F + ||C||_F)
double sylvester_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                          const Eigen::MatrixXd& c, const Eigen::MatrixXd& x);

/// ||A^T X A - X + Q||_F / ((||A||_F^2 + 1) ||X||_F + ||Q||_F)
double discrete_lyapunov_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                  const Eigen::MatrixXd& x);

}  // namespace afc::design
