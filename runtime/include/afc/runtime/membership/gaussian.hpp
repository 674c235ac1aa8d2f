// Gaussian membership functions (seed 000 A.11 item 2, seed 004 B.2).
#pragma once

namespace afc::runtime {

/// The two Gaussian parametrisations used by the seeds:
///   kUnitExponent: mu(z) = exp(-((z - c) / s)^2)        (seed 000, the common alternative)
///   kHalfExponent: mu(z) = exp(-0.5 ((z - c) / s)^2)    (seed 004)
enum class GaussianForm { kUnitExponent, kHalfExponent };

/// log mu(z) for a Gaussian with centre c and width s > 0. Working in the log domain lets the
/// rule base rescale memberships before exponentiating, so no input is ever too far out to
/// evaluate (see GridBasis).
template <typename Scalar>
Scalar gaussian_log_membership(const Scalar& z, const Scalar& centre, const Scalar& width,
                               GaussianForm form) {
  const Scalar d = (z - centre) / width;
  return form == GaussianForm::kUnitExponent ? Scalar(-(d * d)) : Scalar(Scalar(-0.5) * d * d);
}

}  // namespace afc::runtime
