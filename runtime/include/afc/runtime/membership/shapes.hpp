// Type-1 membership function shapes, as plain scalar-generic functions. Each returns mu in [0, 1].
#pragma once

namespace afc::runtime {

/// Triangle with feet a < c and peak b in [a, c]: 0 outside (a, c), 1 at b, linear between.
template <typename Scalar>
Scalar triangular_membership(const Scalar& z, double a, double b, double c) noexcept {
  if (!(z > Scalar(a)) || !(z < Scalar(c)))
    return z == Scalar(b) ? Scalar(1) : Scalar(0);
  if (z <= Scalar(b))
    return (z - Scalar(a)) / Scalar(b - a);  // here a < z <= b, so b > a
  return (Scalar(c) - z) / Scalar(c - b);    // here b < z < c, so c > b
}

/// Trapezoid with feet a <= b <= c <= d: rises on [a, b], 1 on [b, c], falls on [c, d].
template <typename Scalar>
Scalar trapezoidal_membership(const Scalar& z, double a, double b, double c, double d) noexcept {
  if (z >= Scalar(b) && z <= Scalar(c))
    return Scalar(1);
  if (!(z > Scalar(a)) || !(z < Scalar(d)))
    return Scalar(0);
  if (z < Scalar(b))
    return (z - Scalar(a)) / Scalar(b - a);
  return (Scalar(d) - z) / Scalar(d - c);
}

/// Generalised bell 1 / (1 + |(z - c) / a|^(2 b)), a > 0, b > 0.
template <typename Scalar>
Scalar bell_membership(const Scalar& z, double a, double b, double c) noexcept {
  using std::abs;
  using std::pow;
  const Scalar d = abs((z - Scalar(c)) / Scalar(a));
  return Scalar(1) / (Scalar(1) + pow(d, Scalar(2.0 * b)));
}

/// Sigmoid 1 / (1 + exp(-slope (z - c))); a negative slope opens to the left.
template <typename Scalar>
Scalar sigmoid_membership(const Scalar& z, double slope, double c) noexcept {
  using std::exp;
  return Scalar(1) / (Scalar(1) + exp(Scalar(-slope) * (z - Scalar(c))));
}

/// Gaussian, in either parametrisation of GaussianForm (see gaussian.hpp).
template <typename Scalar>
Scalar gaussian_membership(const Scalar& z, double c, double width, bool half_exponent) noexcept {
  using std::exp;
  const Scalar d = (z - Scalar(c)) / Scalar(width);
  return exp(half_exponent ? Scalar(-0.5) * d * d : Scalar(-(d * d)));
}

/// Interval type-2 Gaussian with a fixed centre and an uncertain width in [narrow, wide]:
/// the upper membership uses the wide width, the lower one the narrow width, so
/// 0 < lower <= upper <= 1 everywhere, with equality only at the centre.
template <typename Scalar>
struct IntervalMembership {
  Scalar lower;
  Scalar upper;
};

template <typename Scalar>
IntervalMembership<Scalar> interval_gaussian_uncertain_width(const Scalar& z, double c,
                                                             double narrow, double wide,
                                                             bool half_exponent) noexcept {
  return {gaussian_membership(z, c, narrow, half_exponent),
          gaussian_membership(z, c, wide, half_exponent)};
}

}  // namespace afc::runtime
