#include "afc/design/plants/gyroscope.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace afc::design {
namespace {
void check(const GyroscopeParams& p) {
  for (double v : {p.j, p.i, p.e1, p.e2, p.delay}) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument("gyroscope: parameters must be > 0");
  }
}

double theta_acceleration(const GyroscopeParams& p, const PlantInput& in) {
  const double delayed_theta = in.delayed ? in.delayed[0][0] : 0.0;
  return in.u[0] / p.j + delayed_disturbance(p, delayed_theta) + (in.d ? in.d[0] : 0.0) / p.j;
}
}  // namespace

double precession_rate(const GyroscopeParams& p, double theta) {
  const double c = std::cos(theta);
  if (std::abs(p.e1 - p.e2) <= 1e-15 * std::max(p.e1, p.e2))
    return p.e1 / (p.j * (1.0 + c));
  const double s = std::sin(theta);
  return (p.e1 - p.e2 * c) / (p.j * s * s);
}

double spin_rate(const GyroscopeParams& p, double theta) {
  return p.e2 / p.i - precession_rate(p, theta) * std::cos(theta);
}

double delayed_disturbance(const GyroscopeParams& p, double delayed_theta) {
  const double rate = precession_rate(p, delayed_theta);
  const double s = std::sin(delayed_theta), c = std::cos(delayed_theta);
  return rate * rate * s * c - (p.e2 / p.j) * rate * s;
}

Gyroscope::Gyroscope(const GyroscopeParams& p) : p_(p) {
  check(p);
}

void Gyroscope::derivative(const double* x, const PlantInput& in, double* dx) const {
  dx[0] = x[1];
  dx[1] = theta_acceleration(p_, in);
  dx[2] = precession_rate(p_, x[0]);
  dx[3] = spin_rate(p_, x[0]);
}

GyroscopeSurrogate::GyroscopeSurrogate(const GyroscopeParams& p) : p_(p) {
  check(p);
}

void GyroscopeSurrogate::derivative(const double* x, const PlantInput& in, double* dx) const {
  dx[0] = x[1];
  dx[1] = theta_acceleration(p_, in);
  dx[2] = x[0];
}

}  // namespace afc::design
