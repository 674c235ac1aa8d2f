#include "afc/design/placement.hpp"

#include <cmath>
#include <stdexcept>

namespace afc::design {

Eigen::VectorXd companion_gains_from_poles(const std::vector<std::complex<double>>& poles) {
  const std::size_t n = poles.size();
  if (n == 0)
    throw std::invalid_argument("poles: need at least one pole");
  // Multiply out prod (s - p_i); coefficients[k] multiplies s^k.
  std::vector<std::complex<double>> coefficients(n + 1, 0.0);
  coefficients[0] = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(poles[i].real()) || !std::isfinite(poles[i].imag())) {
      throw std::invalid_argument("poles: every pole must be finite");
    }
    for (std::size_t k = i + 2; k-- > 0;) {
      coefficients[k] = (k > 0 ? coefficients[k - 1] : 0.0) - poles[i] * coefficients[k];
    }
  }
  // After the loop coefficients[k] multiplies s^k with the leading coefficient at index n.
  Eigen::VectorXd kappa(static_cast<Eigen::Index>(n));
  double scale = 1.0;
  for (const auto& c : coefficients)
    scale = std::max(scale, std::abs(c));
  for (std::size_t k = 0; k < n; ++k) {
    if (std::abs(coefficients[k].imag()) > 1e-10 * scale) {
      throw std::invalid_argument("poles: complex poles must come in conjugate pairs");
    }
    kappa[static_cast<Eigen::Index>(k)] = coefficients[k].real();
  }
  return kappa;
}

Eigen::VectorXd companion_gains_repeated_pole(int order, double rate) {
  if (order < 1)
    throw std::invalid_argument("order must be >= 1");
  if (!(rate > 0.0) || !std::isfinite(rate))
    throw std::invalid_argument("pole rate must be > 0");
  return companion_gains_from_poles(std::vector<std::complex<double>>(order, -rate));
}

}  // namespace afc::design
