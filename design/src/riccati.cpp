#include "afc/design/riccati.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "blas.hpp"
#include "care_sign.hpp"
#include "dare_doubling.hpp"
#include "matrix_checks.hpp"
#include "quasi_triangular.hpp"
#include "real_schur.hpp"
#include "schur_reorder.hpp"
#include "separation.hpp"
#include "small_schur.hpp"

// LAPACK (Fortran): ordered real Schur and ordered generalised Schur forms. LOGICAL is int with
// gfortran; one hidden length argument follows per CHARACTER argument.
extern "C" {
void dgees_(const char* jobvs, const char* sort, int (*select)(const double*, const double*),
            const int* n, double* a, const int* lda, int* sdim, double* wr, double* wi, double* vs,
            const int* ldvs, double* work, const int* lwork, int* bwork, int* info, std::size_t,
            std::size_t);
void dgges_(const char* jobvsl, const char* jobvsr, const char* sort,
            int (*selctg)(const double*, const double*, const double*), const int* n, double* a,
            const int* lda, double* b, const int* ldb, int* sdim, double* alphar, double* alphai,
            double* beta, double* vsl, const int* ldvsl, double* vsr, const int* ldvsr,
            double* work, const int* lwork, int* bwork, int* info, std::size_t, std::size_t,
            std::size_t);
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetrs_(const char* trans, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t);
void dgecon_(const char* norm, const int* n, const double* a, const int* lda, const double* anorm,
             double* rcond, double* work, int* iwork, int* info, std::size_t);
}

namespace afc::design {
namespace {

int select_left_half_plane(const double* re, const double* /*im*/) {
  return *re < 0.0 ? 1 : 0;
}
int select_inside_unit_circle(const double* ar, const double* ai, const double* beta) {
  return std::hypot(*ar, *ai) < std::abs(*beta) ? 1 : 0;
}

std::string check_square(const Eigen::MatrixXd& m, Eigen::Index n, const char* name) {
  if (m.rows() != n || m.cols() != n) {
    return std::string(name) + " must be " + std::to_string(n) + "x" + std::to_string(n) +
           " (got " + std::to_string(m.rows()) + "x" + std::to_string(m.cols()) + ")";
  }
  if (!detail::all_finite(m))
    return std::string(name) + " must be finite (found NaN or Inf)";
  return {};
}

bool symmetric(const Eigen::MatrixXd& m) {
  return detail::asymmetry(m) <= 1e-13 * std::max(1.0, m.norm()) * static_cast<double>(m.rows());
}

// Validates A, Q (and B, R, whose Cholesky factor is left in `r_factor`). Empty string when valid.
std::string check_inputs(const Eigen::MatrixXd& a, const Eigen::MatrixXd* b,
                         const Eigen::MatrixXd* r, const Eigen::MatrixXd& q,
                         Eigen::LLT<Eigen::MatrixXd>* r_factor = nullptr) {
  const Eigen::Index n = a.rows();
  if (n == 0 || a.cols() != n)
    return "A must be square and non-empty";
  if (!detail::all_finite(a))
    return "A must be finite (found NaN or Inf)";
  std::string why = check_square(q, n, "Q");
  if (!why.empty())
    return why;
  if (!symmetric(q))
    return "Q must be symmetric";
  if (b != nullptr) {
    if (b->rows() != n || b->cols() == 0)
      return "B must have " + std::to_string(n) + " rows and at least one column";
    if (!detail::all_finite(*b))
      return "B must be finite (found NaN or Inf)";
    why = check_square(*r, b->cols(), "R");
    if (!why.empty())
      return why;
    if (!symmetric(*r))
      return "R must be symmetric";
    r_factor->compute(*r);
    if (r_factor->info() != Eigen::Success)
      return "R must be positive definite";
  }
  return {};
}

Eigen::MatrixXd symmetric_part(const Eigen::MatrixXd& m) {
  return 0.5 * (m + m.transpose());
}

// Averages the two triangles in place (the values of 0.5 (M + M^T), without a temporary).
void symmetrise(Eigen::MatrixXd& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = j + 1; i < m.rows(); ++i)
      m(i, j) = m(j, i) = 0.5 * (m(i, j) + m(j, i));
}

// G = B R^{-1} B^T from the Cholesky factor of R, exactly symmetric.
Eigen::MatrixXd control_weight(const Eigen::MatrixXd& b, const Eigen::LLT<Eigen::MatrixXd>& r) {
  Eigen::MatrixXd g = b * r.solve(b.transpose());
  symmetrise(g);
  return g;
}

// `r` completed as a success with the solution and its relative residual.
RiccatiResult solved(RiccatiResult r, Eigen::MatrixXd x, double relative_residual) {
  r.status = RiccatiStatus::kOk;
  r.x = std::move(x);
  r.relative_residual = relative_residual;
  return r;
}

RiccatiResult no_stabilising_solution(std::string reason, RiccatiResult r = {}) {
  r.status = RiccatiStatus::kNoStabilisingSolution;
  r.reason = std::move(reason);
  return r;
}

// Up to this order the LU factors of Y1 are Eigen's, with the exact 1-norm condition number from
// Y1^{-1}: at these orders LAPACK's dgecon (scaled triangular solves, dlamch queries) costs more
// than the factorisation, and OpenBLAS's dgetrs takes a mutex-guarded buffer on every call.
constexpr int kSmallBasis = 16;
// Y1 with a reciprocal condition number below this is treated as singular.
constexpr double kSingularBasis = 1e-14;

// LU factors of Y1 (partial pivoting), kept by the CARE for its Newton steps: Eigen's up to
// kSmallBasis, LAPACK dgetrf / dgecon (1-norm estimate) / dgetrs on the caller's storage above.
class BasisFactor {
 public:
  /// `lu` (n x n), `pivots` and `iwork` (n) and `work` (4 n) are used only above kSmallBasis.
  BasisFactor(int n, double* lu, int* pivots, int* iwork, double* work)
      : n_(n), lu_(lu), pivots_(pivots), iwork_(iwork), work_(work) {}

