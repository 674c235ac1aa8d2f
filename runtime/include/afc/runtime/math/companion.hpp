// Companion matrices of error dynamics (seed 000 eq. (16); DESIGN.md conventions).
#pragma once

#include <Eigen/Core>

namespace afc::runtime {

/// Lambda = [0 1 0 ... 0; ...; 0 ... 0 1; -kappa_1 ... -kappa_n], with characteristic polynomial
/// s^n + kappa_n s^{n-1} + ... + kappa_1 (kappa_1 is the constant coefficient and multiplies e_1).
inline Eigen::MatrixXd companion_matrix(const Eigen::VectorXd& kappa) {
  const Eigen::Index n = kappa.size();
  Eigen::MatrixXd lambda = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i)
    lambda(i, i + 1) = 1.0;
  if (n > 0)
    lambda.row(n - 1) = -kappa.transpose();
  return lambda;
}

}  // namespace afc::runtime
