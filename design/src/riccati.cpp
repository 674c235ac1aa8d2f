#include "afc/design/riccati.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <vector>

#include "blas.hpp"
#include "dare_doubling.hpp"
#include "quasi_triangular.hpp"
#include "real_schur.hpp"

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
void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a, const int* lda,
            double* wr, double* wi, double* vl, const int* ldvl, double* vr, const int* ldvr,
            double* work, const int* lwork, int* info, std::size_t, std::size_t);
}

namespace afc::design {
namespace {

// Up to this order the LAPACK workspace query (which costs about as much as a small
// factorisation) is skipped: LAPACK's blocking starts at larger orders, and 66 m + 64 doubles
// exceed the minimum workspaces of dgees (3 m), dgges (8 m) and dgeev without vectors (3 m).
constexpr int kSkipQueryUpTo = 64;
int small_workspace(int m) {
  return 66 * m + 64;
}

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
  if (!m.allFinite())
    return std::string(name) + " must be finite (found NaN or Inf)";
  return {};
}

bool symmetric(const Eigen::MatrixXd& m) {
  return (m - m.transpose()).norm() <=
         1e-13 * std::max(1.0, m.norm()) * static_cast<double>(m.rows());
}

// Validates A, Q (and G or B, R) and forms G = B R^{-1} B^T. Empty string when valid.
std::string check_inputs(const Eigen::MatrixXd& a, const Eigen::MatrixXd* b,
                         const Eigen::MatrixXd* r, const Eigen::MatrixXd& q) {
  const Eigen::Index n = a.rows();
  if (n == 0 || a.cols() != n)
    return "A must be square and non-empty";
  if (!a.allFinite())
    return "A must be finite (found NaN or Inf)";
  std::string why = check_square(q, n, "Q");
  if (!why.empty())
    return why;
  if (!symmetric(q))
    return "Q must be symmetric";
  if (b != nullptr) {
    if (b->rows() != n || b->cols() == 0)
      return "B must have " + std::to_string(n) + " rows and at least one column";
    if (!b->allFinite())
      return "B must be finite (found NaN or Inf)";
    why = check_square(*r, b->cols(), "R");
    if (!why.empty())
      return why;
    if (!symmetric(*r))
      return "R must be symmetric";
    if (Eigen::LLT<Eigen::MatrixXd>(*r).info() != Eigen::Success)
      return "R must be positive definite";
  }
  return {};
}

Eigen::MatrixXd symmetric_part(const Eigen::MatrixXd& m) {
  return 0.5 * (m + m.transpose());
}

RiccatiResult no_stabilising_solution(std::string reason) {
  RiccatiResult r;
  r.status = RiccatiStatus::kNoStabilisingSolution;
  r.reason = std::move(reason);
  return r;
}

// LU factors of Y1 (LAPACK dgetrf: P Y1 = L U, packed), kept by the CARE for its Newton steps.
struct BasisFactor {
  Eigen::MatrixXd lu;
  std::vector<int> pivots;
};

// X = Y2 Y1^{-1} from an n-dimensional invariant (or deflating) subspace basis [Y1; Y2]
// (LAPACK LU of Y1 with partial pivoting; X^T = Y1^{-T} Y2^T). Fails when the 1-norm condition
// estimate of Y1 is below 1e-14.
bool solution_from_basis(const Eigen::MatrixXd& basis, Eigen::Index n, Eigen::MatrixXd& x,
                         BasisFactor& factor) {
  Eigen::MatrixXd& y1 = factor.lu;
  y1 = basis.topRows(n);
  const int order = static_cast<int>(n);
  std::vector<int>& pivots = factor.pivots;
  pivots.resize(static_cast<std::size_t>(n));
  std::vector<int> iwork(static_cast<std::size_t>(n));
  std::vector<double> work(static_cast<std::size_t>(4 * n));
  const double y1_norm = y1.cwiseAbs().colwise().sum().maxCoeff();
  int info = 0;
  dgetrf_(&order, &order, y1.data(), &order, pivots.data(), &info);
  if (info != 0)
    return false;
  double rcond = 0.0;
  dgecon_("1", &order, y1.data(), &order, &y1_norm, &rcond, work.data(), iwork.data(), &info, 1);
  if (info != 0 || !(rcond >= 1e-14))
    return false;
  Eigen::MatrixXd xt = basis.bottomRows(n).transpose();
  dgetrs_("T", &order, &order, y1.data(), &order, pivots.data(), xt.data(), &order, &info, 1);
  if (info != 0)
    return false;
  x = symmetric_part(xt.transpose());
  return x.allFinite();
}

bool solution_from_basis(const Eigen::MatrixXd& basis, Eigen::Index n, Eigen::MatrixXd& x) {
  BasisFactor unused;
  return solution_from_basis(basis, n, x, unused);
}

// The Newton-Kleinman correction N of (A - G X)^T N + N (A - G X) = -R(X) from the Schur form
// already computed, without a new one: the stable invariant subspace [U11; U21] of the
// Hamiltonian satisfies A - G X = U11 T11 U11^{-1} for the Schur solution X, so N = U11^{-T} M
// U11^{-1} with T11^T M + M T11 = -U11^T R(X) U11 (quasi-triangular, Bartels-Stewart's back
// substitution only). After a correction the identity holds only to first order, which makes
// this an inexact Newton step; the caller keeps a step only when the residual falls.
bool care_correction_from_schur(const Eigen::MatrixXd& t11, const Eigen::MatrixXd& u11,
                                const BasisFactor& factor, const Eigen::MatrixXd& rx,
                                Eigen::MatrixXd& correction) {
  const int n = static_cast<int>(t11.rows());
  Eigen::MatrixXd ru, m;
  detail::gemm('N', 'N', -1.0, rx, u11, 0.0, ru);
  detail::gemm('T', 'N', 1.0, u11, ru, 0.0, m);
  detail::solve_quasi_triangular_lyapunov(t11, m);
  int info = 0;
  dgetrs_("T", &n, &n, factor.lu.data(), &n, factor.pivots.data(), m.data(), &n, &info, 1);
  if (info != 0)
    return false;
  correction = m.transpose();
  dgetrs_("T", &n, &n, factor.lu.data(), &n, factor.pivots.data(), correction.data(), &n, &info, 1);
  if (info != 0)
    return false;
  correction = symmetric_part(correction);
  return correction.allFinite();
}

// Eigenvalues of M (LAPACK dgeev, no eigenvectors): used only when the closed-loop spectrum
// cannot be read off the ordered Schur form (see closed_loop_abscissa in riccati.hpp).
std::vector<std::complex<double>> eigenvalues(Eigen::MatrixXd m) {
  const int n = static_cast<int>(m.rows()), one = 1;
  std::vector<double> wr(static_cast<std::size_t>(n)), wi(static_cast<std::size_t>(n));
  double query = 0.0, unused = 0.0;
  int lwork = -1, info = 0;
  if (n > kSkipQueryUpTo) {
    dgeev_("N", "N", &n, m.data(), &n, wr.data(), wi.data(), &unused, &one, &unused, &one, &query,
           &lwork, &info, 1, 1);
  }
  lwork = std::max(small_workspace(n), static_cast<int>(query));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgeev_("N", "N", &n, m.data(), &n, wr.data(), wi.data(), &unused, &one, &unused, &one,
         work.data(), &lwork, &info, 1, 1);
  std::vector<std::complex<double>> values;
  if (info != 0) {  // not converged: report NaN, which fails every stability test
    values.assign(static_cast<std::size_t>(n), {std::numeric_limits<double>::quiet_NaN(), 0.0});
    return values;
  }
  for (int i = 0; i < n; ++i)
    values.emplace_back(wr[static_cast<std::size_t>(i)], wi[static_cast<std::size_t>(i)]);
  return values;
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

Eigen::MatrixXd care_residual_matrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                                     const Eigen::MatrixXd& q, const Eigen::MatrixXd& x) {
  Eigen::MatrixXd r = q, gx;
  detail::gemm('T', 'N', 1.0, a, x, 1.0, r);
  detail::gemm('N', 'N', 1.0, x, a, 1.0, r);
  detail::gemm('N', 'N', 1.0, g, x, 0.0, gx);
  detail::gemm('N', 'N', -1.0, x, gx, 1.0, r);
  return symmetric_part(r);
}

RiccatiResult care_core(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g,
                        const Eigen::MatrixXd& q, const RiccatiOptions& options) {
  RiccatiResult result;
  const int n = static_cast<int>(a.rows());
  // Scaling X = alpha X~: A^T X~ + X~ A - X~ (alpha G) X~ + Q / alpha = 0.
  const double g_norm = g.norm(), q_norm = q.norm();
  const double alpha = g_norm > 0.0 && q_norm > 0.0 ? std::sqrt(q_norm / g_norm) : 1.0;
  Eigen::MatrixXd h(2 * n, 2 * n);
  h << a, -alpha * g, -q / alpha, -a.transpose();

  // Ordered real Schur form of the Hamiltonian: its stable invariant subspace gives X.
  const int m = 2 * n;
  int sdim = 0, info = 0, lwork = -1;
  std::vector<double> wr(m), wi(m);
  Eigen::MatrixXd vs(m, m);
  std::vector<int> bwork(m);
  double query = 0.0;
  if (m > kSkipQueryUpTo) {
    dgees_("V", "S", select_left_half_plane, &m, h.data(), &m, &sdim, wr.data(), wi.data(),
           vs.data(), &m, &query, &lwork, bwork.data(), &info, 1, 1);
  }
  lwork = std::max(small_workspace(m), static_cast<int>(query));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgees_("V", "S", select_left_half_plane, &m, h.data(), &m, &sdim, wr.data(), wi.data(), vs.data(),
         &m, work.data(), &lwork, bwork.data(), &info, 1, 1);
  if (info != 0 && info != m + 2) {
    return no_stabilising_solution("LAPACK dgees failed (info " + std::to_string(info) + ")");
  }
  double closest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i)
    closest = std::min(closest, std::abs(wr[i]));
  const double h_norm =
      std::max(1.0, std::sqrt(a.squaredNorm() * 2 + alpha * alpha * g.squaredNorm() +
                              q.squaredNorm() / (alpha * alpha)));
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
  Eigen::MatrixXd x;
  BasisFactor factor;
  if (!solution_from_basis(vs.leftCols(n), n, x, factor)) {
    return no_stabilising_solution(
        "the stable invariant subspace has a singular upper block: no stabilising solution");
  }
  x *= alpha;
  const Eigen::MatrixXd schur_solution = x;

