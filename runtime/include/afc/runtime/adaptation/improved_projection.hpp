// The improved generalized projection of seed 002 (Chien et al. 2012, eqs. (26)-(34)), in the
// unified form theta' = gamma Proj(theta, tau) of specs seed-002 5.2.
#pragma once

#include <Eigen/Core>

#include "afc/runtime/adaptation/generalized_projection.hpp"

namespace afc::runtime {

enum class ImprovedProjectionMode {
  /// Outside zeta m the radial part is removed only when tau points outward, and the caller
  /// rescales theta to zeta m after a discrete step (specs seed-002 5.2, recommended).
  kRecommended,
  /// As printed: outside zeta m the radial part is removed whatever the direction.
  kPaperLiteral,
};

/// Proj(theta, tau) = tau - s (theta^T tau / ||theta||^2) theta with
///   s = 0                          if ||theta|| < m, or in the band with theta^T tau <= 0,
///   s = ||theta|| / m - (zeta - 1) if m <= ||theta|| <= zeta m and theta^T tau > 0,
///   s = 1                          if ||theta|| > zeta m (kPaperLiteral: any direction;
///                                  kRecommended: only when theta^T tau > 0).
/// Applied in place to tau; returns s. Each adapted family passes its own tau, e.g.
/// tau_f = -e_o psi, tau_g = -e_o psi u_I and, with the sign of (31) corrected, tau_D = +e_o phi.
template <typename Theta, typename Update>
typename Theta::Scalar apply_improved_projection(const Eigen::MatrixBase<Theta>& theta,
                                                 Eigen::MatrixBase<Update>& tau,
                                                 const ProjectionBand& band,
                                                 ImprovedProjectionMode mode) noexcept {
  using Scalar = typename Theta::Scalar;
  using std::sqrt;
  const Scalar norm_squared = theta.squaredNorm();
  const Scalar radius(band.radius);
  if (!(norm_squared >= radius * radius))
    return Scalar(0);
  const Scalar outward = theta.dot(tau);
  const Scalar norm = sqrt(norm_squared);
  Scalar s(0);
  if (norm > Scalar(band.zeta) * radius) {
    if (mode == ImprovedProjectionMode::kPaperLiteral || outward > Scalar(0))
      s = Scalar(1);
  } else if (outward > Scalar(0)) {
    s = norm / radius - Scalar(band.zeta - 1.0);
  }
  if (s != Scalar(0))
    tau -= (s * outward / norm_squared) * theta;
  return s;
}

}  // namespace afc::runtime