  /// Factorises the n x n block Y1 (leading dimension ld); false when it is singular or its
  /// reciprocal 1-norm condition number is below kSingularBasis.
  bool factorise(const double* y1, int ld) {
    using ConstBlock = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
    const ConstBlock block(y1, n_, n_, Eigen::OuterStride<>(ld));
    const double y1_norm = block.cwiseAbs().colwise().sum().maxCoeff();
    if (n_ <= kSmallBasis) {
      small_.compute(block);
      const Eigen::MatrixXd inverse = small_.inverse();
      rcond_ = 1.0 / (y1_norm * inverse.cwiseAbs().colwise().sum().maxCoeff());
      return rcond_ >= kSingularBasis;  // false for NaN too
    }
    Eigen::Map<Eigen::MatrixXd>(lu_, n_, n_) = block;
    int info = 0;
    rcond_ = 0.0;
    dgetrf_(&n_, &n_, lu_, &n_, pivots_, &info);
    if (info != 0)
      return false;
    dgecon_("1", &n_, lu_, &n_, &y1_norm, &rcond_, work_, iwork_, &info, 1);
    return info == 0 && rcond_ >= kSingularBasis;
  }

  /// The reciprocal 1-norm condition number of the last Y1 factorised (exact up to kSmallBasis,
  /// dgecon's estimate above; 0 when Y1 is exactly singular).
  double rcond() const { return rcond_; }

  /// M <- Y1^{-T} M for an n x n M; `scratch` keeps its storage between calls.
  bool solve_transposed(Eigen::MatrixXd& m, Eigen::MatrixXd& scratch) const {
    if (n_ <= kSmallBasis) {
      scratch.noalias() = small_.transpose().solve(m);
      m.swap(scratch);
      return true;
    }
    int info = 0;
    dgetrs_("T", &n_, &n_, lu_, &n_, pivots_, m.data(), &n_, &info, 1);
    return info == 0;
  }

 private:
  int n_;
  double* lu_;
  int* pivots_;
  int* iwork_;
  double* work_;
  double rcond_ = 0.0;
  Eigen::PartialPivLU<Eigen::MatrixXd> small_;
};

// X = Y2 Y1^{-1} from an n-dimensional invariant (or deflating) subspace basis [Y1; Y2], the
// first n columns of a 2n x 2n column-major array with leading dimension 2n (LU of Y1 with
// partial pivoting; X^T = Y1^{-T} Y2^T). Fails when Y1 is singular or ill-conditioned (see
// BasisFactor); `factor` keeps the LU factors of Y1.
bool solution_from_basis(const double* basis, int n, BasisFactor& factor, Eigen::MatrixXd& x,
                         Eigen::MatrixXd& scratch) {
  const int ld = 2 * n;
  if (!factor.factorise(basis, ld))
    return false;
  x = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>(basis + n, n, n,
                                                                 Eigen::OuterStride<>(ld))
          .transpose();  // X^T after the solve; its symmetric part is X's
  if (!factor.solve_transposed(x, scratch))
    return false;
  symmetrise(x);
  return x.allFinite();
}

// The Newton-Kleinman correction N of (A - G X)^T N + N (A - G X) = -R(X) from the Schur form
// already computed, without a new one: the stable invariant subspace [U11; U21] of the
// Hamiltonian satisfies A - G X = U11 T11 U11^{-1} for the Schur solution X, so N = U11^{-T} M
// U11^{-1} with T11^T M + M T11 = -U11^T R(X) U11 (quasi-triangular, Bartels-Stewart's back
// substitution only). After a correction the identity holds only to first order, which makes
// this an inexact Newton step; the caller keeps a step only when the residual falls. `u11` is
// the leading n x n block of the Schur vectors (leading dimension 2 n) and `factor` its LU
// factors; `scratch` is work of the caller's that keeps its size between calls.
bool care_correction_from_schur(const Eigen::MatrixXd& t11, const double* u11,
                                const BasisFactor& factor, const Eigen::MatrixXd& rx,
                                Eigen::MatrixXd& scratch, Eigen::MatrixXd& correction) {
  const int n = static_cast<int>(t11.rows()), ld = 2 * n;
  scratch.resize(n, n);
  correction.resize(n, n);
  detail::gemm('N', 'N', n, n, n, -1.0, rx.data(), n, u11, ld, 0.0, scratch.data(), n);
  detail::gemm('T', 'N', n, n, n, 1.0, u11, ld, scratch.data(), n, 0.0, correction.data(), n);
  detail::solve_quasi_triangular_lyapunov(t11, correction);
  if (!factor.solve_transposed(correction, scratch))
    return false;
  correction.transposeInPlace();
  if (!factor.solve_transposed(correction, scratch))
    return false;
  symmetrise(correction);
  return correction.allFinite();
}

// max f(lambda) over the eigenvalues, NaN if any is NaN (so that a failed eigenvalue computation
// fails the stability test instead of vanishing in std::max).
template <typename F>
double largest(const std::vector<std::complex<double>>& values, const F& f) {
  double m = -std::numeric_limits<double>::infinity();
  for (const auto& l : values) {
    const double v = f(l);
    if (std::isnan(v))
      return v;
    m = std::max(m, v);
  }
  return m;
}

// The Newton corrections moved X by less than this (relative, Frobenius): the closed-loop
// eigenvalues of the Schur solution still describe X, to far better than they are needed.
constexpr double kUnmovedSolution = 1e-8;
// Largest relative size of a Newton correction computed from the Hamiltonian's Schur form.
constexpr double kTrustedSchurCorrection = 1e-6;

// R(X) = A^T X + X A - X G X + Q (its symmetric part) into `r`; `gx` is scratch. Both keep their
// storage between calls of the same size.
void care_residual_matrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                          const Eigen::MatrixXd& q, const Eigen::MatrixXd& x, Eigen::MatrixXd& r,
                          Eigen::MatrixXd& gx) {
  // For the symmetric X, A^T X + X A - X G X = N + N^T with N = X (A - G X / 2): two products
  // instead of three (the residual was about 2 % of a CARE at n = 20-64, where the Schur form
  // is LAPACK's).
  const Eigen::Index n = x.rows();
  detail::gemm('N', 'N', 1.0, g, x, 0.0, gx);
  gx = a - 0.5 * gx;
  detail::gemm('N', 'N', 1.0, x, gx, 0.0, r);
  // The symmetric part of Q + N + N^T in one pass over the upper triangle, mirrored.
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < j; ++i)
      r(i, j) = r(j, i) = r(i, j) + r(j, i) + 0.5 * (q(i, j) + q(j, i));
    r(j, j) = 2.0 * r(j, j) + q(j, j);
  }
}