  // Newton-Kleinman with exact line search (Benner & Byers 1998): N solves
  // (A - G X)^T N + N (A - G X) = -R(X); then R(X + t N) = (1 - t) R(X) - t^2 N G N. Each step
  // first tries the correction from the Hamiltonian's Schur form (no new Schur form); only if
  // that does not lower the residual, the exact step with a Lyapunov solve of its own.
  // The residual matrix of the current X is kept: it is the right-hand side of the next step.
  const double a_norm = a.norm();
  auto relative = [&](const Eigen::MatrixXd& xx, const Eigen::MatrixXd& residual_matrix) {
    const double scale = q_norm + 2.0 * a_norm * xx.norm() + xx.squaredNorm() * g_norm;
    return scale > 0.0 ? residual_matrix.norm() / scale : residual_matrix.norm();
  };
  Eigen::MatrixXd rx = care_residual_matrix(a, g, q, x), candidate_rx;
  double residual = relative(x, rx);
  Eigen::MatrixXd closed_loop, gn, v, dn;
  const Eigen::MatrixXd t11 = h.topLeftCorner(n, n), u11 = vs.topLeftCorner(n, n);
  for (int step = 0; step < options.max_newton_steps && residual > options.refinement_threshold;
       ++step) {
    bool improved = false;
    for (const bool from_schur : {true, false}) {
      if (from_schur) {
        if (!care_correction_from_schur(t11, u11, factor, rx, dn))
          continue;
      } else {
        closed_loop = a;
        detail::gemm('N', 'N', -1.0, g, x, 1.0, closed_loop);
        LyapunovResult l = solve_continuous_lyapunov(closed_loop, rx);
        if (!l.ok())
          break;
        dn = std::move(l.x);
      }
      detail::gemm('N', 'N', 1.0, g, dn, 0.0, gn);
      detail::gemm('N', 'N', 1.0, dn, gn, 0.0, v);
      // f(t) = ||(1 - t) R - t^2 V||^2: minimise over t in [0, 2] on a fine grid then polish.
      const double rr = rx.squaredNorm(), rv = (rx.array() * v.array()).sum(), vv = v.squaredNorm();
      auto f = [&](double t) {
        return (1 - t) * (1 - t) * rr - 2 * (1 - t) * t * t * rv + t * t * t * t * vv;
      };
      double best_t = 1.0, best_f = f(1.0);
      for (int i = 0; i <= 200; ++i) {
        const double t = 0.01 * i;
        if (f(t) < best_f)
          best_f = f(t), best_t = t;
      }
      Eigen::MatrixXd candidate = symmetric_part(x + best_t * dn);
      // The Schur-form correction is exact only at the Schur solution; a large one (an
      // ill-conditioned problem) is not trusted and the exact step is tried instead.
      if (from_schur && best_t * dn.norm() > kTrustedSchurCorrection * x.norm())
        continue;
      candidate_rx = care_residual_matrix(a, g, q, candidate);
      const double candidate_residual = relative(candidate, candidate_rx);
      if (candidate_residual < residual) {
        x = std::move(candidate);
        std::swap(rx, candidate_rx);
        residual = candidate_residual;
        improved = true;
        break;
      }
    }
    if (!improved)
      break;
    result.newton_steps = step + 1;
  }
  // The closed-loop eigenvalues of the Schur solution are the stable Hamiltonian eigenvalues
  // (A - G Y2 Y1^{-1} = Y1 T11 Y1^{-1}), already computed; they are recomputed from A - G X when
  // the spectrum is near the axis or the Newton steps moved X noticeably.
  result.closed_loop_abscissa = -std::numeric_limits<double>::infinity();
  if (near_axis || (x - schur_solution).norm() > kUnmovedSolution * x.norm()) {
    closed_loop = a;
    detail::gemm('N', 'N', -1.0, g, x, 1.0, closed_loop);
    result.closed_loop_abscissa =
        largest(eigenvalues(closed_loop), [](const auto& lambda) { return lambda.real(); });
  } else {
    for (int i = 0; i < n; ++i)
      result.closed_loop_abscissa = std::max(result.closed_loop_abscissa, wr[i]);
  }
  if (!(result.closed_loop_abscissa < 0.0)) {
    return no_stabilising_solution(
        near_axis ? "the Hamiltonian has eigenvalues on (or within " + std::to_string(closest) +
                        " of) the imaginary axis: no stabilising solution (is (A, B) "
                        "stabilisable and (Q, A) detectable?)"
                  : "the computed solution does not stabilise A - G X");
  }
  if (near_axis && residual > 1e-8) {
    return no_stabilising_solution(
        "the Hamiltonian has eigenvalues within " + std::to_string(closest) +
        " of the imaginary axis and the solution's relative residual is " +
        std::to_string(residual) + ": no reliable stabilising solution");
  }
  if (near_axis) {
    char warning[160];
    std::snprintf(warning, sizeof warning,
                  "warning: Hamiltonian eigenvalues within %.3g of the imaginary axis (ill-"
                  "conditioned; closed-loop abscissa %.3g)",
                  closest, result.closed_loop_abscissa);
    result.reason = warning;
  }
  result.status = RiccatiStatus::kOk;
  result.x = std::move(x);
  result.relative_residual = residual;
  return result;
}

}  // namespace

