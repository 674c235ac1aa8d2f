// The firmware's fixed-rate loop, shared by both programs: read the sensor, call step(), write the
// actuator. Here the "hardware" is a cart-pole model integrated by a few Euler sub-steps, so the
// example runs anywhere; on a target the two marked lines talk to the real devices.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>

namespace embed {

/// Runs `steps` control periods of a seed-000 style SISO controller (`u = c.step(x, r)`) on the
/// cart-pole and prints one line with the final tracking error and a checksum of every u, so that
/// two builds of the same controller can be compared exactly.
template <typename Controller>
int run(Controller& c, double sample_time, long steps) {
  double x[2] = {0.10471975511965977, 0.0};  // pole angle and rate
  double u_sum = 0.0, u_abs = 0.0;
  std::uint64_t faults = 0;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * sample_time;
    const double w = 1.0, a = 0.10471975511965977;
    const double r[3] = {a * std::sin(w * t), a * w * std::cos(w * t),
                         -a * w * w * std::sin(w * t)};
    const double u = c.step(x, r);  // sensor in, actuator out
    faults += c.faults() != 0;  // any FaultFlag: e.g. the gain floor or a clipped output
    u_sum += u;
    u_abs += std::abs(u);
    // Plant: seed 000 eq. (51) with M = 1, m = 0.1, l = 0.5, the input held, 10 Euler sub-steps:
    // x2' = (m l x2^2 sin cos - (M + m) g sin - u cos) / (m l cos^2 - (4/3) l (M + m)).
    for (int s = 0; s < 10; ++s) {
      const double h = sample_time / 10, sn = std::sin(x[0]), cs = std::cos(x[0]);
      const double acc = (0.05 * x[1] * x[1] * sn * cs - 1.1 * 9.8 * sn - u * cs) /
                         (0.05 * cs * cs - (4.0 / 3.0) * 0.5 * 1.1);
      x[0] += h * x[1];
      x[1] += h * acc;
    }
  }
  const double t_end = static_cast<double>(steps) * sample_time;
  const double e = 0.10471975511965977 * std::sin(t_end) - x[0];
  std::printf("steps %ld  final |e| %.6e  sum u %.17g  sum |u| %.17g  flagged samples %llu\n", steps,
              std::abs(e), u_sum, u_abs, static_cast<unsigned long long>(faults));
  return std::isfinite(u_sum) ? 0 : 1;
}

}  // namespace embed
