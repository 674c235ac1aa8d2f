// Input conditioning: keeping a computed control input within what the actuator can take.
#pragma once

namespace afc::runtime {

/// Hard saturation to [-limit, limit].
template <typename Scalar>
Scalar saturate(const Scalar& u, double limit) noexcept {
  if (u > Scalar(limit))
    return Scalar(limit);
  if (u < Scalar(-limit))
    return Scalar(-limit);
  return u;
}

/// The schemes' output limit: clips u to [-limit, limit] in place and returns true when it did
/// (the caller raises kFaultOutputSaturated). An infinite limit never clips.
template <typename Scalar>
bool clip_output(Scalar& u, double limit) noexcept {
  if (!(u > Scalar(limit) || u < Scalar(-limit)))
    return false;
  u = saturate(u, limit);
  return true;
}

/// Smooth bound u_M tanh(u / u_M) (seed 004, B.5): odd, slope 1 at 0, |result| < u_M.
template <typename Scalar>
Scalar smooth_bound(const Scalar& u, double u_max) noexcept {
  using std::tanh;
  return Scalar(u_max) * tanh(u / Scalar(u_max));
}

/// tanh robust term: gain * tanh(s / width), a smooth stand-in for gain * sgn(s).
template <typename Scalar>
Scalar tanh_term(const Scalar& s, double gain, double width) noexcept {
  using std::tanh;
  return Scalar(gain) * tanh(s / Scalar(width));
}

/// Rate limiter: the output moves towards the request by at most max_rate * dt per call.
template <typename Scalar>
class RateLimiter {
 public:
  RateLimiter(double max_rate, double dt) : max_step_(max_rate * dt) {}
  void reset(const Scalar& value) noexcept { previous_ = value; }
  Scalar operator()(const Scalar& request) noexcept {
    Scalar next = request;
    if (next > previous_ + Scalar(max_step_))
      next = previous_ + Scalar(max_step_);
    if (next < previous_ - Scalar(max_step_))
      next = previous_ - Scalar(max_step_);
    previous_ = next;
    return next;
  }

 private:
  double max_step_;
  Scalar previous_ = Scalar(0);
};

}  // namespace afc::runtime
