#include "care_sign.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

// BLAS matrix-vector products (the power method) and LAPACK (Fortran): symmetric indefinite
// (Bunch-Kaufman) factorisation and inverse, QR least squares.
extern "C" {
void dsymv_(const char* uplo, const int* n, const double* alpha, const double* a, const int* lda,
            const double* x, const int* incx, const double* beta, double* y, const int* incy,
            std::size_t);
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetri_(const int* n, double* a, const int* lda, const int* ipiv, double* work,
             const int* lwork, int* info);
void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work,
             const int* lwork, int* info, std::size_t);
void dsytri_(const char* uplo, const int* n, double* a, const int* lda, const int* ipiv,
             double* work, int* info, std::size_t);
void dgeqrf_(const int* m, const int* n, double* a, const int* lda, double* tau, double* work,
             const int* lwork, int* info);
void dormqr_(const char* side, const char* trans, const int* m, const int* n, const int* k,
             const double* a, const int* lda, const double* tau, double* c, const int* ldc,
             double* work, const int* lwork, int* info, std::size_t, std::size_t);
void dtrcon_(const char* norm, const char* uplo, const char* diag, const int* n, const double* a,
             const int* lda, double* rcond, double* work, int* iwork, int* info, std::size_t,
             std::size_t, std::size_t);
void dtrtrs_(const char* uplo, const char* trans, const char* diag, const int* n, const int* nrhs,
             const double* a, const int* lda, double* b, const int* ldb, int* info, std::size_t,
             std::size_t, std::size_t);
}

namespace afc::design::detail {
namespace {

// Relative step ||W_{k+1} - W_k||_F / ||W_{k+1}||_F below which the iteration has converged:
// the steps are pure Newton steps by then (no scaling), which converge quadratically, so the
// iterate's own error is of the order of the square of the step before.
constexpr double kConvergedStep = 1e-10;
// Below this relative step the determinantal scaling is switched off: near convergence the
// scale factor is 1 to within the step, and leaving it on would only add its rounding.
constexpr double kStopScalingStep = 1e-2;
// Once the unscaled steps are below this, a step that does not halve the previous one means the
// iteration has reached its rounding level: further steps would not improve the iterate.
constexpr double kStagnationStep = 1e-4;
// An unscaled step more than this factor larger than the one before counts as a rise, and this
// many rises abandon the iteration (see the loop).
constexpr double kRiseFactor = 1.5;
constexpr int kAbandonAfterRises = 2;
// The least-squares basis is treated as singular below this reciprocal condition number (the
// Schur method's threshold for its basis).
constexpr double kSingularBasis = 1e-14;
// The first steps are scaled by the spectral radii instead of the determinant. Sign steps per
// problem, determinantal scaling throughout against spectral for the first three: CAREX 3.1,
// 3.2, 4.1, 4.2, 4.3 7, 6, 9, 13, 11 against 6, 5, 7, 7, 8; twelve random CAREs (n = 20, 50, 80)
// 100 against 99 in all. Later steps keep the determinant, which costs nothing extra.
constexpr int kSpectralScalingSteps = 3;
// Power-method steps per spectral-radius estimate, the first third discarded as burn-in.
constexpr int kPowerSteps = 14;

// u = W v for the symmetric W of which the lower triangle is stored (BLAS dsymv).
void symmetric_lower_product(int m, const double* w, const double* v, double* u) {
  const double one = 1.0, zero = 0.0;
  const int inc = 1;
  dsymv_("L", &m, &one, w, &m, v, &inc, &zero, u, &inc, 1);
}

// log rho(M) by the power method from a fixed start: the mean log growth of the normalised
// iterate over the last two thirds of kPowerSteps steps. Rough (a complex dominant pair makes the
// growth oscillate), which is all a scale factor needs. apply(v, u) sets u = M v; `v` and `u`
// are work vectors of length m.
template <typename Apply>
double log_spectral_radius(int m, double* v, double* u, const Apply& apply) {
  double norm = 0.0;
  for (int i = 0; i < m; ++i)
    v[i] = 1.0 / (1.0 + i), norm += v[i] * v[i];
  for (int i = 0; i < m; ++i)
    v[i] /= std::sqrt(norm);
  double log_growth = 0.0;
  int counted = 0;
  for (int step = 0; step < kPowerSteps; ++step) {
    apply(v, u);
    double squared = 0.0;
    for (int i = 0; i < m; ++i)
      squared += u[i] * u[i];
    const double growth = std::sqrt(squared);
    if (!(growth > 0.0) || !std::isfinite(growth))
      return std::log(growth);  // zero: -inf (c becomes inf and is refused); NaN stays NaN
    if (step >= kPowerSteps / 3)
      log_growth += std::log(growth), ++counted;
    for (int i = 0; i < m; ++i)
      v[i] = u[i] / growth;
  }
  return log_growth / counted;
}

// log |d11 d22 - d21^2| for a 2 x 2 pivot block of Bunch-Kaufman's D, whose off-diagonal entry
// t = |d21| is its largest: formed directly unless t^2 could overflow or underflow, then as
// t^2 ((d11 / t)(d22 / t) - 1).
double log_abs_det_2x2(double d11, double d21, double d22) {
  const double t = std::abs(d21);
  if (t > 1e-150 && t < 1e150)
    return std::log(std::abs(d11 * d22 - d21 * d21));
  return 2.0 * std::log(t) + std::log(std::abs((d11 / t) * (d22 / t) - 1.0));
}

// The inverse of a symmetric m x m matrix of which the lower triangle is given, with log |det|,
// by either factorisation (SignInverse); the workspace is kept between calls.
class SymmetricInverse {
 public:
  SymmetricInverse(int m, SignInverse kind)
      : m_(m), kind_(kind), pivots_(static_cast<std::size_t>(m)) {
    int info = 0, ask = -1;
    double query = 0.0;
    Eigen::MatrixXd probe(1, 1);
    if (kind_ == SignInverse::kBunchKaufman)
      dsytrf_("L", &m_, probe.data(), &m_, pivots_.data(), &query, &ask, &info, 1);
    else
      dgetri_(&m_, probe.data(), &m_, pivots_.data(), &query, &ask, &info);
    lwork_ = std::max(m_, static_cast<int>(query));  // dsytri needs m
    work_.resize(static_cast<std::size_t>(lwork_));
  }