// The step length t in [0, 2] that minimises f(t) = ||(1 - t) R - t^2 V||_F^2 (Benner & Byers'
// exact line search), from <R, R>, <R, V> and <V, V>: f is a quartic, so the best of a coarse
// grid is polished by Newton's method on f' (a cubic), kept only if it lowers f.
double exact_line_search(double rr, double rv, double vv) {
  auto f = [&](double t) {
    return (1 - t) * (1 - t) * rr - 2 * (1 - t) * t * t * rv + t * t * t * t * vv;
  };
  double best_t = 1.0, best_f = f(1.0);
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.1 * i;
    if (f(t) < best_f)
      best_f = f(t), best_t = t;
  }
  double t = best_t;
  for (int iteration = 0; iteration < 6; ++iteration) {
    // f'(t) = -2 (1 - t) rr - 2 (2 t - 3 t^2) rv + 4 t^3 vv; f''(t) = 2 rr - 2 (2 - 6 t) rv +
    // 12 t^2 vv.
    const double d1 = -2 * (1 - t) * rr - 2 * (2 * t - 3 * t * t) * rv + 4 * t * t * t * vv;
    const double d2 = 2 * rr - 2 * (2 - 6 * t) * rv + 12 * t * t * vv;
    if (!(d2 > 0.0))
      break;
    t = std::clamp(t - d1 / d2, 0.0, 2.0);
  }
  return f(t) < best_f ? t : best_t;
}

// The norms the CARE's relative residual is scaled by.
struct CareScale {
  double q_norm, a_norm, g_norm;
  double relative(const Eigen::MatrixXd& x, const Eigen::MatrixXd& residual_matrix) const {
    const double squared = x.squaredNorm();
    const double scale = q_norm + 2.0 * a_norm * std::sqrt(squared) + squared * g_norm;
    return scale > 0.0 ? residual_matrix.norm() / scale : residual_matrix.norm();
  }
};

// What the Schur method hands to the Newton steps: the ordered Schur form of the (scaled)
// Hamiltonian, whose leading block and vectors give the correction without a new Schur form.
struct SchurCorrectionSource {
  const double* t;  ///< the 2n x 2n quasi-triangular T (leading dimension 2n)
  const double* u;  ///< the Schur vectors (leading dimension 2n)
  const BasisFactor* factor;
};

struct NewtonOutcome {
  int steps = 0;
  int exact_steps = 0;  ///< steps that solved a Lyapunov equation of their own
  double moved = 0.0;   ///< sum of the accepted corrections' norms (a bound on the move)
  /// max Re lambda(A - G X) at the X the first exact step started from (its Lyapunov solve's
  /// spectral abscissa); NaN when no exact step ran.
  double first_exact_abscissa = std::numeric_limits<double>::quiet_NaN();
};

// Newton-Kleinman with exact line search (Benner & Byers 1998): N solves
// (A - G X)^T N + N (A - G X) = -R(X); then R(X + t N) = (1 - t) R(X) - t^2 N G N. With a Schur
// form (`schur` not null) each step first tries the correction from it (no new Schur form); only
// if that does not lower the residual, the exact step with a Lyapunov solve of its own. `x`, its
// residual matrix `rx` and relative residual `residual` are updated in place; steps run while the
// residual is above the threshold and a step lowers it.
NewtonOutcome refine_care(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                          const Eigen::MatrixXd& q, const CareScale& scale,
                          const RiccatiOptions& options, const SchurCorrectionSource* schur,
                          Eigen::MatrixXd& x, Eigen::MatrixXd& rx, double& residual) {
  NewtonOutcome out;
  const Eigen::Index n = a.rows();
  Eigen::MatrixXd candidate_rx, gx, closed_loop, gn, v, dn, candidate, t11, scratch;
  for (int step = 0; step < options.max_newton_steps && residual > options.refinement_threshold;
       ++step) {
    if (step == 0 && schur != nullptr)
      t11 = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>(schur->t, n, n,
                                                                       Eigen::OuterStride<>(2 * n));
    bool improved = false;
    for (const bool from_schur : {true, false}) {
      if (from_schur) {
        if (schur == nullptr ||
            !care_correction_from_schur(t11, schur->u, *schur->factor, rx, scratch, dn))
          continue;
      } else {
        closed_loop = a;
        detail::gemm('N', 'N', -1.0, g, x, 1.0, closed_loop);
        LyapunovResult l = solve_continuous_lyapunov(closed_loop, rx);
        if (!l.ok())
          break;
        if (out.exact_steps == 0 && std::isnan(out.first_exact_abscissa))
          out.first_exact_abscissa = l.spectral_abscissa;
        dn = std::move(l.x);
      }
      // The Schur-form correction is exact only at the Schur solution; a large one (an
      // ill-conditioned problem) is not trusted and the exact step is tried instead. Near the
      // solution the full step is what the line search would choose (to O(||N||^2)), so the
      // correction is taken whole, without the two products of the search; the exact step
      // keeps the search (Newton-Kleinman far from the solution needs it).
      double best_t = 1.0;
      if (!from_schur) {
        detail::gemm('N', 'N', 1.0, g, dn, 0.0, gn);
        detail::gemm('N', 'N', 1.0, dn, gn, 0.0, v);
        best_t =
            exact_line_search(rx.squaredNorm(), (rx.array() * v.array()).sum(), v.squaredNorm());
      }
      const double step_norm = best_t * dn.norm();
      if (from_schur && step_norm > kTrustedSchurCorrection * x.norm())
        continue;
      candidate = x + best_t * dn;
      symmetrise(candidate);
      care_residual_matrix(a, g, q, candidate, candidate_rx, gx);
      const double candidate_residual = scale.relative(candidate, candidate_rx);
      if (candidate_residual < residual) {
        x.swap(candidate);
        rx.swap(candidate_rx);
        residual = candidate_residual;
        out.moved += step_norm;
        out.exact_steps += from_schur ? 0 : 1;
        improved = true;
        break;
      }
    }
    if (!improved)
      break;
    out.steps = step + 1;
  }
  return out;
}

// max Re lambda(A - G X), from its eigenvalues.
double closed_loop_abscissa(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                            const Eigen::MatrixXd& x) {
  Eigen::MatrixXd closed_loop = a;
  detail::gemm('N', 'N', -1.0, g, x, 1.0, closed_loop);
  return largest(detail::eigenvalues(closed_loop),
                 [](const auto& lambda) { return lambda.real(); });
}

