// Robust modifications of gradient adaptation laws (Ioannou & Sun, "Robust Adaptive Control"),
// applied in place to the unmodified update g = -gamma * regressor * error of a block theta.
#pragma once

#include <Eigen/Core>

namespace afc::runtime {

/// sigma-modification: theta' = g - gamma sigma theta (leakage towards 0).
template <typename Scalar, typename Theta, typename Update>
void apply_sigma_modification(const Eigen::MatrixBase<Theta>& theta, Eigen::MatrixBase<Update>& g,
                              const Scalar& gamma, double sigma) noexcept {
  g -= (gamma * Scalar(sigma)) * theta;
}

/// e-modification: theta' = g - gamma nu |e| theta, leakage proportional to the error size.
template <typename Scalar, typename Theta, typename Update>
void apply_e_modification(const Eigen::MatrixBase<Theta>& theta, Eigen::MatrixBase<Update>& g,
                          const Scalar& gamma, double nu, const Scalar& error_size) noexcept {
  g -= (gamma * Scalar(nu) * error_size) * theta;
}

/// Switching-sigma (seed 000 eq. (19)): sigma = 0 for ||theta|| <= M, sigma_bar (||theta||/M - 1)^q
/// for M < ||theta|| <= 2M, sigma_bar beyond; q >= 1 keeps it continuous. Returns sigma after
/// applying theta' = g - gamma sigma theta.
template <typename Scalar, typename Theta, typename Update>
Scalar apply_switching_sigma(const Eigen::MatrixBase<Theta>& theta, Eigen::MatrixBase<Update>& g,
                             const Scalar& gamma, double radius, double sigma_bar,
                             double exponent) noexcept {
  using std::pow;
  using std::sqrt;
  const Scalar norm = sqrt(theta.squaredNorm());
  const Scalar ratio = norm / Scalar(radius);
  Scalar sigma(0);
  if (ratio > Scalar(2)) {
    sigma = Scalar(sigma_bar);
  } else if (ratio > Scalar(1)) {
    sigma = Scalar(sigma_bar) * pow(ratio - Scalar(1), Scalar(exponent));
  }
  g -= (gamma * sigma) * theta;
  return sigma;
}

/// Continuous-time projection onto the ball ||theta|| <= radius: on or outside the sphere, the
/// outward radial part of g is removed (theta' = g - theta theta^T g / ||theta||^2 when
/// theta^T g > 0). Returns true when it acted.
template <typename Theta, typename Update>
bool apply_ball_projection(const Eigen::MatrixBase<Theta>& theta, Eigen::MatrixBase<Update>& g,
                           double radius) noexcept {
  using Scalar = typename Theta::Scalar;
  const Scalar norm_squared = theta.squaredNorm();
  if (!(norm_squared >= Scalar(radius * radius)))
    return false;
  const Scalar outward = theta.dot(g);
  if (!(outward > Scalar(0)))
    return false;
  g -= (outward / norm_squared) * theta;
  return true;
}

/// Continuous-time projection onto the box lower <= theta_i <= upper, element by element: a
/// component at (or beyond) a face stops moving outward. Returns how many components it froze.
template <typename Theta, typename Update>
int apply_box_projection(const Eigen::MatrixBase<Theta>& theta, Eigen::MatrixBase<Update>& g,
                         double lower, double upper) noexcept {
  using Scalar = typename Theta::Scalar;
  int frozen = 0;
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    if ((theta[i] >= Scalar(upper) && g[i] > Scalar(0)) ||
        (theta[i] <= Scalar(lower) && g[i] < Scalar(0))) {
      g[i] = Scalar(0);
      ++frozen;
    }
  }
  return frozen;
}

/// After a discrete step: clamp every component into [lower, upper].
template <typename Theta>
void clamp_to_box(Eigen::MatrixBase<Theta>& theta, double lower, double upper) noexcept {
  using Scalar = typename Theta::Scalar;
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    if (theta[i] > Scalar(upper))
      theta[i] = Scalar(upper);
    if (theta[i] < Scalar(lower))
      theta[i] = Scalar(lower);
  }
}

}  // namespace afc::runtime
