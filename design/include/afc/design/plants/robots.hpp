// Two-link planar robot arms of seeds 001, 002 and 004, in the block-companion form
// q'' = F(q, q') + G(q) tau with G = M(q)^{-1}.
#pragma once

#include <Eigen/Core>

#include "afc/design/plants/plant.hpp"

namespace afc::design {

/// Seed 004 (B.8) and seed 001 (Ex. 2): horizontal plane, no gravity (Slotine & Li's arm),
///   M(q) q'' + C(q, q') q' = tau,  C = [-h q2', -h (q1' + q2'); h q1', 0],
///   M11 = a1 + 2 a3 cos q2 + 2 a4 sin q2, M12 = a2 + a3 cos q2 + a4 sin q2, M22 = a2,
///   h = a3 sin q2 - a4 cos q2,
///   a1 = I1 + m1 lc1^2 + Ie + me lce^2 + me l1^2, a2 = Ie + me lce^2,
///   a3 = me l1 lce cos delta_e, a4 = me l1 lce sin delta_e.
/// State x = [q1, q1', q2, q2'].
struct PlanarArmParams {
  double m1 = 1.0, me = 2.0, l1 = 1.0, lc1 = 0.5, lce = 0.5, i1 = 0.12, ie = 0.25;
  double delta_e = 0.5235987755982988;  ///< pi/6 [rad]
  /// Seed 004 prints lce = 0.5; seed 001 (and Slotine & Li) use lce = 0.6.
  static PlanarArmParams seed004() { return {}; }
  static PlanarArmParams seed001() {
    PlanarArmParams p;
    p.lce = 0.6;
    return p;
  }
};

class PlanarArm final : public CompanionPlant {
 public:
  explicit PlanarArm(const PlanarArmParams& params);
  Eigen::Vector4d constants() const { return {a1_, a2_, a3_, a4_}; }
  Eigen::Matrix2d mass_matrix(double q2) const;
  void drift(double t, const double* x, double* f) const override;
  void input_gain(double t, const double* x, double* g) const override;

 private:
  double a1_, a2_, a3_, a4_;
};

/// Seed 002 Example 2 (after Leu & Wang 2007): two uniform rods with gravity,
///   M11 = (m1/4 + m2) l1^2 + (m2/4) l2^2 + m2 l1 l2 cos th2,  M12 = (m2/4) l2^2 + (m2/2) l1 l2 cos
///   th2, M22 = (m2/4) l2^2, C th' = [-(1/2) m2 l1 l2 (2 th1' th2' + th2'^2) sin th2;  (1/2) m2 l1
///   l2 th1'^2 sin th2], Gr = [(m1/2 + m2) g l1 cos th1 + (1/2) m2 l2 g cos(th1 + th2);  (1/2) m2
///   l2 g cos(th1 + th2)].
struct UniformRodArmParams {
  double m1 = 0.5, m2 = 0.5, l1 = 1.0, l2 = 0.8, gravity = 9.8;
};

class UniformRodArm final : public CompanionPlant {
 public:
  explicit UniformRodArm(const UniformRodArmParams& params);
  Eigen::Matrix2d mass_matrix(double th2) const;
  Eigen::Vector2d gravity_torque(double th1, double th2) const;
  void drift(double t, const double* x, double* f) const override;
  void input_gain(double t, const double* x, double* g) const override;

 private:
  UniformRodArmParams p_;
};

}  // namespace afc::design