// Scaling X = alpha X~: A^T X~ + X~ A - X~ (alpha G) X~ + Q / alpha = 0, so that alpha G and
// Q / alpha have equal norms.
double care_scaling(double g_norm, double q_norm) {
  return g_norm > 0.0 && q_norm > 0.0 ? std::sqrt(q_norm / g_norm) : 1.0;
}

// The Frobenius norm of the scaled Hamiltonian, at least 1: the scale of the near-axis test.
double scaled_hamiltonian_norm(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                               const Eigen::MatrixXd& q, double alpha) {
  return std::max(1.0, std::sqrt(a.squaredNorm() * 2 + alpha * alpha * g.squaredNorm() +
                                 q.squaredNorm() / (alpha * alpha)));
}

// Relative residual the sign-function solution must reach (after its Newton steps) to be
// accepted: the unit roundoff (2^-53), the level a backward stable method reaches; above it the
// Schur method is used. After the forced Newton step the well-conditioned problems end at
// 1e-19-1e-17 (every sign-function row of the benchmark). Ill-conditioned ones can end near
// 2e-16 (a rank-2 Q, X of norm 1e11: the Newton steps stall on their ill-conditioned Lyapunov
// equations), where the Schur method reaches 7e-18: the error the sign iteration's
// Bunch-Kaufman inverses left is then more than the steps can remove.
constexpr double kSignAcceptedResidual = 0.5 * std::numeric_limits<double>::epsilon();

// A least-squares basis with a reciprocal condition number at most this (10 ulp) is singular to
// working precision: no method could tell it from a singular one, and the Schur method's own
// test (rcond of Y1 below 1e-14) would refuse it as well, so the sign function's refusal stands
// once the iteration with LU inverses has confirmed it (see care_by_sign_function). Between this
// and the sign function's threshold the Schur method decides.
constexpr double kConclusivelySingularBasis = 10.0 * std::numeric_limits<double>::epsilon();

// The CARE by the matrix sign function (care_sign.hpp), refined by exact Newton-Kleinman steps
// and checked: X must stabilise A - G X with every closed-loop eigenvalue farther from the axis
// than the near-axis tolerance (near-axis problems are left to the Schur method, which reports
// them) and reach kSignAcceptedResidual. On failure the result says why in `reason`, and
// `conclusive` whether the failure shows that there is no stabilising solution (a converged
// iteration whose basis is singular to working precision).
RiccatiResult care_by_sign_function(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                                    const Eigen::MatrixXd& q, const RiccatiOptions& options,
                                    bool& conclusive) {
  conclusive = false;
  RiccatiResult result;
  result.method = RiccatiMethod::kSignFunction;
  const CareScale scale{q.norm(), a.norm(), g.norm()};
  const double alpha = care_scaling(scale.g_norm, scale.q_norm);
  Eigen::MatrixXd x;
  detail::SignFunctionSolution sign = detail::care_from_sign_function(
      a, alpha * g, q / alpha, options.max_sign_iterations, detail::SignInverse::kBunchKaufman, x);
  result.sign_iterations = sign.iterations;
  if (!sign.ok && sign.singular_basis && sign.basis_rcond <= kConclusivelySingularBasis) {
    const std::string bunch_kaufman = sign.why_not;
    // A refusal stands only if the iteration with LU inverses confirms it. In this range the
    // basis condition numbers of numerically unstabilisable problems scatter over decades with
    // the rounding of the iteration: on 150 random CAREs, one with a stabilising solution (which
    // the Schur method and SLICOT find, Y1 rcond 2.2e-14) had 1.2e-15 with Bunch-Kaufman and
    // 9.2e-15 with LU inverses; no problem refused by the LU iteration was solvable.
    sign = detail::care_from_sign_function(a, alpha * g, q / alpha, options.max_sign_iterations,
                                           detail::SignInverse::kLu, x);
    result.sign_iterations += sign.iterations;
    if (!sign.ok && !sign.singular_basis)
      sign.why_not = bunch_kaufman + " (Bunch-Kaufman inverses); with LU inverses, " + sign.why_not;
  }
  result.basis_rcond = sign.basis_rcond;
  if (!sign.ok) {
    conclusive = sign.singular_basis && sign.basis_rcond <= kConclusivelySingularBasis;
    return no_stabilising_solution(
        conclusive ? sign.why_not + ": no stabilising solution (is (A, B) stabilisable?)"
                   : "matrix sign function: " + sign.why_not,
        result);
  }
  x *= alpha;
  Eigen::MatrixXd rx, gx;
  care_residual_matrix(a, g, q, x, rx, gx);
  double residual = scale.relative(x, rx);
  // One exact Newton step is always taken: the sign function is not backward stable, and on 72
  // random CAREs (n = 17-80) its unrefined solution had residuals up to 290 times SLICOT's (170
  // times the Schur method's), all below the refinement threshold; after the step, at most 3
  // times SLICOT's. The step's Lyapunov solve also provides the closed-loop eigenvalues. Further
  // steps follow the usual rule.
  RiccatiOptions forced = options;
  forced.refinement_threshold = 0.0;
  forced.max_newton_steps = std::min(1, options.max_newton_steps);
  NewtonOutcome newton = refine_care(a, g, q, scale, forced, nullptr, x, rx, residual);
  // Only a kept step can be followed by more (a rejected one would be solved again, identically),
  // and all steps together stay within max_newton_steps.
  if (newton.steps > 0) {
    RiccatiOptions rest = options;
    rest.max_newton_steps = options.max_newton_steps - newton.steps;
    const NewtonOutcome more = refine_care(a, g, q, scale, rest, nullptr, x, rx, residual);
    newton.steps += more.steps;
    newton.exact_steps += more.exact_steps;
    newton.moved += more.moved;
  }
  result.newton_steps = newton.steps;
  // The first exact step's Lyapunov solve has the closed-loop eigenvalues of the X it started
  // from; they still describe X when the steps moved it by less than kUnmovedSolution.
  result.closed_loop_abscissa =
      !std::isnan(newton.first_exact_abscissa) && newton.moved <= kUnmovedSolution * x.norm()
          ? newton.first_exact_abscissa
          : closed_loop_abscissa(a, g, x);
  const double near_axis = options.boundary_tolerance * scaled_hamiltonian_norm(a, g, q, alpha);
  char why[200];
  if (!(result.closed_loop_abscissa < 0.0)) {
    std::snprintf(why, sizeof why,
                  "matrix sign function: the solution does not stabilise A - G X (closed-loop "
                  "abscissa %.3g)",
                  result.closed_loop_abscissa);
    return no_stabilising_solution(why, result);
  }
  if (-result.closed_loop_abscissa <= near_axis) {
    std::snprintf(why, sizeof why,
                  "matrix sign function: closed-loop eigenvalues within %.3g of the axis",
                  -result.closed_loop_abscissa);
    return no_stabilising_solution(why, result);
  }
  if (!(residual <= kSignAcceptedResidual)) {
    std::snprintf(why, sizeof why,
                  "matrix sign function: relative residual %.3g after %d Newton "
                  "steps",
                  residual, newton.steps);
    return no_stabilising_solution(why, result);
  }
  return solved(std::move(result), std::move(x), residual);
}

