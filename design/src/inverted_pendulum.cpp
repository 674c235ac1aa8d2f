#include "afc/design/plants/inverted_pendulum.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace afc::design {

InvertedPendulum::InvertedPendulum(const InvertedPendulumParams& params)
    : SisoCompanionPlant(2), params_(params) {
  const auto check = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string(name) + ": must be finite and > 0");
    }
  };
  check(params.cart_mass, "cart_mass");
  check(params.pole_mass, "pole_mass");
  check(params.half_length, "half_length");
  check(params.gravity, "gravity");
}

double InvertedPendulum::denominator(double angle) const {
  const double c = std::cos(angle);
  const double total = params_.cart_mass + params_.pole_mass;
  return params_.pole_mass * params_.half_length * c * c -
         (4.0 / 3.0) * params_.half_length * total;
}

double InvertedPendulum::f(const double* x) const {
  const double s = std::sin(x[0]), c = std::cos(x[0]);
  const double total = params_.cart_mass + params_.pole_mass;
  return (params_.pole_mass * params_.half_length * x[1] * x[1] * s * c -
          total * params_.gravity * s) /
         denominator(x[0]);
}

double InvertedPendulum::g(const double* x) const {
  return -std::cos(x[0]) / denominator(x[0]);
}

}  // namespace afc::design
