// Seed 001 Example 1: the single-link flexible-joint robot (eqs. (46)-(50)).
#pragma once

#include "afc/design/plants/plant.hpp"

namespace afc::design {

/// I q1'' + M g L sin q1 + K (q1 - q2) = 0,  J q2'' - K (q1 - q2) = u.
/// J is not given by the paper; J = 1 makes K / (I J) = 1 as its eq. (50) needs (specs A13).
struct FlexibleJointParams {
  double link_inertia = 1.0;   ///< I
  double motor_inertia = 1.0;  ///< J
  double mass = 1.0;           ///< M
  double length = 1.0;         ///< L
  double stiffness = 1.0;      ///< K
  double gravity = 9.8;
};

/// Physical coordinates x = [q1, q1', q2, q2'] (eq. (47)).
class FlexibleJointRobot final : public Plant {
 public:
  explicit FlexibleJointRobot(const FlexibleJointParams& p);
  int state_dimension() const override { return 4; }
  void derivative(const double* x, const PlantInput& in, double* dx) const override;
  /// z = [q1, q1', q1'', q1'''] of eq. (49) for a physical state x.
  void to_companion(const double* x, double* z) const;
  /// The inverse map of eq. (49).
  void from_companion(const double* z, double* x) const;
  const FlexibleJointParams& params() const { return p_; }

 private:
  FlexibleJointParams p_;
};

/// The same robot in the companion coordinates z of eq. (48):
///   z4' = -(K/I + K/J + (M g L / I) cos z1) z3 + (M g L / I)(z2^2 - K/J) sin z1 + (K/(I J)) u.
class FlexibleJointCompanion final : public SisoCompanionPlant {
 public:
  explicit FlexibleJointCompanion(const FlexibleJointParams& p);
  double f(const double* z) const override;
  double g(const double* z) const override;

 private:
  FlexibleJointParams p_;
};

}  // namespace afc::design
