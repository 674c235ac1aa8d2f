#include "afc/design/lyapunov.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "blas.hpp"
#include "quasi_triangular.hpp"
#include "real_schur.hpp"
#include "separation.hpp"

namespace afc::design {
namespace {

using detail::RealSchurForm;

// C = alpha op(A) op(B) for a product known to be symmetric (such as U^T Q U): only the upper
// triangle is computed, in block columns of width 32 (about half the flops), then mirrored.
void symmetric_product(char transa, char transb, double alpha, const Eigen::MatrixXd& a,
                       const Eigen::MatrixXd& b, Eigen::MatrixXd& c) {
  const int n = static_cast<int>(transa == 'N' ? a.rows() : a.cols());
  const int k = static_cast<int>(transa == 'N' ? a.cols() : a.rows());
  const int lda = static_cast<int>(a.rows()), ldb = static_cast<int>(b.rows());
  constexpr int kWidth = 32;
  c.resize(n, n);
  for (int jb = 0; jb < n; jb += kWidth) {
    const int w = std::min(kWidth, n - jb);
    const double* b_columns =
        transb == 'N' ? b.data() + static_cast<std::ptrdiff_t>(jb) * ldb : b.data() + jb;
    detail::gemm(transa, transb, jb + w, w, k, alpha, a.data(), lda, b_columns, ldb, 0.0,
                 c.data() + static_cast<std::ptrdiff_t>(jb) * n, n);
  }
  for (int j = 0; j < n; ++j)
    for (int i = j + 1; i < n; ++i)
      c(i, j) = c(j, i);
}

// Iterative refinement shared by the Schur-based solvers: X <- X + correction(R(X)) while the
// relative residual is above the threshold and keeps falling; then the final checks and the
// result. `residual_of(x, r)` fills the residual matrix r and returns the relative residual.
template <typename Residual, typename Correction>
LyapunovResult refined(Eigen::MatrixXd x, const Residual& residual_of, const Correction& correction,
                       const LyapunovOptions& options, LyapunovResult result) {
  Eigen::MatrixXd r, candidate_r;
  double residual = residual_of(x, r);
  for (int step = 0; step < options.refinement_steps && residual > options.refinement_threshold;
       ++step) {
    Eigen::MatrixXd candidate = x + correction(r);
    const double candidate_residual = residual_of(candidate, candidate_r);
    if (!(candidate_residual < residual))
      break;
    x = std::move(candidate);
    r.swap(candidate_r);
    residual = candidate_residual;
    result.refinement_steps = step + 1;
  }
  if (!x.allFinite()) {
    result.status = SolveStatus::kSingular;
    result.reason = "the solution overflowed (the equation is too ill-conditioned)";
    return result;
  }
  result.status = SolveStatus::kOk;
  result.x = std::move(x);
  result.relative_residual = residual;
  return result;
}

enum class Kind { kContinuous, kDiscrete };

// min |lambda_i + lambda_j| (continuous) or min |1 - lambda_i lambda_j| (discrete) over i <= j,
// from squared moduli (no hypot in the O(n^2) loop).
double eigenvalue_gap(Kind kind, const std::vector<std::complex<double>>& eigenvalues) {
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < eigenvalues.size(); ++i) {
    const double ri = eigenvalues[i].real(), ii = eigenvalues[i].imag();
    for (std::size_t j = i; j < eigenvalues.size(); ++j) {
      const double rj = eigenvalues[j].real(), ij = eigenvalues[j].imag();
      double re = ri + rj, im = ii + ij;
      if (kind == Kind::kDiscrete)
        re = 1.0 - (ri * rj - ii * ij), im = -(ri * ij + ii * rj);
      smallest = std::min(smallest, re * re + im * im);
    }
  }
  if (std::isfinite(smallest) && smallest > std::numeric_limits<double>::min())
    return std::sqrt(smallest);
  // Overflow or underflow of the squares: the plain moduli.
  smallest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < eigenvalues.size(); ++i)
    for (std::size_t j = i; j < eigenvalues.size(); ++j)
      smallest = std::min(smallest, kind == Kind::kContinuous
                                        ? std::abs(eigenvalues[i] + eigenvalues[j])
                                        : std::abs(1.0 - eigenvalues[i] * eigenvalues[j]));
  return smallest;
}

