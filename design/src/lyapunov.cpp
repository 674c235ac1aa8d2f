#include "afc/design/lyapunov.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "real_schur.hpp"

namespace afc::design {
namespace {

using detail::DiagonalBlock;
using detail::RealSchurForm;

// Solves the small Kronecker system M vec(Z) = vec(rhs) for a p x q block Z.
Eigen::MatrixXd solve_block(const Eigen::MatrixXd& kron, const Eigen::MatrixXd& rhs) {
  const Eigen::VectorXd z =
      kron.fullPivLu().solve(Eigen::Map<const Eigen::VectorXd>(rhs.data(), rhs.size()));
  return Eigen::Map<const Eigen::MatrixXd>(z.data(), rhs.rows(), rhs.cols());
}

// kron(I_q, L) + kron(R^T, I_p) for L (p x p) and R (q x q): the operator Z -> L Z + Z R.
Eigen::MatrixXd sylvester_operator(const Eigen::MatrixXd& l, const Eigen::MatrixXd& r) {
  const Eigen::Index p = l.rows(), q = r.rows();
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(p * q, p * q);
  for (Eigen::Index col = 0; col < q; ++col) {
    k.block(col * p, col * p, p, p) += l;
    for (Eigen::Index i = 0; i < q; ++i)
      k.block(col * p, i * p, p, p).diagonal().array() += r(i, col);
  }
  return k;
}

// kron(R^T, L) - I: the operator Z -> L Z R - Z.
Eigen::MatrixXd stein_operator(const Eigen::MatrixXd& l, const Eigen::MatrixXd& r) {
  const Eigen::Index p = l.rows(), q = r.rows();
  Eigen::MatrixXd k(p * q, p * q);
  for (Eigen::Index col = 0; col < q; ++col)
    for (Eigen::Index i = 0; i < q; ++i)
      k.block(col * p, i * p, p, p) = r(i, col) * l;
  k -= Eigen::MatrixXd::Identity(p * q, p * q);
  return k;
}

// T^T Y + Y T = C, T quasi-upper-triangular, C symmetric: row blocks k ascending, column blocks
// l >= k ascending, so every term on the right is known; the lower triangle follows by symmetry.
Eigen::MatrixXd solve_continuous_schur(const RealSchurForm& f, const Eigen::MatrixXd& c) {
  const Eigen::MatrixXd& t = f.t;
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(t.rows(), t.cols());
  for (std::size_t bk = 0; bk < f.blocks.size(); ++bk) {
    const Eigen::Index sk = f.blocks[bk].start, p = f.blocks[bk].size;
    for (std::size_t bl = bk; bl < f.blocks.size(); ++bl) {
      const Eigen::Index sl = f.blocks[bl].start, q = f.blocks[bl].size;
      Eigen::MatrixXd rhs = c.block(sk, sl, p, q);
      if (sk > 0)
        rhs.noalias() -= t.block(0, sk, sk, p).transpose() * y.block(0, sl, sk, q);
      if (sl > 0)
        rhs.noalias() -= y.block(sk, 0, p, sl) * t.block(0, sl, sl, q);
      const Eigen::MatrixXd z = solve_block(
          sylvester_operator(t.block(sk, sk, p, p).transpose(), t.block(sl, sl, q, q)), rhs);
      y.block(sk, sl, p, q) = z;
      if (bl != bk)
        y.block(sl, sk, q, p) = z.transpose();
    }
  }
  return y;
}

// T^T Y T - Y = C, T quasi-upper-triangular. With G_k = sum_{i<k} T_ik^T Y_i (the known part of
// block row k of T^T Y):  (T^T Y T)_kl = G_k T_{:,l} + T_kk^T sum_{j<l} Y_kj T_jl + T_kk^T Y_kl
// T_ll.
Eigen::MatrixXd solve_discrete_schur(const RealSchurForm& f, const Eigen::MatrixXd& c) {
  const Eigen::MatrixXd& t = f.t;
  const Eigen::Index n = t.rows();
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t bk = 0; bk < f.blocks.size(); ++bk) {
    const Eigen::Index sk = f.blocks[bk].start, p = f.blocks[bk].size;
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(p, n);
    if (sk > 0)
      g.noalias() = t.block(0, sk, sk, p).transpose() * y.topRows(sk);
    const Eigen::MatrixXd tkk_t = t.block(sk, sk, p, p).transpose();
    for (std::size_t bl = 0; bl < f.blocks.size(); ++bl) {
      const Eigen::Index sl = f.blocks[bl].start, q = f.blocks[bl].size;
      Eigen::MatrixXd rhs = c.block(sk, sl, p, q);
      rhs.noalias() -= g.leftCols(sl + q) * t.block(0, sl, sl + q, q);
      if (sl > 0)
        rhs.noalias() -= tkk_t * (y.block(sk, 0, p, sl) * t.block(0, sl, sl, q));
      y.block(sk, sl, p, q) = solve_block(stein_operator(tkk_t, t.block(sl, sl, q, q)), rhs);
    }
  }
  return 0.5 * (y + y.transpose());
}

// Iterative refinement shared by the Schur-based solvers: X <- X + correction(X) while the relative
// residual is above the threshold and keeps falling; then the final checks and the result.
template <typename Residual, typename Correction>
LyapunovResult refined(Eigen::MatrixXd x, const Residual& residual_of, const Correction& correction,
                       const LyapunovOptions& options, LyapunovResult result) {
  double residual = residual_of(x);
  for (int step = 0; step < options.refinement_steps && residual > options.refinement_threshold;
       ++step) {
    const Eigen::MatrixXd candidate = x + correction(x);
    const double candidate_residual = residual_of(candidate);
    if (!(candidate_residual < residual))
      break;
    x = candidate;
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
  result.eigenvalue_gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < f.eigenvalues.size(); ++i) {
    const auto& li = f.eigenvalues[i];
    result.spectral_abscissa =
        std::max(result.spectral_abscissa, kind == Kind::kContinuous ? li.real() : std::abs(li));
    for (std::size_t j = i; j < f.eigenvalues.size(); ++j) {
      const auto& lj = f.eigenvalues[j];
      result.eigenvalue_gap =
          std::min(result.eigenvalue_gap,
                   kind == Kind::kContinuous ? std::abs(li + lj) : std::abs(1.0 - li * lj));
    }
  }
  const double scale = kind == Kind::kContinuous
                           ? std::max(a.norm(), std::numeric_limits<double>::min())
                           : std::max(1.0, a.squaredNorm());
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
  auto solve_for = [&](const Eigen::MatrixXd& rhs_q) {
    Eigen::MatrixXd c = -(f.u.transpose() * rhs_q * f.u);
    c = 0.5 * (c + c.transpose());
    const Eigen::MatrixXd y =
        kind == Kind::kContinuous ? solve_continuous_schur(f, c) : solve_discrete_schur(f, c);
    const Eigen::MatrixXd x = f.u * y * f.u.transpose();
    return Eigen::MatrixXd(0.5 * (x + x.transpose()));
  };
  auto residual_of = [&](const Eigen::MatrixXd& x) {
    return kind == Kind::kContinuous ? continuous_lyapunov_residual(a, q, x)
                                     : discrete_lyapunov_residual(a, q, x);
  };
  auto residual_matrix = [&](const Eigen::MatrixXd& x) -> Eigen::MatrixXd {
    const Eigen::MatrixXd r = kind == Kind::kContinuous
                                  ? Eigen::MatrixXd(a.transpose() * x + x * a + q)
                                  : Eigen::MatrixXd(a.transpose() * x * a - x + q);
    return 0.5 * (r + r.transpose());
  };

  // The error D = X* - X solves the same equation with Q replaced by the residual.
  return refined(
      solve_for(q), residual_of,
      [&](const Eigen::MatrixXd& x) { return solve_for(residual_matrix(x)); }, options,
      std::move(result));
}

}  // namespace