// The CARE by Laub's Schur method on the scaled Hamiltonian, refined by Newton steps and checked.
RiccatiResult care_by_schur(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                            const Eigen::MatrixXd& q, const RiccatiOptions& options) {
  RiccatiResult result;
  const int n = static_cast<int>(a.rows()), m = 2 * n;
  // Every array of the Schur solve lives in one block of doubles and one of integers: at the
  // orders where a CARE takes microseconds, a dozen separate allocations are a visible part of it.
  int sdim = 0, info = 0, lwork = detail::workspace_without_query(m);
  const std::size_t mm = static_cast<std::size_t>(m) * m, nn = static_cast<std::size_t>(n) * n;
  // Not value-initialised: every entry is written before it is read (zeroing them was 3 % of a
  // 2 x 2 CARE).
  const std::unique_ptr<double[]> doubles(
      new double[2 * mm + 2 * static_cast<std::size_t>(m) + nn + static_cast<std::size_t>(lwork)]);
  const std::unique_ptr<int[]> ints(new int[static_cast<std::size_t>(m + 2 * n)]);
  double* const h_data = doubles.get();
  double* const vs = h_data + mm;
  double* const wr = vs + mm;
  double* const wi = wr + m;
  double* const y1_lu = wi + m;
  double* work = y1_lu + nn;
  int* const bwork = ints.get();
  int* const pivots = bwork + m;
  int* const iwork = pivots + n;

  const CareScale scale{q.norm(), a.norm(), g.norm()};
  const double alpha = care_scaling(scale.g_norm, scale.q_norm);
  Eigen::Map<Eigen::MatrixXd> h(h_data, m, m);
  h << a, -alpha * g, -q / alpha, -a.transpose();

  // Ordered real Schur form of the Hamiltonian: its stable invariant subspace gives X. Up to
  // n = 16 by the small-matrix routines (a fraction of dgees' cost there); LAPACK when they
  // decline, on the Hamiltonian formed again.
  const bool small = m <= detail::kSmallSchurMaxOrder &&
                     detail::small_real_schur(m, h_data, vs, wr, wi, true, &sdim);
  if (!small && m <= detail::kSmallSchurMaxOrder)
    h << a, -alpha * g, -q / alpha, -a.transpose();
  std::vector<double> large_work;  // only where LAPACK's blocking wants more than `work`
  if (!small && m > detail::kSkipWorkspaceQueryUpTo) {
    double query = 0.0;
    int query_size = -1;
    dgees_("V", "S", select_left_half_plane, &m, h_data, &m, &sdim, wr, wi, vs, &m, &query,
           &query_size, bwork, &info, 1, 1);
    if (static_cast<int>(query) > lwork) {
      lwork = static_cast<int>(query);
      large_work.resize(static_cast<std::size_t>(lwork));
      work = large_work.data();
    }
  }
  // Above that order: dgees unordered, then the windowed reordering (schur_reorder.hpp), which
  // costs less than dgees' own (dtrsen); dgees with its ordering when a swap fails.
  if (!small) {
    dgees_("V", "N", select_left_half_plane, &m, h_data, &m, &sdim, wr, wi, vs, &m, work, &lwork,
           bwork, &info, 1, 1);
    if (info == 0 && detail::reorder_stable_first(m, h_data, vs, &sdim)) {
      detail::standardised_eigenvalues(m, h_data, m, wr, wi);
    } else if (info == 0) {
      h << a, -alpha * g, -q / alpha, -a.transpose();
      dgees_("V", "S", select_left_half_plane, &m, h_data, &m, &sdim, wr, wi, vs, &m, work, &lwork,
             bwork, &info, 1, 1);
    }
  }
  if (info != 0 && info != m + 2) {
    return no_stabilising_solution("LAPACK dgees failed (info " + std::to_string(info) + ")");
  }
  double closest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i)
    closest = std::min(closest, std::abs(wr[i]));
  const double h_norm = scaled_hamiltonian_norm(a, g, q, alpha);
  // Eigenvalues within the tolerance of the axis are not rejected outright: CAREX 2.8 has a
  // stabilising solution with Hamiltonian eigenvalues within 1e-10 ||H|| of it. The split must
  // be n / n, and the solution must pass the residual and closed-loop checks below; a near-axis
  // spectrum is reported in `reason` as an ill-conditioning warning.
  if (sdim != n || closest == 0.0) {
    return no_stabilising_solution(
        "the Hamiltonian has eigenvalues on (or within " + std::to_string(closest) +
        " of) the imaginary axis: no stabilising solution (is (A, B) stabilisable and (Q, A) "
        "detectable?)");
  }
  const bool near_axis = closest <= options.boundary_tolerance * h_norm;
  Eigen::MatrixXd x(n, n), scratch;
  BasisFactor factor(n, y1_lu, pivots, iwork, work);
  const bool basis_ok = solution_from_basis(vs, n, factor, x, scratch);
  result.basis_rcond = factor.rcond();
  if (!basis_ok) {
    return no_stabilising_solution(
        "the stable invariant subspace has a singular upper block: no stabilising solution",
        result);
  }
  x *= alpha;

  // The residual matrix of the current X is kept: it is the right-hand side of the next step.
  Eigen::MatrixXd rx, gx;
  care_residual_matrix(a, g, q, x, rx, gx);
  double residual = scale.relative(x, rx);
  const SchurCorrectionSource schur{h_data, vs, &factor};
  const NewtonOutcome newton = refine_care(a, g, q, scale, options, &schur, x, rx, residual);
  result.newton_steps = newton.steps;
  if (newton.exact_steps > 0) {
    result.fallback = std::to_string(newton.exact_steps) + " of " + std::to_string(newton.steps) +
                      " Newton steps solved a Lyapunov equation of their own (the correction "
                      "from the Schur form did not lower the residual)";
  }
  // The closed-loop eigenvalues of the Schur solution are the stable Hamiltonian eigenvalues
  // (A - G Y2 Y1^{-1} = Y1 T11 Y1^{-1}), already computed; they are recomputed from A - G X when
  // the spectrum is near the axis or the Newton steps moved X noticeably.
  result.closed_loop_abscissa = -std::numeric_limits<double>::infinity();
  if (near_axis || newton.moved > kUnmovedSolution * x.norm()) {
    result.closed_loop_abscissa = closed_loop_abscissa(a, g, x);
  } else {
    for (int i = 0; i < n; ++i)
      result.closed_loop_abscissa = std::max(result.closed_loop_abscissa, wr[i]);
  }
  if (!(result.closed_loop_abscissa < 0.0)) {
    return no_stabilising_solution(
        near_axis ? "the Hamiltonian has eigenvalues on (or within " + std::to_string(closest) +
                        " of) the imaginary axis: no stabilising solution (is (A, B) "
                        "stabilisable and (Q, A) detectable?)"
                  : "the computed solution does not stabilise A - G X",
        result);
  }
  if (near_axis && residual > 1e-8) {
    return no_stabilising_solution(
        "the Hamiltonian has eigenvalues within " + std::to_string(closest) +
            " of the imaginary axis and the solution's relative residual is " +
            std::to_string(residual) + ": no reliable stabilising solution",
        result);
  }
  if (near_axis) {
    char warning[160];
    std::snprintf(warning, sizeof warning,
                  "warning: Hamiltonian eigenvalues within %.3g of the imaginary axis (ill-"
                  "conditioned; closed-loop abscissa %.3g)",
                  closest, result.closed_loop_abscissa);
    result.reason = warning;
  }
  return solved(std::move(result), std::move(x), residual);
}