double care_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q,
                     const Eigen::MatrixXd& x) {
  const double scale = q.norm() + 2.0 * a.norm() * x.norm() + x.squaredNorm() * g.norm();
  const double r = care_residual_matrix(a, g, q, x).norm();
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
  result.reason = check_inputs(a, &b, &r, q);
  if (!result.reason.empty())
    return result;
  const Eigen::MatrixXd g = symmetric_part(b * r.llt().solve(b.transpose()));
  return care_core(a, g, q, options);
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
  return care_core(a, g, q, options);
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

// K = (R + B^T X B)^{-1} B^T X A.
Eigen::MatrixXd dare_gain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                          const Eigen::MatrixXd& r, const Eigen::MatrixXd& x) {
  Eigen::MatrixXd btx, btxa;
  detail::gemm('T', 'N', 1.0, b, x, 0.0, btx);
  detail::gemm('N', 'N', 1.0, btx, a, 0.0, btxa);
  return Eigen::MatrixXd((r + btx * b).ldlt().solve(btxa));
}

// Spectral radius of A - B K(X) from its eigenvalues (NaN when they could not be computed).
double dare_closed_loop_radius(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                               const Eigen::MatrixXd& r, const Eigen::MatrixXd& x) {
  Eigen::MatrixXd closed_loop = a;
  detail::gemm('N', 'N', -1.0, b, dare_gain(a, b, r, x), 1.0, closed_loop);
  return largest(eigenvalues(closed_loop), [](const auto& lambda) { return std::abs(lambda); });
}