double continuous_lyapunov_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                    const Eigen::MatrixXd& x) {
  const Eigen::MatrixXd r = a.transpose() * x + x * a + q;
  const double scale = 2.0 * a.norm() * x.norm() + q.norm();
  return scale > 0.0 ? r.norm() / scale : r.norm();
}

double discrete_lyapunov_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                  const Eigen::MatrixXd& x) {
  const Eigen::MatrixXd r = a.transpose() * x * a - x + q;
  const double scale = (a.squaredNorm() + 1.0) * x.norm() + q.norm();
  return scale > 0.0 ? r.norm() / scale : r.norm();
}

LyapunovResult solve_continuous_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                         const LyapunovOptions& options) {
  return solve(Kind::kContinuous, a, q, options);
}

double sylvester_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                          const Eigen::MatrixXd& c, const Eigen::MatrixXd& x) {
  const Eigen::MatrixXd r = a * x + x * b - c;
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
  // With X = U Y V^T: S Y + Y T = U^T C V, S and T quasi-upper-triangular. Row blocks of Y are
  // solved from the bottom up, column blocks from the left, so every coupling term is known.
  auto solve_for = [&](const Eigen::MatrixXd& rhs_c) {
    const Eigen::MatrixXd ct = fa.u.transpose() * rhs_c * fb.u;
    const Eigen::MatrixXd& s_t = fa.t;
    const Eigen::MatrixXd& t_t = fb.t;
    Eigen::MatrixXd y = Eigen::MatrixXd::Zero(n, m);
    for (std::size_t bk = fa.blocks.size(); bk-- > 0;) {
      const Eigen::Index sk = fa.blocks[bk].start, p = fa.blocks[bk].size, after = sk + p;
      for (std::size_t bl = 0; bl < fb.blocks.size(); ++bl) {
        const Eigen::Index sl = fb.blocks[bl].start, q = fb.blocks[bl].size;
        Eigen::MatrixXd rhs = ct.block(sk, sl, p, q);
        if (after < n)
          rhs.noalias() -= s_t.block(sk, after, p, n - after) * y.block(after, sl, n - after, q);
        if (sl > 0)
          rhs.noalias() -= y.block(sk, 0, p, sl) * t_t.block(0, sl, sl, q);
        y.block(sk, sl, p, q) =
            solve_block(sylvester_operator(s_t.block(sk, sk, p, p), t_t.block(sl, sl, q, q)), rhs);
      }
    }
    return Eigen::MatrixXd(fa.u * y * fb.u.transpose());
  };
  return refined(
      solve_for(c), [&](const Eigen::MatrixXd& x) { return sylvester_residual(a, b, c, x); },
      [&](const Eigen::MatrixXd& x) { return solve_for(c - a * x - x * b); }, options,
      std::move(result));
}

LyapunovResult solve_discrete_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                       const LyapunovOptions& options) {
  return solve(Kind::kDiscrete, a, q, options);
}

}  // namespace afc::design
