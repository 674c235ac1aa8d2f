// Algebraic Riccati equations (DESIGN.md conventions):
//   CARE  A^T X + X A - X G X + Q = 0,  G = B R^{-1} B^T or any symmetric (possibly indefinite) G
//   DARE  A^T X A - X - A^T X B (R + B^T X B)^{-1} B^T X A + Q = 0
// The stabilising solution is returned.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>

#include "afc/design/lyapunov.hpp"

namespace afc::design {

enum class RiccatiStatus {
  kOk,
  kInvalidInput,           ///< sizes, NaN/Inf, asymmetric Q or G, R not positive definite
  kNoStabilisingSolution,  ///< eigenvalues on the stability boundary, or a singular basis
};

/// How solve_dare computes the Schur-type solution that Newton steps then refine.
enum class DareMethod {
  kAuto,              ///< doubling; the generalised Schur (QZ) method when doubling fails
  kDoubling,          ///< structure-preserving doubling only (fails rather than fall back)
  kGeneralisedSchur,  ///< QZ on the symplectic pencil only
};

/// How solve_care computes the solution that Newton steps then refine.
enum class CareMethod {
  /// Hamiltonian Schur method up to n = 16 (the small-matrix routines, cheaper there than any
  /// iteration); above, the matrix sign function, and the Schur method when the sign function
  /// is abandoned (no convergence, a stall, a singular iterate, a basis nearly singular, or a
  /// solution that fails the checks). A basis singular to working precision (reciprocal
  /// condition <= 10 ulp, also in a second iteration with LU instead of Bunch-Kaufman inverses)
  /// is refused as no stabilising solution without the Schur method.
  kAuto,
  kHamiltonianSchur,  ///< Laub's Schur method only
  kSignFunction,      ///< the matrix sign function only (fails rather than fall back)
};

/// The method that produced a RiccatiResult.
enum class RiccatiMethod { kHamiltonianSchur, kDoubling, kGeneralisedSchur, kSignFunction };

struct RiccatiOptions {
  int max_newton_steps = 8;  ///< refinement after the Schur solve (stops when it stops helping)
  /// Newton steps run only while the relative residual is above this; 0 always refines.
  double refinement_threshold = 1e-15;
  /// DARE: ||lambda| - 1| below this counts as on the unit circle (no stabilising solution).
  /// CARE: |Re lambda| below this times ||H|| marks a near-axis spectrum; the solve still runs
  /// and the solution is accepted only if it stabilises A - G X with a relative residual below
  /// 1e-8, with a warning in `reason` (CAREX 2.8 is such a problem).
  double boundary_tolerance = 1e-10;
  DareMethod dare_method = DareMethod::kAuto;
  CareMethod care_method = CareMethod::kAuto;
  /// CARE sign function: at most this many Newton steps of the sign iteration (the problems of
  /// the benchmark suite need 5-14; slow convergence means eigenvalues close to the axis, which
  /// the Schur method handles and reports).
  int max_sign_iterations = 25;
  /// DARE doubling: at most this many doubling steps (each squares the closed-loop contraction;
  /// 40 steps cover spectral radii up to 1 - 3e-11).
  int max_doubling_steps = 40;
  /// Also estimate RiccatiResult::separation (SB02RD's SEP): a real Schur form of the closed-loop
  /// matrix and about five quasi-triangular solves, after the solve.
  bool estimate_separation = false;
};

struct RiccatiResult {
  RiccatiStatus status = RiccatiStatus::kInvalidInput;
  std::string reason;
  Eigen::MatrixXd x;  ///< empty unless kOk
  /// CARE: ||R(X)||_F / (||Q||_F + 2 ||A||_F ||X||_F + ||X||_F^2 ||G||_F);
  /// DARE: ||R(X)||_F / (||Q||_F + ||X||_F + ||A^T X A||_F + ||A^T X B K||_F).
  double relative_residual = 0.0;
  /// CARE: max Re lambda(A - G X) (< 0); DARE: spectral radius of A - B K (< 1). Read off the
  /// stable eigenvalues of the ordered Schur form (they are the closed-loop eigenvalues of the
  /// Schur solution); computed from A - G X (A - B K) itself when the Newton steps moved X by
  /// more than 1e-8 relative (CARE: the sum of the accepted corrections' norms, a bound on the
  /// move) or (CARE) the spectrum is near the imaginary axis, and always for a DARE solved by
  /// doubling. CARE by the sign function: from the Schur form of the first Newton step's
  /// Lyapunov equation (A - G X at the sign solution), or from A - G X if the steps moved X more.
  double closed_loop_abscissa = 0.0;
  int newton_steps = 0;
  RiccatiMethod method = RiccatiMethod::kHamiltonianSchur;
  int doubling_steps = 0;  ///< DARE: doubling steps taken (also when it fell back to QZ)
  /// CARE: sign-function steps taken (also when it fell back to Schur; both iterations' when a
  /// singular basis was checked with LU inverses).
  int sign_iterations = 0;
  /// Reciprocal 1-norm condition number of the n x n system X is solved from (SB02MD's RCOND):
  /// the upper block Y1 of the orthonormal basis [Y1; Y2] of the stable invariant (CARE Schur
  /// method) or deflating (DARE QZ) subspace, X = Y2 Y1^{-1} (exact up to n = 16, LAPACK's
  /// estimate above); for the CARE sign function, the triangular factor of its least-squares
  /// basis [S12; S22 + I]. Values near 1e-14, where afc refuses the basis as singular, warn
  /// that X is ill-determined. NaN for the DARE by doubling, which forms no basis; also set when
  /// the solve failed at or after the basis.
  double basis_rcond = std::numeric_limits<double>::quiet_NaN();
  /// With RiccatiOptions::estimate_separation, on success: an estimate of the separation of the
  /// closed-loop operator on symmetric matrices, sep = min ||L(D)||_F / ||D||_F with L(D) =
  /// A_c^T D + D A_c (CARE, A_c = A - G X) or A_c^T D A_c - D (DARE, A_c = A - B K), as
  /// LyapunovResult::separation. Its reciprocal bounds how much the equation amplifies a
  /// perturbation of Q (||dX|| <= ||dQ|| / sep to first order); a small value marks an
  /// ill-conditioned X. NaN when not estimated.
  double separation = std::numeric_limits<double>::quiet_NaN();
  /// The fallback taken on the way to a solution, empty if none: DARE (kAuto), why doubling was
  /// abandoned for QZ; CARE (kAuto), why the sign function was abandoned for the Schur method,
  /// and how many Newton steps needed a Lyapunov solve of their own because the correction from
  /// the Schur form did not lower the residual.
  std::string fallback;
  bool ok() const { return status == RiccatiStatus::kOk; }
};

/// CARE with G = B R^{-1} B^T, after scaling X = alpha X~ so that alpha G and Q / alpha have equal
/// norms. Up to n = 16 (and with CareMethod::kHamiltonianSchur) Laub's Schur method on the
/// Hamiltonian H = [A -G; -Q -A^T] (ordered real Schur form, stable eigenvalues first); above, by
/// default, the matrix sign function of H (Newton iteration on the symmetric J H with spectral,
/// then determinantal scaling, then (sign H + I) [I; X] = 0 by least squares), whose solution is
/// accepted only if it stabilises A - G X away from the axis and reaches a relative residual of
/// the unit roundoff (1.1e-16); otherwise the Schur method runs and `fallback` says why (a
/// basis singular to working precision is refused directly, see CareMethod::kAuto). Either is
/// followed by Newton-Kleinman refinement with exact line search while the residual is above
/// `refinement_threshold`; the sign function's solution is always offered one exact step, kept if
/// it lowers the residual (it is not backward stable; the step brings its residual to the Schur
/// method's level), within `max_newton_steps` in all.
RiccatiResult solve_care(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                         const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                         const RiccatiOptions& options = {});
/// CARE with a given symmetric G (H-infinity-type equations allow G indefinite).
RiccatiResult solve_care_with_g(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                                const Eigen::MatrixXd& q, const RiccatiOptions& options = {});
/// DARE: by default the structure-preserving doubling algorithm (n x n LU solves and products
/// only; no inverse of A is needed), verified (relative residual, spectral radius of A - B K from
/// its eigenvalues); if it breaks down, does not converge or its solution fails the checks, the
/// generalised Schur form of the symplectic pencil [A 0; -Q I] - lambda [I G; 0 A^T] (LAPACK
/// dgges, eigenvalues inside the unit circle first). Either is followed by Newton-Hewer
/// refinement while the residual is above `refinement_threshold` (each step's Stein equation
/// A_c^T D A_c - D + R(X) = 0 by the squared Smith iteration, products only, or by its Schur form
/// when that does not settle or does not lower the residual). `method` says which ran and
/// `fallback` why doubling was abandoned, if it was.
RiccatiResult solve_dare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                         const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                         const RiccatiOptions& options = {});

/// LQR state feedback K = R^{-1} B^T X from the CARE (u = -K x).
Eigen::MatrixXd lqr_gain(const Eigen::MatrixXd& b, const Eigen::MatrixXd& r,
                         const Eigen::MatrixXd& x);

double care_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q,
                     const Eigen::MatrixXd& x);
double dare_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                     const Eigen::MatrixXd& r, const Eigen::MatrixXd& x);

}  // namespace afc::design
