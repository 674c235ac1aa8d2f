#include "afc/design/plants/flexible_joint.hpp"

#include <cmath>
#include <stdexcept>

namespace afc::design {
namespace {
void check(const FlexibleJointParams& p) {
  for (double v : {p.link_inertia, p.motor_inertia, p.mass, p.length, p.stiffness, p.gravity}) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument("flexible joint: parameters must be > 0");
  }
}
}  // namespace

FlexibleJointRobot::FlexibleJointRobot(const FlexibleJointParams& p) : p_(p) {
  check(p);
}

void FlexibleJointRobot::derivative(const double* x, const PlantInput& in, double* dx) const {
  const double mgl = p_.mass * p_.gravity * p_.length;
  const double u = in.u[0] + (in.d ? in.d[0] : 0.0);
  dx[0] = x[1];
  dx[1] =
      -(mgl / p_.link_inertia) * std::sin(x[0]) - (p_.stiffness / p_.link_inertia) * (x[0] - x[2]);
  dx[2] = x[3];
  dx[3] = (p_.stiffness / p_.motor_inertia) * (x[0] - x[2]) + u / p_.motor_inertia;
}

void FlexibleJointRobot::to_companion(const double* x, double* z) const {
  const double a = p_.mass * p_.gravity * p_.length / p_.link_inertia,
               k = p_.stiffness / p_.link_inertia;
  z[0] = x[0];
  z[1] = x[1];
  z[2] = -a * std::sin(x[0]) - k * (x[0] - x[2]);
  z[3] = -a * x[1] * std::cos(x[0]) - k * (x[1] - x[3]);
}

void FlexibleJointRobot::from_companion(const double* z, double* x) const {
  const double a = p_.mass * p_.gravity * p_.length / p_.link_inertia,
               k = p_.stiffness / p_.link_inertia;
  x[0] = z[0];
  x[1] = z[1];
  x[2] = z[0] + (z[2] + a * std::sin(z[0])) / k;
  x[3] = z[1] + (z[3] + a * z[1] * std::cos(z[0])) / k;
}

FlexibleJointCompanion::FlexibleJointCompanion(const FlexibleJointParams& p)
    : SisoCompanionPlant(4), p_(p) {
  check(p);
}

double FlexibleJointCompanion::f(const double* z) const {
  const double a = p_.mass * p_.gravity * p_.length / p_.link_inertia;
  const double k_i = p_.stiffness / p_.link_inertia, k_j = p_.stiffness / p_.motor_inertia;
  return -(k_i + k_j + a * std::cos(z[0])) * z[2] + a * (z[1] * z[1] - k_j) * std::sin(z[0]);
}

double FlexibleJointCompanion::g(const double*) const {
  return p_.stiffness / (p_.link_inertia * p_.motor_inertia);
}

}  // namespace afc::design
