// Internal: an estimate of the separation of the Lyapunov and Stein operators (SLICOT's SEP of
// SB03MD and SB02RD), the condition diagnostic the eigenvalue gap only bounds.
//
// Why on symmetric matrices: the solutions of the Lyapunov equations (and the perturbations a
// symmetric Q or any perturbation of A induces, delta A^T X + X delta A) are symmetric, so the
// operator restricted to them is the one whose inverse bounds the forward error, and the solvers
// of quasi_triangular.hpp solve exactly that restriction.
#pragma once

#include <Eigen/Core>

namespace afc::design::detail {

enum class LyapunovOperator {
  kContinuous,  ///< L(X) = T^T X + X T
  kDiscrete,    ///< L(X) = T^T X T - X
};

/// 1 / est, where est is LAPACK's estimate (dlacn2, Hager and Higham's method) of the 1-norm of
/// L^{-1} on symmetric n x n matrices in orthonormal coordinates (the entries of the upper
/// triangle, off-diagonal ones times sqrt 2, so that the Euclidean norm is the Frobenius norm).
/// It estimates sep = min ||L(X)||_F / ||X||_F over symmetric X != 0: est is the 1-norm of an
/// image of a unit vector, so 1 / est >= 1 / ||L^{-1}||_1 >= sep / sqrt(N), N = n (n + 1) / 2;
/// the estimator has no guaranteed bound the other way, and in practice est is within a factor 3
/// of ||L^{-1}||_1. `t` is an upper quasi-triangular real Schur form T of A (sep is invariant
/// under A -> U^T A U; the 1-norm is that of T's coordinates). About five solves with T's
/// quasi-triangular form; 0 when one of them overflows (L numerically singular).
double estimate_symmetric_separation(const Eigen::MatrixXd& t, LyapunovOperator kind);

/// C <- L*^{-1}(C) for a symmetric C, L* the adjoint of L (Frobenius inner product): the solution
/// Y of T Y + Y T^T = C (continuous) or T Y T^T - Y = C (discrete), the estimator's second
/// operator.
void solve_adjoint(const Eigen::MatrixXd& t, LyapunovOperator kind, Eigen::MatrixXd& c);

}  // namespace afc::design::detail
