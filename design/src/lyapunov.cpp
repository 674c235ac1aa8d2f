#include "afc/design/lyapunov.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

namespace afc::design {
namespace {

struct DiagonalBlock {
  Eigen::Index start;
  Eigen::Index size;  // 1 or 2
};

// The 1x1 and 2x2 diagonal blocks of a real Schur form (2x2 where the subdiagonal is nonzero).
std::vector<DiagonalBlock> schur_blocks(const Eigen::MatrixXd& t) {
  std::vector<DiagonalBlock> blocks;
  const Eigen::Index n = t.rows();
  for (Eigen::Index i = 0; i < n;) {
    const bool pair = i + 1 < n && t(i + 1, i) != 0.0;
    blocks.push_back({i, pair ? 2 : 1});
    i += pair ? 2 : 1;
  }
  return blocks;
}

std::vector<std::complex<double>> schur_eigenvalues(const Eigen::MatrixXd& t,
                                                    const std::vector<DiagonalBlock>& blocks) {
  std::vector<std::complex<double>> eig;
  for (const auto& b : blocks) {
    if (b.size == 1) {
      eig.emplace_back(t(b.start, b.start), 0.0);
      continue;
    }
    const double a = t(b.start, b.start), bb = t(b.start, b.start + 1);
    const double c = t(b.start + 1, b.start), d = t(b.start + 1, b.start + 1);
    const double half_trace = 0.5 * (a + d);
    const std::complex<double> disc =
        std::sqrt(std::complex<double>(0.25 * (a - d) * (a - d) + bb * c));
    eig.push_back(half_trace + disc);
    eig.push_back(half_trace - disc);
  }
  return eig;
}

// Solves T^T Y + Y T = C for quasi-upper-triangular T and symmetric C, block by block in the
// order that makes every term on the right-hand side known (row blocks k ascending, column
// blocks l >= k ascending; the lower triangle is filled by symmetry as it is computed).
Eigen::MatrixXd solve_quasi_triangular(const Eigen::MatrixXd& t,
                                       const std::vector<DiagonalBlock>& blocks,
                                       const Eigen::MatrixXd& c) {
  const Eigen::Index n = t.rows();
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t bk = 0; bk < blocks.size(); ++bk) {
    const Eigen::Index sk = blocks[bk].start, p = blocks[bk].size;
    for (std::size_t bl = bk; bl < blocks.size(); ++bl) {
      const Eigen::Index sl = blocks[bl].start, q = blocks[bl].size;
      Eigen::MatrixXd rhs = c.block(sk, sl, p, q);
      if (sk > 0)
        rhs.noalias() -= t.block(0, sk, sk, p).transpose() * y.block(0, sl, sk, q);
      if (sl > 0)
        rhs.noalias() -= y.block(sk, 0, p, sl) * t.block(0, sl, sl, q);
      // T_kk^T Z + Z T_ll = rhs as a (pq x pq) Kronecker system on vec(Z) (column-major).
      Eigen::MatrixXd kron = Eigen::MatrixXd::Zero(p * q, p * q);
      for (Eigen::Index col = 0; col < q; ++col) {
        kron.block(col * p, col * p, p, p) += t.block(sk, sk, p, p).transpose();
        for (Eigen::Index i = 0; i < q; ++i) {
          // (T_ll^T kron I_p): block (col, i) = T_ll(i, col) I_p
          kron.block(col * p, i * p, p, p).diagonal().array() += t(sl + i, sl + col);
        }
      }
      const Eigen::VectorXd z =
          kron.fullPivLu().solve(Eigen::Map<const Eigen::VectorXd>(rhs.data(), p * q));
      const Eigen::Map<const Eigen::MatrixXd> zm(z.data(), p, q);
      y.block(sk, sl, p, q) = zm;
      if (bl != bk)
        y.block(sl, sk, q, p) = zm.transpose();
    }
  }
  return y;
}

}  // namespace

double continuous_lyapunov_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                    const Eigen::MatrixXd& x) {
  const Eigen::MatrixXd r = a.transpose() * x + x * a + q;
  const double scale = 2.0 * a.norm() * x.norm() + q.norm();
  return scale > 0.0 ? r.norm() / scale : r.norm();
}

LyapunovResult solve_continuous_lyapunov(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                         const LyapunovOptions& options) {
  LyapunovResult result;
  const Eigen::Index n = a.rows();
  if (n == 0 || a.cols() != n) {
    result.reason = "A must be square and non-empty (got " + std::to_string(a.rows()) + "x" +
                    std::to_string(a.cols()) + ")";
    return result;
  }
  if (q.rows() != n || q.cols() != n) {
    result.reason = "Q must be " + std::to_string(n) + "x" + std::to_string(n) + " like A (got " +
                    std::to_string(q.rows()) + "x" + std::to_string(q.cols()) + ")";
    return result;
  }
  if (!a.allFinite() || !q.allFinite()) {
    result.reason = "A and Q must be finite (found NaN or Inf)";
    return result;
  }
  if ((q - q.transpose()).norm() > 1e-14 * std::max(1.0, q.norm()) * static_cast<double>(n)) {
    result.reason = "Q must be symmetric";
    return result;
  }

  const Eigen::RealSchur<Eigen::MatrixXd> schur(a);
  if (schur.info() != Eigen::Success) {
    result.reason = "the real Schur decomposition of A did not converge";
    return result;
  }
  const Eigen::MatrixXd& t = schur.matrixT();
  const Eigen::MatrixXd& u = schur.matrixU();
  const std::vector<DiagonalBlock> blocks = schur_blocks(t);
  const std::vector<std::complex<double>> eig = schur_eigenvalues(t, blocks);

  result.spectral_abscissa = -std::numeric_limits<double>::infinity();
  result.eigenvalue_gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < eig.size(); ++i) {
    result.spectral_abscissa = std::max(result.spectral_abscissa, eig[i].real());
    for (std::size_t j = i; j < eig.size(); ++j) {
      result.eigenvalue_gap = std::min(result.eigenvalue_gap, std::abs(eig[i] + eig[j]));
    }
  }
  const double a_norm = std::max(a.norm(), std::numeric_limits<double>::min());
  if (result.eigenvalue_gap <= options.singularity_tolerance * a_norm) {
    result.status = SolveStatus::kSingular;
    result.reason = "A has eigenvalues with lambda_i + lambda_j ~ 0 (gap " +
                    std::to_string(result.eigenvalue_gap) +
                    "): the Lyapunov equation has no unique solution";
    return result;
  }

  // X solves A^T X + X A = -Q  <=>  Y = U^T X U solves T^T Y + Y T = -U^T Q U.
  auto solve = [&](const Eigen::MatrixXd& rhs_q) {
    const Eigen::MatrixXd c = -(u.transpose() * rhs_q * u);
    const Eigen::MatrixXd y = solve_quasi_triangular(t, blocks, 0.5 * (c + c.transpose()));
    Eigen::MatrixXd x = u * y * u.transpose();
    return Eigen::MatrixXd(0.5 * (x + x.transpose()));
  };
  Eigen::MatrixXd x = solve(q);
  double residual = continuous_lyapunov_residual(a, q, x);
  for (int step = 0; step < options.refinement_steps; ++step) {
    const Eigen::MatrixXd r = a.transpose() * x + x * a + q;
    const Eigen::MatrixXd candidate = x + solve(0.5 * (r + r.transpose()));
    const double candidate_residual = continuous_lyapunov_residual(a, q, candidate);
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

}  // namespace afc::design
