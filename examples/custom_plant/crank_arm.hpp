// A plant that afc does not ship: a single-link arm swung by a linear actuator on a crank, with
// Coulomb and viscous friction in the pivot and a hardening return spring. It is written the way a
// user adds their own plant: derive from afc::design::SisoCompanionPlant and give f and g of
//   q'' = f(q, q') + g(q, q') u + d.
#pragma once

#include <cmath>

#include "afc/design/plants/plant.hpp"

namespace custom {

struct CrankArmParams {
  double inertia = 0.02;         ///< J about the pivot [kg m^2]
  double gravity_torque = 0.44;  ///< m g l_c [N m]
  double viscous = 0.02;         ///< b [N m s/rad]
  double coulomb = 0.05;         ///< F_c [N m]
  double stiction_speed = 0.01;  ///< v_s [rad/s] of the smooth sign tanh(q' / v_s)
  double spring_linear = 0.2;    ///< k_1 [N m/rad]
  double spring_cubic = 1.0;     ///< k_3 [N m/rad^3]
  double crank_radius = 0.05;    ///< r [m]: the actuator force u [N] acts with moment arm r cos q
};

/// x = [q, q'] (angle from the vertical [rad] and its rate), u = actuator force [N]:
///   J q'' = r cos(q) u - m g l_c sin q - b q' - F_c tanh(q' / v_s) - k_1 q - k_3 q^3 + J d.
/// g(x) = r cos(q) / J > 0 for |q| < pi/2, which the seed-000 controller assumes (its b_hat
/// estimates g and is held above b_hat_floor).
class CrankArm final : public afc::design::SisoCompanionPlant {
 public:
  explicit CrankArm(const CrankArmParams& params) : SisoCompanionPlant(2), p_(params) {}

  double f(const double* x) const override {
    const double q = x[0], rate = x[1];
    const double torque = -p_.gravity_torque * std::sin(q) - p_.viscous * rate -
                          p_.coulomb * std::tanh(rate / p_.stiction_speed) - p_.spring_linear * q -
                          p_.spring_cubic * q * q * q;
    return torque / p_.inertia;
  }

  double g(const double* x) const override { return p_.crank_radius * std::cos(x[0]) / p_.inertia; }

  const CrankArmParams& params() const { return p_; }

 private:
  CrankArmParams p_;
};

}  // namespace custom