  /// F's lower triangle (all of it for LU) = W^{-1} for the W whose lower triangle `w` holds;
  /// false when W is singular.
  bool invert(const Eigen::MatrixXd& w, Eigen::MatrixXd& f, double& log_abs_det) {
    int info = 0;
    f.triangularView<Eigen::Lower>() = w;
    log_abs_det = 0.0;
    if (kind_ == SignInverse::kLu) {
      f.triangularView<Eigen::StrictlyUpper>() = f.transpose();
      dgetrf_(&m_, &m_, f.data(), &m_, pivots_.data(), &info);
      if (info != 0)
        return false;
      for (int i = 0; i < m_; ++i)
        log_abs_det += std::log(std::abs(f(i, i)));
      dgetri_(&m_, f.data(), &m_, pivots_.data(), work_.data(), &lwork_, &info);
      return info == 0;
    }
    dsytrf_("L", &m_, f.data(), &m_, pivots_.data(), work_.data(), &lwork_, &info, 1);
    if (info != 0)
      return false;
    // det W = det D, D block diagonal with 1 x 1 blocks and 2 x 2 ones (where the pivot indices
    // are negative).
    for (int i = 0; i < m_; ++i) {
      if (pivots_[static_cast<std::size_t>(i)] > 0) {
        log_abs_det += std::log(std::abs(f(i, i)));
      } else {
        log_abs_det += log_abs_det_2x2(f(i, i), f(i + 1, i), f(i + 1, i + 1));
        ++i;
      }
    }
    dsytri_("L", &m_, f.data(), &m_, pivots_.data(), work_.data(), &info, 1);
    return info == 0;
  }

