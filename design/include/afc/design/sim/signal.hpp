// Time signals for references and disturbances.
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace afc::design {

/// A deterministic function of time:
///   kConstant:  offset
///   kSine:      offset + amplitude sin(omega t + phase)
///   kSquare:    offset + amplitude sq(omega t + phase), sq = +1 where sin >= 0 else -1
///               ("positive first", specs A.11 item 12)
///   kUniform:   offset + amplitude * U[-1, 1], a fresh draw held for `hold` seconds
///   kGaussian:  offset + amplitude * N(0, 1) (amplitude = standard deviation), held likewise
///   kSum:       offset + the sum of `terms` (e.g. seed 002's 0.1 sin(0.5 t) + 0.1 cos t)
///   kExponential: offset + amplitude exp(rate t) (with a sine, the exact output of a first-order
///               prefilter driven by a sine, seed 001 Ex. 1)
///   kReferenceModel: a staircase command c(t) (= offset before the first step, steps[j].second
///               from t = steps[j].first on) filtered by the critically damped reference model
///               (omega / (s + omega))^n (n = model_order), at rest at `offset` for t < 0:
///                 y(t) = offset + sum_j dc_j H(t - t_j),  H(tau) = 1 - e^{-w tau} sum_{k<n}
///                 (w tau)^k / k!  (n = 2: 1 - (1 + w tau) e^{-w tau}),
///               dc_j the jump at t_j. Its derivatives are exact: y .. y^(n-1) are continuous,
///               y^(n) jumps at the steps, so n must be at least the number of
///               derivatives the controller reads (Scenario::validate checks this).
/// The random shapes are counter-based: the value on [k hold, (k+1) hold) is a hash of (seed, k),
/// so it is a pure function of t: any evaluation order, RK4 stage or thread gives the same signal.
struct Signal {
  enum class Shape {
    kConstant,
    kSine,
    kSquare,
    kUniform,
    kGaussian,
    kSum,
    kExponential,
    kReferenceModel
  };
  Shape shape = Shape::kConstant;
  double amplitude = 0.0;
  double angular_frequency = 1.0;  ///< omega [rad/s]
  double phase = 0.0;              ///< [rad]
  double offset = 0.0;
  std::uint64_t seed = 1;       ///< random shapes
  double hold = 1e-3;           ///< random shapes: how long each draw is held [s]
  std::vector<Signal> terms{};  ///< kSum only
  double rate = 0.0;            ///< kExponential only [1/s]
  int model_order = 2;          ///< kReferenceModel only: the model's order n (1 ... 8)
  /// kReferenceModel only: the command's steps (time [s], new value), times non-decreasing.
  std::vector<std::pair<double, double>> steps{};

  /// A staircase command filtered by the critically damped model (omega / (s + omega))^n.
  static Signal reference_model(std::vector<std::pair<double, double>> command_steps,
                                double bandwidth, int n = 2, double initial = 0.0) {
    Signal s;
    s.shape = Shape::kReferenceModel;
    s.steps = std::move(command_steps);
    s.angular_frequency = bandwidth;
    s.model_order = n;
    s.offset = initial;
    return s;
  }

  /// offset + sum of the given terms.
  static Signal sum(std::vector<Signal> parts, double offset = 0.0) {
    Signal s;
    s.shape = Shape::kSum;
    s.offset = offset;
    s.terms = std::move(parts);
    return s;
  }

  double value(double t) const { return derivative(t, 0); }

  /// d^k/dt^k of the signal. Square waves and the random shapes are piecewise constant: their
  /// derivatives are taken as 0, so they should not be used as references that are differentiated.
  double derivative(double t, int order) const {
    const double arg = angular_frequency * t + phase;
    switch (shape) {
      case Shape::kConstant:
        return order == 0 ? offset : 0.0;
      case Shape::kExponential:
        return (order == 0 ? offset : 0.0) + amplitude * std::pow(rate, order) * std::exp(rate * t);
      case Shape::kSum: {
        double v = order == 0 ? offset : 0.0;
        for (const Signal& term : terms)
          v += term.derivative(t, order);
        return v;
      }
      case Shape::kReferenceModel: {
        double v = order == 0 ? offset : 0.0, level = offset;
        for (const auto& [time, value] : steps) {
          if (t >= time)
            v += (value - level) * model_step_derivative(t - time, order);
          level = value;
        }
        return v;
      }
      case Shape::kSquare:
        return order == 0 ? offset + (std::sin(arg) >= 0.0 ? amplitude : -amplitude) : 0.0;
      case Shape::kUniform:
        return order == 0 ? offset + amplitude * (2.0 * unit(draw_index(t), 0) - 1.0) : 0.0;
      case Shape::kGaussian:
        return order == 0 ? offset + amplitude * gaussian(draw_index(t)) : 0.0;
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

  /// True for shapes whose derivatives are meaningful (a reference must be one of these).
  bool differentiable() const {
    if (shape == Shape::kSum) {
      for (const Signal& term : terms) {
        if (!term.differentiable())
          return false;
      }
      return true;
    }
    return shape == Shape::kConstant || shape == Shape::kSine || shape == Shape::kExponential ||
           shape == Shape::kReferenceModel;
  }

 private:
  /// d^k/dtau^k of the model's unit-step response H at tau >= 0. For k >= 1 it is the
  /// (k-1)-th derivative of the impulse response w^n tau^(n-1) e^{-w tau} / (n-1)!, by Leibniz:
  /// d^m [tau^p e^{-w tau}] = sum_i C(m, i) p!/(p-i)! tau^(p-i) (-w)^(m-i) e^{-w tau}.
  double model_step_derivative(double tau, int k) const {
    const int n = model_order;
    const double w = angular_frequency, decay = std::exp(-w * tau);
    if (k == 0) {
      double term = 1.0, sum = 1.0;  // sum_{j<n} (w tau)^j / j!
      for (int j = 1; j < n; ++j) {
        term *= w * tau / j;
        sum += term;
      }
      return 1.0 - decay * sum;
    }
    const int m = k - 1, p = n - 1;
    double gain = std::pow(w, n);  // w^n / (n-1)!
    for (int j = 2; j <= p; ++j)
      gain /= j;
    double v = 0.0, binomial = 1.0, falling = 1.0;  // C(m, i), p!/(p-i)!
    for (int i = 0; i <= m && i <= p; ++i) {
      v += binomial * falling * std::pow(tau, p - i) * std::pow(-w, m - i);
      binomial = binomial * (m - i) / (i + 1);
      falling *= p - i;
    }
    return gain * v * decay;
  }

  std::uint64_t draw_index(double t) const {
    const double k = std::floor(t / hold + 1e-9);
    return k > 0.0 ? static_cast<std::uint64_t>(k) : 0u;
  }
  // splitmix64 of (seed, index, stream): a well-mixed 64-bit hash, mapped to (0, 1).
  double unit(std::uint64_t index, std::uint64_t stream) const {
    std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + index * 0xBF58476D1CE4E5B9ull +
                      stream * 0x94D049BB133111EBull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
  }
  double gaussian(std::uint64_t index) const {  // Box-Muller
    const double u1 = unit(index, 1), u2 = unit(index, 2);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
};

}  // namespace afc::design
