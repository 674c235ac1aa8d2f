// Cart-pole inverted pendulum of seed 000 eq. (51) (Examples 2 and 3).
#pragma once

#include <cmath>

#include "afc/design/plants/plant.hpp"

namespace afc::design {

struct InvertedPendulumParams {
  double cart_mass = 1.0;    ///< M [kg]
  double pole_mass = 0.1;    ///< m [kg]
  double half_length = 0.5;  ///< l [m], half the rod length
  double gravity = 9.8;      ///< g [m/s^2]
};

/// x_1 = pole angle from the vertical [rad], x_2 = its rate, u = force on the cart [N]:
///   x_2' = (m l x_2^2 sin x_1 cos x_1 - (M + m) g sin x_1 - u cos x_1)
///          / (m l cos^2 x_1 - (4/3) l (M + m)) + d.
/// The denominator is < 0 for every x_1 (since m cos^2 <= m < (4/3)(M + m)), so the model is
/// defined everywhere; g(x) > 0 for |x_1| < pi/2. Multiplied through by -1/(M + m) this is the form
/// seed 002 writes (eq. (39)), so the same model serves both seeds.
class InvertedPendulum final : public SisoCompanionPlant {
 public:
  /// Throws std::invalid_argument unless all parameters are finite and > 0.
  explicit InvertedPendulum(const InvertedPendulumParams& params);

  double f(const double* x) const override;
  double g(const double* x) const override;
  const InvertedPendulumParams& params() const { return params_; }

  /// f(x) in any scalar with sin and cos (double, or ceres::Jet for derivatives through the
  /// simulated plant); the double virtual f() is this with T = double.
  template <typename T>
  T drift_formula(const T* x) const {
    using std::cos;
    using std::sin;
    const T s = sin(x[0]), c = cos(x[0]);
    const double total = params_.cart_mass + params_.pole_mass;
    return (params_.pole_mass * params_.half_length * x[1] * x[1] * s * c -
            total * params_.gravity * s) /
           denominator(x[0]);
  }

  /// g(x) in any scalar with cos; the double virtual g() is this with T = double.
  template <typename T>
  T gain_formula(const T* x) const {
    using std::cos;
    return -cos(x[0]) / denominator(x[0]);
  }

 private:
  // m l cos^2 x_1 - (4/3) l (M + m), < 0 for every angle.
  template <typename T>
  T denominator(const T& angle) const {
    using std::cos;
    const T c = cos(angle);
    const double total = params_.cart_mass + params_.pole_mass;
    return params_.pole_mass * params_.half_length * c * c -
           (4.0 / 3.0) * params_.half_length * total;
  }

  InvertedPendulumParams params_;
};

}  // namespace afc::design