// The method choice of RiccatiOptions::care_method: the sign function first above the small
// Schur order (kAuto), the Schur method when it is abandoned (unless its failure was conclusive),
// with the reason in `fallback`.
RiccatiResult care_core(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                        const Eigen::MatrixXd& q, const RiccatiOptions& options) {
  const bool sign_first =
      options.care_method == CareMethod::kSignFunction ||
      (options.care_method == CareMethod::kAuto && 2 * a.rows() > detail::kSmallSchurMaxOrder);
  if (!sign_first)
    return care_by_schur(a, g, q, options);
  bool conclusive = false;
  RiccatiResult by_sign = care_by_sign_function(a, g, q, options, conclusive);
  if (by_sign.ok() || conclusive || options.care_method == CareMethod::kSignFunction)
    return by_sign;
  RiccatiResult by_schur = care_by_schur(a, g, q, options);
  by_schur.sign_iterations = by_sign.sign_iterations;
  const std::string abandoned = by_sign.reason + "; handed to the Hamiltonian Schur method";
  by_schur.fallback = by_schur.fallback.empty() ? abandoned : abandoned + "; " + by_schur.fallback;
  return by_schur;
}

// RiccatiOptions::estimate_separation: sep of the closed-loop Lyapunov (CARE) or Stein (DARE)
// operator on symmetric matrices, from a real Schur form of the closed-loop matrix.
RiccatiResult with_separation(RiccatiResult result, const Eigen::MatrixXd& closed_loop,
                              detail::LyapunovOperator kind) {
  const detail::RealSchurForm f = detail::real_schur(closed_loop);
  result.separation = f.ok ? detail::estimate_symmetric_separation(f.t, kind)
                           : std::numeric_limits<double>::quiet_NaN();
  return result;
}

RiccatiResult care_with_diagnostics(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                                    const Eigen::MatrixXd& q, const RiccatiOptions& options) {
  RiccatiResult result = care_core(a, g, q, options);
  if (!result.ok() || !options.estimate_separation)
    return result;
  Eigen::MatrixXd closed_loop = a;
  detail::gemm('N', 'N', -1.0, g, result.x, 1.0, closed_loop);
  return with_separation(std::move(result), closed_loop, detail::LyapunovOperator::kContinuous);
}

}  // namespace

double care_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q,
                     const Eigen::MatrixXd& x) {
  const double scale = q.norm() + 2.0 * a.norm() * x.norm() + x.squaredNorm() * g.norm();
  Eigen::MatrixXd residual_matrix, gx;
  care_residual_matrix(a, g, q, x, residual_matrix, gx);
  const double r = residual_matrix.norm();
  return scale > 0.0 ? r / scale : r;
}

Eigen::MatrixXd lqr_gain(const Eigen::MatrixXd& b, const Eigen::MatrixXd& r,
                         const Eigen::MatrixXd& x) {
  return r.llt().solve(b.transpose() * x);
}

RiccatiResult solve_care(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                         const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                         const RiccatiOptions& options) {
  RiccatiResult result;
  Eigen::LLT<Eigen::MatrixXd> r_factor;
  result.reason = check_inputs(a, &b, &r, q, &r_factor);
  if (!result.reason.empty())
    return result;
  const Eigen::MatrixXd g = control_weight(b, r_factor);
  return care_with_diagnostics(a, g, q, options);
}

RiccatiResult solve_care_with_g(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                                const Eigen::MatrixXd& q, const RiccatiOptions& options) {
  RiccatiResult result;
  result.reason = check_inputs(a, nullptr, nullptr, q);
  if (result.reason.empty())
    result.reason = check_square(g, a.rows(), "G");
  if (result.reason.empty() && !symmetric(g))
    result.reason = "G must be symmetric";
  if (!result.reason.empty())
    return result;
  return care_with_diagnostics(a, g, q, options);
}

