// Internal: the reduced matrix equations of the Bartels-Stewart method, solved in place for
// upper quasi-triangular coefficients (real Schur forms: 1x1 blocks and 2x2 blocks with a
// nonzero subdiagonal entry). Recursive blocked algorithms (Jonsson & Kagstrom): the coefficient
// is split in two at a block boundary, the couplings become BLAS level-3 updates, and blocks of
// at most 16 x 16 are solved by a kernel that works on fixed-size 1x1 / 2x2 systems, with no
// heap allocation below the top level.
#pragma once

#include <Eigen/Core>

namespace afc::design::detail {

/// S^T Y + Y T = C for S (m x m) and T (n x n) upper quasi-triangular; C (m x n) is overwritten
/// by Y.
void solve_quasi_triangular_sylvester(const Eigen::MatrixXd& s, const Eigen::MatrixXd& t,
                                      Eigen::MatrixXd& c);

/// T^T Y + Y T = C for T upper quasi-triangular and C symmetric; only the upper triangle of C is
/// read, and C is overwritten by the (exactly) symmetric Y.
void solve_quasi_triangular_lyapunov(const Eigen::MatrixXd& t, Eigen::MatrixXd& c);

/// T^T Y T - Y = C likewise (the discrete-time, Stein, equation).
void solve_quasi_triangular_stein(const Eigen::MatrixXd& t, Eigen::MatrixXd& c);

}  // namespace afc::design::detail
