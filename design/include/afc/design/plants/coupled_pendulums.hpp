// Two inverted pendulums on carts coupled by a spring: seed 002's fixed spring (eq. (40), after
// Da 2000) and seed 001's moving spring (eqs. (58)-(59), after its ref. [7]).
#pragma once

#include "afc/design/plants/plant.hpp"

namespace afc::design {

/// Seed 002: for i != j,
///   x_i2' = [g/(c l) - k a (a - c l)/(c m l^2)] x_i1 - (m/M) sin(x_i1) x_i2^2
///           + k a (a - c l)/(c m l^2) x_j1 + u_i / (c m l^2) + d_i,   c = m / (m + M).
/// ("ka" is the spring constant times the attachment height, specs seed-002 item 16.)
struct FixedSpringPendulumsParams {
  double m = 1.0, cart_mass = 5.0, a = 0.2, l = 1.0, k = 1.0, gravity = 9.8;
};

class FixedSpringPendulums final : public CompanionPlant {
 public:
  explicit FixedSpringPendulums(const FixedSpringPendulumsParams& p);
  double coupling() const { return kappa_; }  ///< k a (a - c l) / (c m l^2)
  double self_gain() const { return a11_; }   ///< g / (c l) - coupling
  double input_scale() const { return b_; }   ///< 1 / (c m l^2)
  void drift(double t, const double* x, double* f) const override;
  void input_gain(double t, const double* x, double* g) const override;

 private:
  FixedSpringPendulumsParams p_;
  double kappa_, a11_, b_;
};

/// Seed 001 (the spec's medium-confidence reading): the spring's attachment a(t) = sin(w t) moves
/// and the carts follow x_1(t) = sin(w1 t), x_2(t) = sin(w2 t) + L:
///   f_1 = (g/(c l)) x11 - (m/M) x12^2 sin x11
///         + k [a(t) - c l] / (c m l^2) (-a(t) x11 + a(t) x21 - x_1(t) + x_2(t)),
///   f_2 symmetric (with x_1(t) - x_2(t)), g_1 = g_2 = 1 / (c m l^2).
/// Defaults follow specs seed-001 A18: M = m = 10, l = 1, c = 0.5, w = 5, w1 = 2, w2 = 3, L = 2,
/// g = 9.8, k = 1 (k is not given by the paper).
struct MovingSpringPendulumsParams {
  double m = 10.0, cart_mass = 10.0, l = 1.0, c = 0.5, w = 5.0, w1 = 2.0, w2 = 3.0, spacing = 2.0;
  double k = 1.0, gravity = 9.8;
};

class MovingSpringPendulums final : public CompanionPlant {
 public:
  explicit MovingSpringPendulums(const MovingSpringPendulumsParams& p);
  void drift(double t, const double* x, double* f) const override;
  void input_gain(double t, const double* x, double* g) const override;

 private:
  MovingSpringPendulumsParams p_;
};

}  // namespace afc::design
