// Gains of companion-form error dynamics from desired poles.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <vector>

namespace afc::design {

/// kappa such that s^n + kappa_n s^{n-1} + ... + kappa_1 = prod_i (s - p_i), i.e. the companion
/// matrix Lambda (last row -kappa^T) has exactly these poles. Complex poles must come in conjugate
/// pairs; throws std::invalid_argument otherwise or when a pole is not finite.
Eigen::VectorXd companion_gains_from_poles(const std::vector<std::complex<double>>& poles);

/// The common special case: an n-fold real pole at -rate (rate > 0), kappa_k = C(n, k-1)
/// rate^(n-k+1).
Eigen::VectorXd companion_gains_repeated_pole(int order, double rate);

}  // namespace afc::design
