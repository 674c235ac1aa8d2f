// Plant models for simulation: x' = F(t, x, u) + (disturbance channel).
#pragma once

namespace afc::design {

/// A continuous-time plant driven by a scalar input u and a scalar matched disturbance d.
class Plant {
 public:
  virtual ~Plant() = default;
  virtual int state_dimension() const = 0;
  /// dx = x'(t) for state x, input u and disturbance d. Arrays have state_dimension() entries.
  virtual void derivative(double t, const double* x, double u, double d, double* dx) const = 0;
};

/// A SISO plant in companion (Brunovsky) form (seed 000 eq. (1)):
///   x_1' = x_2, ..., x_{n-1}' = x_n,  x_n' = f(x) + g(x) u + d.
/// f and g are exposed for model-based baselines (feedback linearisation) and for tests.
class CompanionPlant : public Plant {
 public:
  virtual double drift(const double* x) const = 0;       ///< f(x)
  virtual double input_gain(const double* x) const = 0;  ///< g(x)

  void derivative(double /*t*/, const double* x, double u, double d, double* dx) const override {
    const int n = state_dimension();
    for (int i = 0; i + 1 < n; ++i)
      dx[i] = x[i + 1];
    dx[n - 1] = drift(x) + input_gain(x) * u + d;
  }
};

}  // namespace afc::design
