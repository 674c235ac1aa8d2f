#include "afc/design/plants/coupled_pendulums.hpp"

#include <cmath>
#include <stdexcept>

namespace afc::design {

FixedSpringPendulums::FixedSpringPendulums(const FixedSpringPendulumsParams& p)
    : CompanionPlant({2, 2}, 2), p_(p) {
  for (double v : {p.m, p.cart_mass, p.a, p.l, p.k, p.gravity}) {
    if (!(v > 0.0))
      throw std::invalid_argument("fixed-spring pendulums: parameters must be > 0");
  }
  const double c = p.m / (p.m + p.cart_mass);
  kappa_ = p.k * p.a * (p.a - c * p.l) / (c * p.m * p.l * p.l);
  a11_ = p.gravity / (c * p.l) - kappa_;
  b_ = 1.0 / (c * p.m * p.l * p.l);
}

void FixedSpringPendulums::drift(double, const double* x, double* f) const {
  const double ratio = p_.m / p_.cart_mass;
  f[0] = a11_ * x[0] - ratio * std::sin(x[0]) * x[1] * x[1] + kappa_ * x[2];
  f[1] = a11_ * x[2] - ratio * std::sin(x[2]) * x[3] * x[3] + kappa_ * x[0];
}

void FixedSpringPendulums::input_gain(double, const double*, double* g) const {
  g[0] = b_, g[1] = 0.0, g[2] = 0.0, g[3] = b_;
}

MovingSpringPendulums::MovingSpringPendulums(const MovingSpringPendulumsParams& p)
    : CompanionPlant({2, 2}, 2), p_(p) {
  for (double v : {p.m, p.cart_mass, p.l, p.c, p.gravity}) {
    if (!(v > 0.0))
      throw std::invalid_argument("moving-spring pendulums: masses, lengths and g must be > 0");
  }
}

void MovingSpringPendulums::drift(double t, const double* x, double* f) const {
  const double a = std::sin(p_.w * t);
  const double cart1 = std::sin(p_.w1 * t), cart2 = std::sin(p_.w2 * t) + p_.spacing;
  const double cl = p_.c * p_.l;
  const double spring = p_.k * (a - cl) / (p_.c * p_.m * p_.l * p_.l);
  const double ratio = p_.m / p_.cart_mass;
  f[0] = p_.gravity / cl * x[0] - ratio * x[1] * x[1] * std::sin(x[0]) +
         spring * (-a * x[0] + a * x[2] - cart1 + cart2);
  f[1] = p_.gravity / cl * x[2] - ratio * x[3] * x[3] * std::sin(x[2]) +
         spring * (-a * x[2] + a * x[0] + cart1 - cart2);
}

void MovingSpringPendulums::input_gain(double, const double*, double* g) const {
  const double b = 1.0 / (p_.c * p_.m * p_.l * p_.l);
  g[0] = b, g[1] = 0.0, g[2] = 0.0, g[3] = b;
}

}  // namespace afc::design
