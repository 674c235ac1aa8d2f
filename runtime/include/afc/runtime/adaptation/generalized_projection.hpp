// The generalized projection update law of seed 000 (Section III-A, eqs. (23)-(25), (44)-(49)).
#pragma once

#include <Eigen/Core>

namespace afc::runtime {

/// Which update law adapts a parameter block theta.
///   kGradient:              theta' = g                         (plain gradient, no robustness)
///   kGeneralizedProjection: theta' = g - gamma sigma theta     (seed 000 (23)-(25))
/// where g = -gamma * regressor * (b_e^T P e) is the unmodified gradient update.
enum class AdaptationLaw { kGradient, kGeneralizedProjection };

/// Settings of one generalized-projection block: the radius m_theta of the ball that holds the
/// optimal parameters, and zeta in [1, 2] (zeta = 1 is exact gradient projection onto the sphere,
/// zeta = 2 the switching-sigma-like end). The scalar is double except when derivatives with
/// respect to the band are wanted (e.g. ceres::Jet for the gradient of a simulated cost).
template <typename BandScalar>
struct ProjectionBandT {
  BandScalar radius = BandScalar(1.0);
  BandScalar zeta = BandScalar(2.0);
};
using ProjectionBand = ProjectionBandT<double>;

/// Applies the generalized projection to the unmodified update `g` of the block `theta`, in place,
/// and returns sigma (>= 0; 0 when the law is inactive).
///
/// With sigma' = theta^T g / (gamma ||theta||^2) (eq. (25) with the seed's sign convention, >0 on
/// the active branch) and the band factor c = ||theta|| / m - (zeta - 1) (specs A.4 reading):
///   sigma = sigma' c    if ||theta|| >= m and theta^T g > 0  (the update pushes the norm outward)
///   sigma = 0           otherwise,
/// and theta' = g - gamma sigma theta = g - c (theta^T g / ||theta||^2) theta: gamma cancels.
/// On the active branch d/dt ||theta||^2 / 2 = theta^T g (1 - c), which is zero at
/// ||theta|| = zeta m, so the ball of radius zeta m is invariant. The seed gives no branch for
/// ||theta|| > zeta m (it is unreachable in exact time); after a discrete step it can be reached,
/// and the band formula is kept there: c > 1 then pulls the norm back (specs A.11 item 6).
/// The returned value is sigma for the given gamma (for diagnostics only).
template <typename Scalar, typename ThetaDerived, typename UpdateDerived, typename BandScalar>
Scalar apply_generalized_projection(const Eigen::MatrixBase<ThetaDerived>& theta,
                                    Eigen::MatrixBase<UpdateDerived>& g,
                                    const ProjectionBandT<BandScalar>& band,
                                    const Scalar& gamma) noexcept {
  using std::sqrt;
  const Scalar norm_squared = theta.squaredNorm();
  const Scalar radius(band.radius);
  if (!(norm_squared >= radius * radius))
    return Scalar(0);
  const Scalar outward = theta.dot(g);
  if (!(outward > Scalar(0)))
    return Scalar(0);
  const Scalar band_factor = sqrt(norm_squared) / radius - Scalar(band.zeta - 1.0);
  const Scalar sigma_prime = outward / (gamma * norm_squared);
  g -= (band_factor * outward / norm_squared) * theta;
  return sigma_prime * band_factor;
}

/// Radially rescales theta onto the sphere of radius `outer` when its norm exceeds it; returns
/// true if it did. Used after a discrete update step to keep ||theta|| <= zeta m exactly.
template <typename Scalar, typename ThetaDerived>
bool clip_to_ball(Eigen::MatrixBase<ThetaDerived>& theta, const Scalar& outer) noexcept {
  using std::sqrt;
  const Scalar norm_squared = theta.squaredNorm();
  if (!(norm_squared > outer * outer))
    return false;
  theta *= outer / sqrt(norm_squared);
  // Rounding can leave the norm a few ulps above `outer`; one more, slightly smaller, scaling
  // makes ||theta|| <= outer hold exactly as computed.
  const Scalar again = theta.squaredNorm();
  if (again > outer * outer)
    theta *= (outer / sqrt(again)) * Scalar(1.0 - 1e-15);
  return true;
}

}  // namespace afc::runtime