double dare_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                     const Eigen::MatrixXd& r, const Eigen::MatrixXd& x) {
  Eigen::MatrixXd btx, btxa, xa, atxa, atxb, feedback;
  detail::gemm('T', 'N', 1.0, b, x, 0.0, btx);
  detail::gemm('N', 'N', 1.0, btx, a, 0.0, btxa);
  const Eigen::MatrixXd k = (r + btx * b).ldlt().solve(btxa);
  detail::gemm('N', 'N', 1.0, x, a, 0.0, xa);
  detail::gemm('T', 'N', 1.0, a, xa, 0.0, atxa);
  detail::gemm('T', 'N', 1.0, btxa, k, 0.0, feedback);  // A^T X B K
  const Eigen::MatrixXd res = symmetric_part(atxa - x - feedback + q);
  const double scale = q.norm() + x.norm() + atxa.norm() + feedback.norm();
  return scale > 0.0 ? res.norm() / scale : res.norm();
}

namespace {

// The DARE at one X, with what a Newton-Hewer step needs: K = (R + B^T X B)^{-1} B^T X A, the
// closed loop A_c = A - B K and the residual matrix R(X) = A^T X A - X - A^T X B K + Q (its
// symmetric part), with the relative residual of dare_residual(). The members keep their storage
// from one X to the next.
struct DareEvaluation {
  Eigen::MatrixXd k, closed_loop, residual;
  double relative = 0.0;
  Eigen::MatrixXd btx, btxa, xa, atxa, feedback;
  Eigen::LDLT<Eigen::MatrixXd> weight;

  void evaluate(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                const Eigen::MatrixXd& r, const Eigen::MatrixXd& x) {
    detail::gemm('T', 'N', 1.0, b, x, 0.0, btx);
    detail::gemm('N', 'N', 1.0, btx, a, 0.0, btxa);
    weight.compute(r + btx * b);
    k = weight.solve(btxa);
    detail::gemm('N', 'N', 1.0, x, a, 0.0, xa);
    detail::gemm('T', 'N', 1.0, a, xa, 0.0, atxa);
    detail::gemm('T', 'N', 1.0, btxa, k, 0.0, feedback);  // A^T X B K
    residual = atxa - x - feedback + q;
    symmetrise(residual);
    const double scale = q.norm() + x.norm() + atxa.norm() + feedback.norm();
    relative = scale > 0.0 ? residual.norm() / scale : residual.norm();
    closed_loop = a;
    detail::gemm('N', 'N', -1.0, b, k, 1.0, closed_loop);
  }
};

// The Newton-Hewer correction D: X + D is the Newton-Hewer iterate, A_c^T (X + D) A_c - (X + D) +
// Q + K^T R K = 0, and since A_c^T X A_c + K^T R K - X + Q = R(X) for K = K(X), D solves the Stein
// equation A_c^T D A_c - D + R(X) = 0. Its solution sum_j (A_c^T)^j R(X) A_c^j by the squared
// Smith iteration D <- D + M^T D M, M <- M^2 (M = A_c at first) takes products only and as many
// steps as the doubling did (both square the closed loop each step). False when it does not
// settle within `max_steps` (the caller then solves the Stein equation by its Schur form).
bool newton_hewer_correction_by_smith(const DareEvaluation& e, int max_steps, Eigen::MatrixXd& d,
                                      Eigen::MatrixXd& m, Eigen::MatrixXd& dm,
                                      Eigen::MatrixXd& scratch) {
  const double eps = std::numeric_limits<double>::epsilon();
  d = e.residual;
  m = e.closed_loop;
  for (int step = 0; step < max_steps; ++step) {
    detail::gemm('N', 'N', 1.0, d, m, 0.0, dm);
    detail::gemm('T', 'N', 1.0, m, dm, 0.0, scratch);  // M^T D M
    d += scratch;
    symmetrise(d);
    if (!d.allFinite())
      return false;
    if (scratch.norm() <= eps * d.norm())
      return true;
    detail::gemm('N', 'N', 1.0, m, m, 0.0, scratch);
    m.swap(scratch);
  }
  return false;
}

// Newton-Hewer refinement while the relative residual is above the threshold and keeps falling;
// each step takes the correction from the squared Smith iteration and, when that fails or does
// not lower the residual, X+ from a Schur-form solve of A_c^T X+ A_c - X+ + Q + K^T R K = 0.
// On return `e` holds the evaluation of the final x (its residual, gain and closed loop).
void refine_dare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                 const Eigen::MatrixXd& r, const RiccatiOptions& options, Eigen::MatrixXd& x,
                 DareEvaluation& e, int& steps) {
  e.evaluate(a, b, q, r, x);
  DareEvaluation candidate_e;
  Eigen::MatrixXd candidate, d, m, dm, scratch;
  const int smith_steps = std::max(options.max_doubling_steps, 1);
  for (int step = 0; step < options.max_newton_steps && e.relative > options.refinement_threshold;
       ++step) {
    bool improved = false;
    for (const bool by_smith : {true, false}) {
      if (by_smith) {
        if (!newton_hewer_correction_by_smith(e, smith_steps, d, m, dm, scratch))
          continue;
        candidate = x + d;
      } else {
        const LyapunovResult s =
            solve_discrete_lyapunov(e.closed_loop, symmetric_part(q + e.k.transpose() * r * e.k));
        if (!s.ok())
          break;
        candidate = s.x;
      }
      candidate_e.evaluate(a, b, q, r, candidate);
      if (candidate_e.relative < e.relative) {
        x.swap(candidate);
        std::swap(e, candidate_e);
        improved = true;
        break;
      }
    }
    if (!improved)
      break;
    steps = step + 1;
  }
}

// Spectral radius of the closed loop from its eigenvalues (NaN when they could not be computed).
double spectral_radius(const Eigen::MatrixXd& m) {
  return largest(detail::eigenvalues(m), [](const auto& lambda) { return std::abs(lambda); });
}

// A doubling solution is kept when it is finite, stabilises A - B K (checked on the eigenvalues,
// with the same unit-circle margin as the QZ method) and its relative residual is below this; a
// solution that is accurate but fails it is recomputed by QZ rather than returned.
constexpr double kDoublingAcceptedResidual = 1e-12;

