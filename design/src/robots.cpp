#include "afc/design/plants/robots.hpp"

#include <Eigen/LU>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace afc::design {
namespace {

void require_positive(std::initializer_list<double> values, const char* what) {
  for (double v : values) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string(what) + ": parameters must be > 0");
  }
}

void write_row_major(const Eigen::Matrix2d& m, double* out) {
  out[0] = m(0, 0), out[1] = m(0, 1), out[2] = m(1, 0), out[3] = m(1, 1);
}

}  // namespace

PlanarArm::PlanarArm(const PlanarArmParams& p) : CompanionPlant({2, 2}, 2) {
  require_positive({p.m1, p.me, p.l1, p.lc1, p.lce, p.i1, p.ie}, "planar arm");
  a1_ = p.i1 + p.m1 * p.lc1 * p.lc1 + p.ie + p.me * p.lce * p.lce + p.me * p.l1 * p.l1;
  a2_ = p.ie + p.me * p.lce * p.lce;
  a3_ = p.me * p.l1 * p.lce * std::cos(p.delta_e);
  a4_ = p.me * p.l1 * p.lce * std::sin(p.delta_e);
}

Eigen::Matrix2d PlanarArm::mass_matrix(double q2) const {
  const double c = std::cos(q2), s = std::sin(q2);
  Eigen::Matrix2d m;
  m(0, 0) = a1_ + 2 * a3_ * c + 2 * a4_ * s;
  m(0, 1) = m(1, 0) = a2_ + a3_ * c + a4_ * s;
  m(1, 1) = a2_;
  return m;
}

void PlanarArm::drift(double, const double* x, double* f) const {
  const double q1d = x[1], q2 = x[2], q2d = x[3];
  const double h = a3_ * std::sin(q2) - a4_ * std::cos(q2);
  const Eigen::Vector2d c_qd(-h * q2d * q1d - h * (q1d + q2d) * q2d, h * q1d * q1d);
  const Eigen::Vector2d acc = -mass_matrix(q2).inverse() * c_qd;
  f[0] = acc[0];
  f[1] = acc[1];
}

void PlanarArm::input_gain(double, const double* x, double* g) const {
  write_row_major(mass_matrix(x[2]).inverse(), g);
}

UniformRodArm::UniformRodArm(const UniformRodArmParams& p) : CompanionPlant({2, 2}, 2), p_(p) {
  require_positive({p.m1, p.m2, p.l1, p.l2, p.gravity}, "uniform-rod arm");
}

Eigen::Matrix2d UniformRodArm::mass_matrix(double th2) const {
  const double c = std::cos(th2);
  Eigen::Matrix2d m;
  m(0, 0) =
      (p_.m1 / 4 + p_.m2) * p_.l1 * p_.l1 + p_.m2 / 4 * p_.l2 * p_.l2 + p_.m2 * p_.l1 * p_.l2 * c;
  m(0, 1) = m(1, 0) = p_.m2 / 4 * p_.l2 * p_.l2 + p_.m2 / 2 * p_.l1 * p_.l2 * c;
  m(1, 1) = p_.m2 / 4 * p_.l2 * p_.l2;
  return m;
}

Eigen::Vector2d UniformRodArm::gravity_torque(double th1, double th2) const {
  const double second = 0.5 * p_.m2 * p_.l2 * p_.gravity * std::cos(th1 + th2);
  return {(p_.m1 / 2 + p_.m2) * p_.gravity * p_.l1 * std::cos(th1) + second, second};
}

void UniformRodArm::drift(double, const double* x, double* f) const {
  const double th1d = x[1], th2 = x[2], th2d = x[3];
  const double k = 0.5 * p_.m2 * p_.l1 * p_.l2 * std::sin(th2);
  const Eigen::Vector2d c_thd(-k * (2 * th1d * th2d + th2d * th2d), k * th1d * th1d);
  const Eigen::Vector2d acc = -mass_matrix(th2).inverse() * (c_thd + gravity_torque(x[0], th2));
  f[0] = acc[0];
  f[1] = acc[1];
}

void UniformRodArm::input_gain(double, const double* x, double* g) const {
  write_row_major(mass_matrix(x[2]).inverse(), g);
}

}  // namespace afc::design
