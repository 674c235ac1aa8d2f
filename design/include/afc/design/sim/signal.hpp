// Time signals for references and disturbances.
#pragma once

#include <cmath>

namespace afc::design {

/// offset + amplitude * shape(omega t + phase), with shape sine or square (+1 where
/// sin(omega t + phase) >= 0, else -1: "positive first", specs A.11 item 12).
struct Signal {
  enum class Shape { kConstant, kSine, kSquare };
  Shape shape = Shape::kConstant;
  double amplitude = 0.0;
  double angular_frequency = 1.0;  ///< omega [rad/s]
  double phase = 0.0;              ///< [rad]
  double offset = 0.0;

  double value(double t) const { return derivative(t, 0); }

  /// d^k/dt^k of the signal. The square wave's derivatives are taken as 0 (piecewise constant),
  /// so it should not be used as a reference that must be differentiated.
  double derivative(double t, int order) const {
    const double arg = angular_frequency * t + phase;
    switch (shape) {
      case Shape::kConstant:
        return order == 0 ? offset : 0.0;
      case Shape::kSquare:
        return order == 0 ? offset + (std::sin(arg) >= 0.0 ? amplitude : -amplitude) : 0.0;
      case Shape::kSine: {
        // d^k/dt^k sin(arg) = omega^k sin(arg + k pi/2)
        const double scale = amplitude * std::pow(angular_frequency, order);
        double v = 0.0;
        switch (order % 4) {
          case 0:
            v = std::sin(arg);
            break;
          case 1:
            v = std::cos(arg);
            break;
          case 2:
            v = -std::sin(arg);
            break;
          default:
            v = -std::cos(arg);
            break;
        }
        return (order == 0 ? offset : 0.0) + scale * v;
      }
    }
    return 0.0;
  }
};

}  // namespace afc::design