RiccatiResult dare_by_doubling(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                               const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                               const Eigen::MatrixXd& g, const RiccatiOptions& options) {
  RiccatiResult result;
  result.method = RiccatiMethod::kDoubling;
  detail::DoublingResult d = detail::solve_dare_by_doubling(a, g, q, options.max_doubling_steps);
  result.doubling_steps = d.iterations;
  if (!d.converged) {
    result.status = RiccatiStatus::kNoStabilisingSolution;
    result.reason = d.reason;
    return result;
  }
  Eigen::MatrixXd x = std::move(d.x);
  DareEvaluation e;
  refine_dare(a, b, q, r, options, x, e, result.newton_steps);
  const double residual = e.relative;
  result.closed_loop_abscissa = spectral_radius(e.closed_loop);
  if (!(result.closed_loop_abscissa < 1.0 - options.boundary_tolerance) ||
      !(residual <= kDoublingAcceptedResidual)) {
    char why[160];
    std::snprintf(why, sizeof why,
                  "the doubling solution fails the checks (spectral radius of A - B K %.3g, "
                  "relative residual %.3g)",
                  result.closed_loop_abscissa, residual);
    result.status = RiccatiStatus::kNoStabilisingSolution;
    result.reason = why;
    return result;
  }
  return solved(std::move(result), std::move(x), residual);
}

RiccatiResult dare_by_generalised_schur(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                        const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                                        const Eigen::MatrixXd& g, const RiccatiOptions& options) {
  RiccatiResult result;
  result.method = RiccatiMethod::kGeneralisedSchur;
  const int n = static_cast<int>(a.rows()), m = 2 * n;
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(m, m), mm = Eigen::MatrixXd::Zero(m, m);
  l.topLeftCorner(n, n) = a;
  l.bottomLeftCorner(n, n) = -q;
  l.bottomRightCorner(n, n).setIdentity();
  mm.topLeftCorner(n, n).setIdentity();
  mm.topRightCorner(n, n) = g;
  mm.bottomRightCorner(n, n) = a.transpose();

  int sdim = 0, info = 0, lwork = -1;
  std::vector<double> ar(m), ai(m), beta(m);
  Eigen::MatrixXd vsl(m, m), vsr(m, m);
  std::vector<int> bwork(m);
  double query = 0.0;
  if (m > detail::kSkipWorkspaceQueryUpTo) {
    dgges_("N", "V", "S", select_inside_unit_circle, &m, l.data(), &m, mm.data(), &m, &sdim,
           ar.data(), ai.data(), beta.data(), vsl.data(), &m, vsr.data(), &m, &query, &lwork,
           bwork.data(), &info, 1, 1, 1);
  }
  lwork = std::max(detail::workspace_without_query(m), static_cast<int>(query));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgges_("N", "V", "S", select_inside_unit_circle, &m, l.data(), &m, mm.data(), &m, &sdim,
         ar.data(), ai.data(), beta.data(), vsl.data(), &m, vsr.data(), &m, work.data(), &lwork,
         bwork.data(), &info, 1, 1, 1);
  if (info != 0 && info != m + 2) {
    return no_stabilising_solution("LAPACK dgges failed (info " + std::to_string(info) + ")");
  }
  double closest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) {
    closest =
        std::min(closest, std::abs(std::hypot(ar[i], ai[i]) - std::abs(beta[i])) /
                              std::max({std::hypot(ar[i], ai[i]), std::abs(beta[i]), 1e-300}));
  }
  if (closest <= options.boundary_tolerance || sdim != n) {
    return no_stabilising_solution(
        "the symplectic pencil has eigenvalues on (or within " + std::to_string(closest) +
        " of) the unit circle: no stabilising solution (is (A, B) stabilisable and (Q, A) "
        "detectable?)");
  }
  Eigen::MatrixXd x(n, n), lu(n, n), scratch;
  std::vector<int> pivots(static_cast<std::size_t>(2 * n));
  BasisFactor factor(n, lu.data(), pivots.data(), pivots.data() + n, work.data());
  const bool basis_ok = solution_from_basis(vsr.data(), n, factor, x, scratch);
  result.basis_rcond = factor.rcond();
  if (!basis_ok) {
    return no_stabilising_solution(
        "the stable deflating subspace has a singular upper block: no stabilising solution",
        result);
  }
  const Eigen::MatrixXd schur_solution = x;
  DareEvaluation e;
  refine_dare(a, b, q, r, options, x, e, result.newton_steps);
  const double residual = e.relative;
  // As for the CARE: the stable pencil eigenvalues are those of A - B K for the Schur solution.
  result.closed_loop_abscissa = 0.0;
  if ((x - schur_solution).norm() > kUnmovedSolution * x.norm()) {
    result.closed_loop_abscissa = spectral_radius(e.closed_loop);
  } else {
    for (int i = 0; i < n; ++i)
      result.closed_loop_abscissa =
          std::max(result.closed_loop_abscissa, std::hypot(ar[i], ai[i]) / std::abs(beta[i]));
  }
  if (!(result.closed_loop_abscissa < 1.0)) {
    return no_stabilising_solution("the computed solution does not stabilise A - B K", result);
  }
  return solved(std::move(result), std::move(x), residual);
}

}  // namespace

namespace {

// The method choice of RiccatiOptions::dare_method on validated inputs (G = B R^{-1} B^T).
RiccatiResult dare_core(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                        const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                        const Eigen::MatrixXd& g, const RiccatiOptions& options) {
  RiccatiResult result;
  int doubling_steps = 0;
  std::string doubling_failure;
  if (options.dare_method != DareMethod::kGeneralisedSchur) {
    result = dare_by_doubling(a, b, q, r, g, options);
    if (result.ok() || options.dare_method == DareMethod::kDoubling)
      return result;
    doubling_steps = result.doubling_steps;
    doubling_failure = result.reason;
  }
  result = dare_by_generalised_schur(a, b, q, r, g, options);
  result.doubling_steps = doubling_steps;
  if (!doubling_failure.empty()) {
    if (result.ok())
      result.fallback = "QZ after doubling: " + doubling_failure;
    else
      result.reason += " (doubling: " + doubling_failure + ")";
  }
  return result;
}

}  // namespace

RiccatiResult solve_dare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                         const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                         const RiccatiOptions& options) {
  Eigen::LLT<Eigen::MatrixXd> r_factor;
  RiccatiResult result;
  result.reason = check_inputs(a, &b, &r, q, &r_factor);
  if (!result.reason.empty())
    return result;
  result = dare_core(a, b, q, r, control_weight(b, r_factor), options);
  if (!result.ok() || !options.estimate_separation)
    return result;
  DareEvaluation closed;
  closed.evaluate(a, b, q, r, result.x);
  return with_separation(std::move(result), closed.closed_loop,
                         detail::LyapunovOperator::kDiscrete);
}

}  // namespace afc::design