LyapunovResult solve(Kind kind, const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                     const LyapunovOptions& options) {
  LyapunovResult result;
  result.reason = detail::check_lyapunov_inputs(a, q);
  if (!result.reason.empty())
    return result;

  const RealSchurForm f = detail::real_schur(a);
  if (!f.ok) {
    result.reason = "the real Schur decomposition of A did not converge";
    return result;
  }
  // Unique solvability: lambda_i + lambda_j != 0 (continuous) or lambda_i lambda_j != 1 (discrete).
  result.spectral_abscissa = -std::numeric_limits<double>::infinity();
  for (const auto& l : f.eigenvalues)
    result.spectral_abscissa =
        std::max(result.spectral_abscissa, kind == Kind::kContinuous ? l.real() : std::abs(l));
  result.eigenvalue_gap = eigenvalue_gap(kind, f.eigenvalues);
  const double a_norm = a.norm();
  const double scale = kind == Kind::kContinuous
                           ? std::max(a_norm, std::numeric_limits<double>::min())
                           : std::max(1.0, a_norm * a_norm);
  if (result.eigenvalue_gap <= options.singularity_tolerance * scale) {
    result.status = SolveStatus::kSingular;
    result.reason =
        std::string("A has eigenvalues with ") +
        (kind == Kind::kContinuous ? "lambda_i + lambda_j ~ 0" : "lambda_i lambda_j ~ 1") +
        " (gap " + std::to_string(result.eigenvalue_gap) +
        "): the Lyapunov equation has no unique solution";
    return result;
  }

  // With X = U Y U^T the equation becomes T^T Y + Y T = -U^T Q U (or T^T Y T - Y = -U^T Q U).
  Eigen::MatrixXd work;
  auto solve_for = [&](const Eigen::MatrixXd& rhs_q) {
    Eigen::MatrixXd c;
    if (f.identity_u) {
      c = -rhs_q;
    } else {
      detail::gemm('N', 'N', 1.0, rhs_q, f.u, 0.0, work);
      symmetric_product('T', 'N', -1.0, f.u, work, c);
    }
    if (kind == Kind::kContinuous)
      detail::solve_quasi_triangular_lyapunov(f.t, c);
    else
      detail::solve_quasi_triangular_stein(f.t, c);
    if (f.identity_u) {  // X = Y, made exactly symmetric as the congruence would
      for (Eigen::Index j = 0; j < c.cols(); ++j)
        for (Eigen::Index i = j + 1; i < c.rows(); ++i)
          c(i, j) = c(j, i) = 0.5 * (c(i, j) + c(j, i));
      return c;
    }
    Eigen::MatrixXd x;
    detail::gemm('N', 'N', 1.0, f.u, c, 0.0, work);
    symmetric_product('N', 'T', 1.0, work, f.u, x);  // exactly symmetric
    return x;
  };
  // The residual of a symmetric X, its symmetric part into `r`: continuous Q + M + M^T with
  // M = A^T X (one product), discrete Q - X + A^T X A with X A formed first; then one pass over
  // the upper triangle forms the symmetric part, mirrors it and sums the squares.
  const double q_norm = q.norm();
  const int order = static_cast<int>(a.rows());
  auto residual_of = [&](const Eigen::MatrixXd& x, Eigen::MatrixXd& r) {
    const bool continuous = kind == Kind::kContinuous;
    if (continuous) {
      detail::gemm('T', 'N', 1.0, a, x, 0.0, work);
      r.resize(order, order);
    } else {
      detail::gemm('N', 'N', 1.0, x, a, 0.0, work);
      r = q - x;
      detail::gemm('T', 'N', 1.0, a, work, 1.0, r);
    }
    double squared = 0.0;
    for (int j = 0; j < order; ++j) {
      for (int i = 0; i < j; ++i) {
        const double rij = continuous ? work(i, j) + work(j, i) + 0.5 * (q(i, j) + q(j, i))
                                      : 0.5 * (r(i, j) + r(j, i));
        r(i, j) = r(j, i) = rij;
        squared += 2.0 * rij * rij;
      }
      if (continuous)
        r(j, j) = 2.0 * work(j, j) + q(j, j);
      squared += r(j, j) * r(j, j);
    }
    const double denominator = kind == Kind::kContinuous
                                   ? 2.0 * a_norm * x.norm() + q_norm
                                   : (a_norm * a_norm + 1.0) * x.norm() + q_norm;
    return denominator > 0.0 ? std::sqrt(squared) / denominator : std::sqrt(squared);
  };
  if (options.estimate_separation) {
    result.separation = detail::estimate_symmetric_separation(
        f.t, kind == Kind::kContinuous ? detail::LyapunovOperator::kContinuous
                                       : detail::LyapunovOperator::kDiscrete);
  }
  // The error D = X* - X solves the same equation with Q replaced by the residual.
  return refined(solve_for(q), residual_of, solve_for, options, std::move(result));
}

}  // namespace

double continuous_lyapunov_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                    const Eigen::MatrixXd& x) {
  Eigen::MatrixXd r = q;
  detail::gemm('T', 'N', 1.0, a, x, 1.0, r);
  detail::gemm('N', 'N', 1.0, x, a, 1.0, r);
  const double scale = 2.0 * a.norm() * x.norm() + q.norm();
  return scale > 0.0 ? r.norm() / scale : r.norm();
}

