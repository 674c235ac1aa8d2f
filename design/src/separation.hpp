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
/// It estimates sep = min ||L(X)||_F / ||X||_F over symmetric X != 0 to within a factor
/// n (n + 1) / 2 either way in theory, usually within 3; est never exceeds the 1-norm it
/// estimates, so the result never falls below 1 / ||L^{-1}||_1. `t` is an upper quasi-triangular
/// real Schur form T of A (the separation is invariant under A -> U^T A U). About five solves with
/// T's quasi-triangular form; 0 when one of them overflows (L numerically singular).
double estimate_symmetric_separation(const Eigen::MatrixXd& t, LyapunovOperator kind);

}  // namespace afc::design::detail
