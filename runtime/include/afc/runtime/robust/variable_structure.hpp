// Variable-structure (sliding-mode) robust terms (seed 000 eqs. (37)-(38)).
#pragma once

namespace afc::runtime {

/// sgn with sgn(0) = 0 (specs A.11 item 8).
template <typename Scalar>
Scalar sign(const Scalar& v) noexcept {
  if (v > Scalar(0))
    return Scalar(1);
  if (v < Scalar(0))
    return Scalar(-1);
  return Scalar(0);
}

/// u_s = y_f sgn(e_delta) when boundary_layer == 0 (the paper's law), otherwise the boundary-layer
/// version y_f sat(e_delta / boundary_layer), continuous and free of chattering. The gains are
/// double, or the controller's scalar when derivatives with respect to them are wanted.
template <typename Scalar, typename Gain>
Scalar variable_structure_term(const Scalar& e_delta, const Gain& switching_gain,
                               const Gain& boundary_layer) noexcept {
  const Scalar gain(switching_gain);
  if (!(boundary_layer > 0.0))
    return gain * sign(e_delta);
  const Scalar ratio = e_delta / Scalar(boundary_layer);
  if (ratio > Scalar(1))
    return gain;
  if (ratio < Scalar(-1))
    return -gain;
  return gain * ratio;
}

}  // namespace afc::runtime
