// Internal: the real Schur form A = U T U^T with its diagonal block structure and eigenvalues,
// shared by the Schur-based matrix-equation solvers.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <vector>

namespace afc::design::detail {

struct DiagonalBlock {
  Eigen::Index start;
  Eigen::Index size;  ///< 1, or 2 for a complex-conjugate pair
};

struct RealSchurForm {
  bool ok = false;
  Eigen::MatrixXd t;  ///< quasi-upper-triangular
  Eigen::MatrixXd u;  ///< orthogonal
  std::vector<DiagonalBlock> blocks;
  std::vector<std::complex<double>> eigenvalues;  ///< in block order
};

RealSchurForm real_schur(const Eigen::MatrixXd& a);

/// Empty when A (n x n, non-empty) and Q (n x n, symmetric, both finite) are valid inputs of a
/// Lyapunov equation; else the reason.
std::string check_lyapunov_inputs(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q);

}  // namespace afc::design::detail
