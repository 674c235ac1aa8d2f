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

double InvertedPendulum::f(const double* x) const {
  return drift_formula(x);
}

double InvertedPendulum::g(const double* x) const {
  return gain_formula(x);
}

}  // namespace afc::design