double discrete_lyapunov_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                  const Eigen::MatrixXd& x) {
  Eigen::MatrixXd xa, r = q - x;
  detail::gemm('N', 'N', 1.0, x, a, 0.0, xa);
  detail::gemm('T', 'N', 1.0, a, xa, 1.0, r);
  const double scale = (a.squaredNorm() + 1.0) * x.norm() + q.norm();
  return scale > 0.0 ? r.norm() / scale : r.norm();
}

LyapunovResult solve_continuous_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                         const LyapunovOptions& options) {
  return solve(Kind::kContinuous, a, q, options);
}

LyapunovResult solve_discrete_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                       const LyapunovOptions& options) {
  return solve(Kind::kDiscrete, a, q, options);
}

double sylvester_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                          const Eigen::MatrixXd& c, const Eigen::MatrixXd& x) {
  Eigen::MatrixXd r = -c;
  detail::gemm('N', 'N', 1.0, a, x, 1.0, r);
  detail::gemm('N', 'N', 1.0, x, b, 1.0, r);
  const double scale = (a.norm() + b.norm()) * x.norm() + c.norm();
  return scale > 0.0 ? r.norm() / scale : r.norm();
}

LyapunovResult solve_sylvester(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                               const Eigen::MatrixXd& c, const LyapunovOptions& options) {
  LyapunovResult result;
  const Eigen::Index n = a.rows(), m = b.rows();
  if (n == 0 || a.cols() != n || m == 0 || b.cols() != m) {
    result.reason = "A and B must be square and non-empty";
    return result;
  }
  if (c.rows() != n || c.cols() != m) {
    result.reason =
        "C must be " + std::to_string(n) + "x" + std::to_string(m) + " (rows of A, columns of B)";
    return result;
  }
  if (!a.allFinite() || !b.allFinite() || !c.allFinite()) {
    result.reason = "A, B and C must be finite (found NaN or Inf)";
    return result;
  }
  const RealSchurForm fa = detail::real_schur(a), fb = detail::real_schur(b);
  if (!fa.ok || !fb.ok) {
    result.reason = "a real Schur decomposition did not converge";
    return result;
  }
  result.eigenvalue_gap = std::numeric_limits<double>::infinity();
  for (const auto& la : fa.eigenvalues)
    for (const auto& lb : fb.eigenvalues)
      result.eigenvalue_gap = std::min(result.eigenvalue_gap, std::abs(la + lb));
  result.spectral_abscissa = std::numeric_limits<double>::quiet_NaN();  // not meaningful here
  if (result.eigenvalue_gap <=
      options.singularity_tolerance * std::max(a.norm() + b.norm(), 1e-300)) {
    result.status = SolveStatus::kSingular;
    result.reason = "A and -B share an eigenvalue (gap " + std::to_string(result.eigenvalue_gap) +
                    "): the Sylvester equation has no unique solution";
    return result;
  }
  // With X = U Y V^T: S Y + Y T = U^T C V, S and T quasi-upper-triangular. Reversing the order of
  // the rows (J = the exchange matrix) turns it into S'^T (J Y) + (J Y) T = J U^T C V with
  // S' = J S^T J, again quasi-upper-triangular: the form the quasi-triangular solver takes.
  const Eigen::MatrixXd s_reversed = fa.t.transpose().reverse();
  Eigen::MatrixXd work;
  auto solve_for = [&](const Eigen::MatrixXd& rhs_c) {
    Eigen::MatrixXd y;
    detail::gemm('N', 'N', 1.0, rhs_c, fb.u, 0.0, work);
    detail::gemm('T', 'N', 1.0, fa.u, work, 0.0, y);
    y = y.colwise().reverse().eval();
    detail::solve_quasi_triangular_sylvester(s_reversed, fb.t, y);
    y = y.colwise().reverse().eval();
    Eigen::MatrixXd x;
    detail::gemm('N', 'N', 1.0, fa.u, y, 0.0, work);
    detail::gemm('N', 'T', 1.0, work, fb.u, 0.0, x);
    return x;
  };
  auto residual_of = [&](const Eigen::MatrixXd& x, Eigen::MatrixXd& r) {
    r = c;
    detail::gemm('N', 'N', -1.0, a, x, 1.0, r);
    detail::gemm('N', 'N', -1.0, x, b, 1.0, r);
    const double scale = (a.norm() + b.norm()) * x.norm() + c.norm();
    return scale > 0.0 ? r.norm() / scale : r.norm();
  };
  // The error D = X* - X solves A D + D B = C - A X - X B.
  return refined(solve_for(c), residual_of, solve_for, options, std::move(result));
}

}  // namespace afc::design
