// Seed 003's single-actuated gyroscope with a delayed-state disturbance (Yu 2004, eqs. (35)-(39)),
// and the kinematic surrogate the spec recommends as the tracking benchmark (specs seed-003 A2).
#pragma once

#include "afc/design/plants/plant.hpp"

namespace afc::design {

struct GyroscopeParams {
  double j = 1.0;       ///< J
  double i = 2.0;       ///< I
  double e1 = 1.0;      ///< E1
  double e2 = 1.0;      ///< E2
  double delay = 0.02;  ///< h [s]
};

/// The precession rate psi'(theta) = (E1 - E2 cos theta) / (J sin^2 theta) (eq. (38)); for
/// E1 = E2 = E the removable singularity at theta = 0 is taken out: psi' = E / (J (1 + cos theta)).
double precession_rate(const GyroscopeParams& p, double theta);
/// beta' = E2 / I - psi' cos theta (eq. (39)).
double spin_rate(const GyroscopeParams& p, double theta);
/// The delayed torque term of eq. (35) divided by J:
///   psi'(theta_h)^2 sin theta_h cos theta_h - (E2 / J) psi'(theta_h) sin theta_h,  theta_h =
///   theta(t - h).
double delayed_disturbance(const GyroscopeParams& p, double delayed_theta);

/// The physical plant, x = [theta, theta', psi, beta]: theta'' = tau / J + delayed term + w / J,
/// psi' and beta' from the conservation laws. psi grows without bound (psi' >= E / (2 J)), so the
/// paper's unit step in psi cannot be tracked: use it as a stress test only.
class Gyroscope final : public Plant {
 public:
  explicit Gyroscope(const GyroscopeParams& p);
  int state_dimension() const override { return 4; }
  std::vector<double> delays() const override { return {p_.delay}; }
  void derivative(const double* x, const PlantInput& in, double* dx) const override;

 private:
  GyroscopeParams p_;
};

/// The surrogate, x = [theta, theta', psi]: theta'' = tau / J + delayed term + w / J, psi' = theta,
/// which makes the paper's reference model (41) and controller consistent.
class GyroscopeSurrogate final : public Plant {
 public:
  explicit GyroscopeSurrogate(const GyroscopeParams& p);
  int state_dimension() const override { return 3; }
  std::vector<double> delays() const override { return {p_.delay}; }
  void derivative(const double* x, const PlantInput& in, double* dx) const override;

 private:
  GyroscopeParams p_;
};

}  // namespace afc::design