 private:
  int m_;
  SignInverse kind_;
  std::vector<int> pivots_;
  int lwork_ = 0;
  std::vector<double> work_;
};

}  // namespace

SignFunctionSolution care_from_sign_function(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                                             const Eigen::MatrixXd& q, int max_iterations,
                                             SignInverse inverse_kind, Eigen::MatrixXd& x) {
  SignFunctionSolution out;
  const int n = static_cast<int>(a.rows()), m = 2 * n;
  // W = J H = [-Q -A^T; -A G] is symmetric, and so is every iterate: only its lower triangle is
  // kept up to date.
  Eigen::MatrixXd w(m, m), f(m, m);
  w.topLeftCorner(n, n) = -q;
  w.bottomLeftCorner(n, n) = -a;
  w.bottomRightCorner(n, n) = g;
  SymmetricInverse inverse(m, inverse_kind);

  std::vector<double> probe(static_cast<std::size_t>(m)), image(probe.size()), turned(probe.size());
  bool scaling = true;
  double previous_step = std::numeric_limits<double>::infinity();
  int rises = 0;
  bool converged = false;
  for (int k = 0; k < max_iterations && !converged; ++k) {
    // Z <- (c Z + (c Z)^{-1}) / 2, scaled until the steps are small: first by the spectral
    // radii (below), then by the determinant, c = |det Z|^{-1/2n} (Byers; det Z = det W, as
    // det J = 1).
    double log_det = 0.0;
    if (!inverse.invert(w, f, log_det)) {
      out.why_not = "an iterate is singular (a Hamiltonian eigenvalue on or near the axis)";
      return out;
    }
    double c = scaling ? std::exp(-log_det / m) : 1.0;
    if (scaling && k < kSpectralScalingSteps) {
      // Spectral scaling c = (rho(Z^{-1}) / rho(Z))^{1/2} (Kenney & Laub), which maps the
      // extreme eigenvalue magnitudes symmetrically about 1; the determinant is the geometric
      // mean of all of them, which the bulk dominates when the spectrum is spread. Z v =
      // -J (W v) and Z^{-1} v = W^{-1} (J v), both W and W^{-1} symmetric (lower triangles).
      const double log_rho =
          log_spectral_radius(m, probe.data(), image.data(), [&](const double* v, double* u) {
            symmetric_lower_product(m, w.data(), v, u);
            for (int i = 0; i < n; ++i)
              std::swap(u[i], u[n + i]), u[i] = -u[i];
          });
      const double log_rho_inverse =
          log_spectral_radius(m, probe.data(), image.data(), [&](const double* v, double* u) {
            for (int i = 0; i < n; ++i)
              turned[i] = v[n + i], turned[n + i] = -v[i];
            symmetric_lower_product(m, f.data(), turned.data(), u);
          });
      c = std::exp(0.5 * (log_rho_inverse - log_rho));
    }
    if (!(c > 0.0) || !std::isfinite(c)) {
      out.why_not = "an iterate is singular (a Hamiltonian eigenvalue on or near the axis)";
      return out;
    }
    // W <- (c W + J W^{-1} J / c) / 2, where J F J = [-F22 F21; F12 -F11] for F = W^{-1}: the
    // lower triangle of each block, with F12 = F21^T read from the lower triangle of F (all
    // that dsytri computes; keeping W exactly symmetric keeps the iterate Hamiltonian).
    const double half_c = 0.5 * c, half_inverse = 0.5 / c;
    double step_squared = 0.0, norm_squared = 0.0;
    for (int j = 0; j < m; ++j) {
      for (int i = j; i < m; ++i) {
        double inverse_part;
        if (j >= n)
          inverse_part = -f(i - n, j - n);
        else if (i >= n)
          inverse_part = f(n + j, i - n);
        else
          inverse_part = -f(n + i, n + j);
        const double updated = half_c * w(i, j) + half_inverse * inverse_part;
        const double weight = i == j ? 1.0 : 2.0;
        step_squared += weight * (updated - w(i, j)) * (updated - w(i, j));
        norm_squared += weight * updated * updated;
        w(i, j) = updated;
      }
    }
    const double step = std::sqrt(step_squared / norm_squared);
    out.iterations = k + 1;
    if (!std::isfinite(step)) {
      out.why_not = "the iteration overflowed";
      return out;
    }
    converged = step <= kConvergedStep ||
                (!scaling && step <= kStagnationStep && step > 0.5 * previous_step);
    // Unscaled Newton steps shrink monotonically (quadratically near the end) unless an
    // eigenvalue lies close to the axis: such a pair wanders along it, and the step jumps up each
    // time it passes near zero (every 3-4 steps for a pair 1e-5 from the axis, which needed 24
    // steps in all). The second such rise abandons the iteration for the Schur method, instead
    // of spending the remaining steps (a problem with damping 1e-7 cost 1.8 times SLICOT's
    // time with all 25, measured).
    if (!converged && !scaling && step > kRiseFactor * previous_step &&
        ++rises >= kAbandonAfterRises) {
      out.why_not = "the iteration stalls (Hamiltonian eigenvalues close to the axis)";
      return out;
    }
    if (step <= kStopScalingStep)
      scaling = false;
    previous_step = step;
  }
  if (!converged) {
    out.why_not = "the iteration did not converge in " + std::to_string(max_iterations) +
                  " steps (Hamiltonian eigenvalues close to the axis)";
    return out;
  }

  // S = sign(H) = -J W = [-W21 -W22; W11 W12], and (S + I) [I; X] = 0 reads
  // [S12; S22 + I] X = -[S11 + I; S21], i.e. [-W22; W12 + I] X = [W21 - I; -W11].
  w.triangularView<Eigen::StrictlyUpper>() = w.transpose();
  Eigen::MatrixXd basis(m, n), rhs(m, n);
  basis.topRows(n) = -w.bottomRightCorner(n, n);
  basis.bottomRows(n) = w.topRightCorner(n, n);
  basis.bottomRows(n).diagonal().array() += 1.0;
  rhs.topRows(n) = w.bottomLeftCorner(n, n);
  rhs.topRows(n).diagonal().array() -= 1.0;
  rhs.bottomRows(n) = -w.topLeftCorner(n, n);

  std::vector<double> tau(static_cast<std::size_t>(n));
  int info = 0;
  // Workspace queries (lwork = -1) of both routines before either runs.
  const int ask = -1;
  double qr_query = 0.0, apply_query = 0.0;
  dgeqrf_(&m, &n, basis.data(), &m, tau.data(), &qr_query, &ask, &info);
  dormqr_("L", "T", &m, &n, &n, basis.data(), &m, tau.data(), rhs.data(), &m, &apply_query, &ask,
          &info, 1, 1);
  const int usable = std::max({static_cast<int>(qr_query), static_cast<int>(apply_query), 3 * n});
  std::vector<double> work(static_cast<std::size_t>(usable));
  dgeqrf_(&m, &n, basis.data(), &m, tau.data(), work.data(), &usable, &info);
  std::vector<int> iwork(static_cast<std::size_t>(n));
  dtrcon_("1", "U", "N", &n, basis.data(), &m, &out.basis_rcond, work.data(), iwork.data(), &info,
          1, 1, 1);
  if (info != 0 || !(out.basis_rcond >= kSingularBasis)) {
    char why[160];
    std::snprintf(why, sizeof why,
                  "the stable invariant subspace has a singular upper block (reciprocal "
                  "condition of its basis %.2g)",
                  out.basis_rcond);
    out.why_not = why;
    out.singular_basis = true;
    return out;
  }
  dormqr_("L", "T", &m, &n, &n, basis.data(), &m, tau.data(), rhs.data(), &m, work.data(), &usable,
          &info, 1, 1);
  dtrtrs_("U", "N", "N", &n, &n, basis.data(), &m, rhs.data(), &m, &info, 1, 1, 1);
  if (info != 0) {
    out.why_not = "the stable invariant subspace has a singular upper block";
    return out;
  }
  x = 0.5 * (rhs.topRows(n) + rhs.topRows(n).transpose());
  if (!x.allFinite()) {
    out.why_not = "the solution is not finite";
    return out;
  }
  out.ok = true;
  return out;
}

}  // namespace afc::design::detail