// Newton-Hewer: X+ solves A_k^T X+ A_k - X+ + Q + K_k^T R K_k = 0 with A_k = A - B K_k, while
// the relative residual is above the threshold and keeps falling. Returns the residual of x.
double refine_dare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                   const Eigen::MatrixXd& r, const RiccatiOptions& options, Eigen::MatrixXd& x,
                   int& steps) {
  double residual = dare_residual(a, b, q, r, x);
  Eigen::MatrixXd closed_loop;
  for (int step = 0; step < options.max_newton_steps && residual > options.refinement_threshold;
       ++step) {
    const Eigen::MatrixXd k = dare_gain(a, b, r, x);
    closed_loop = a;
    detail::gemm('N', 'N', -1.0, b, k, 1.0, closed_loop);
    const LyapunovResult s =
        solve_discrete_lyapunov(closed_loop, symmetric_part(q + k.transpose() * r * k));
    if (!s.ok())
      break;
    const double candidate_residual = dare_residual(a, b, q, r, s.x);
    if (!(candidate_residual < residual))
      break;
    x = s.x;
    residual = candidate_residual;
    steps = step + 1;
  }
  return residual;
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
  const double residual = refine_dare(a, b, q, r, options, x, result.newton_steps);
  result.closed_loop_abscissa = dare_closed_loop_radius(a, b, r, x);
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
  result.status = RiccatiStatus::kOk;
  result.x = std::move(x);
  result.relative_residual = residual;
  return result;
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
  if (m > kSkipQueryUpTo) {
    dgges_("N", "V", "S", select_inside_unit_circle, &m, l.data(), &m, mm.data(), &m, &sdim,
           ar.data(), ai.data(), beta.data(), vsl.data(), &m, vsr.data(), &m, &query, &lwork,
           bwork.data(), &info, 1, 1, 1);
  }
  lwork = std::max(small_workspace(m), static_cast<int>(query));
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
  Eigen::MatrixXd x;
  if (!solution_from_basis(vsr.leftCols(n), n, x)) {
    return no_stabilising_solution(
        "the stable deflating subspace has a singular upper block: no stabilising solution");
  }
  const Eigen::MatrixXd schur_solution = x;
  const double residual = refine_dare(a, b, q, r, options, x, result.newton_steps);
  // As for the CARE: the stable pencil eigenvalues are those of A - B K for the Schur solution.
  result.closed_loop_abscissa = 0.0;
  if ((x - schur_solution).norm() > kUnmovedSolution * x.norm()) {
    result.closed_loop_abscissa = dare_closed_loop_radius(a, b, r, x);
  } else {
    for (int i = 0; i < n; ++i)
      result.closed_loop_abscissa =
          std::max(result.closed_loop_abscissa, std::hypot(ar[i], ai[i]) / std::abs(beta[i]));
  }
  if (!(result.closed_loop_abscissa < 1.0)) {
    return no_stabilising_solution("the computed solution does not stabilise A - B K");
  }
  result.status = RiccatiStatus::kOk;
  result.x = std::move(x);
  result.relative_residual = residual;
  return result;
}

}  // namespace

RiccatiResult solve_dare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                         const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                         const RiccatiOptions& options) {
  RiccatiResult result;
  result.reason = check_inputs(a, &b, &r, q);
  if (!result.reason.empty())
    return result;
  const Eigen::MatrixXd g = symmetric_part(b * r.llt().solve(b.transpose()));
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
  if (!result.ok() && !doubling_failure.empty())
    result.reason += " (doubling: " + doubling_failure + ")";
  return result;
}

}  // namespace afc::design
