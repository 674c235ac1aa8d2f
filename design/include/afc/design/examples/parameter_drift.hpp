// Seed 000 Example 1: parameter drift of a gradient law, and its cure by generalized projection.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "afc/design/plants/plant.hpp"
#include "afc/runtime/adaptation/generalized_projection.hpp"

namespace afc::design {

/// The closed loop of seed 000 eqs. (30), (27) and (28) or (33)-(34), in continuous time:
///   x_1' = a_1 x_2 + u_1 + d,  x_2' = a_2 x_1 + u_2 + d,   u_1 = -a1_hat x_2,  u_2 = -a2_hat x_1,
///   a_hat' = gamma phi (gradient)  or  gamma phi - gamma sigma_a a_hat (generalized projection),
///   phi = [x_1 x_2, x_2 x_1]^T,
///   d(t) = -(3/7)(1+t)^(-10/7) - (1+t)^(-3/7) + (1/2)(1+t)^(-2/7).
/// With a = (1, 1), gamma = 1/14, x(0) = (1, 1), a_hat(0) = (1/2, 1/2) the gradient law gives the
/// closed forms x_i = (1+t)^(-3/7) and a_i_hat = (1/2)(1+t)^(1/7) (eqs. (31)-(32)): a_hat drifts.
/// The state is [x_1, x_2, a1_hat, a2_hat]; the projection is the runtime's own block.
struct ParameterDriftLoop {
  Eigen::Vector2d a{1.0, 1.0};
  double gamma = 1.0 / 14.0;
  runtime::AdaptationLaw law = runtime::AdaptationLaw::kGradient;
  runtime::ProjectionBand band{1.5, 1.0};

  static double disturbance(double t) {
    return -(3.0 / 7.0) * std::pow(1.0 + t, -10.0 / 7.0) - std::pow(1.0 + t, -3.0 / 7.0) +
           0.5 * std::pow(1.0 + t, -2.0 / 7.0);
  }

  void operator()(double t, const Eigen::VectorXd& s, Eigen::VectorXd& ds) const {
    const double d = disturbance(t);
    const Eigen::Vector2d a_hat(s[2], s[3]);
    ds[0] = a[0] * s[1] - a_hat[0] * s[1] + d;
    ds[1] = a[1] * s[0] - a_hat[1] * s[0] + d;
    Eigen::Vector2d rate = gamma * Eigen::Vector2d(s[0] * s[1], s[1] * s[0]);
    if (law == runtime::AdaptationLaw::kGeneralizedProjection) {
      runtime::apply_generalized_projection(a_hat, rate, band, gamma);
    }
    ds[2] = rate[0];
    ds[3] = rate[1];
  }
};

struct ParameterDriftPlantParams {
  double a1 = 1.0, a2 = 1.0;
};

/// The plant of the loop above without its adaptive law, for controllers of one's own: two
/// outputs of relative degree 1, x_1' = a_1 x_2 + u_1 + d_1, x_2' = a_2 x_1 + u_2 + d_2 (the paper
/// drives both with the same d(t), ParameterDriftLoop::disturbance).
class ParameterDriftPlant final : public CompanionPlant {
 public:
  explicit ParameterDriftPlant(const ParameterDriftPlantParams& p)
      : CompanionPlant({1, 1}, 2), p_(p) {}
  const ParameterDriftPlantParams& params() const { return p_; }
  void drift(double, const double* x, double* f) const override {
    f[0] = p_.a1 * x[1];
    f[1] = p_.a2 * x[0];
  }
  void input_gain(double, const double*, double* g) const override {
    g[0] = 1.0, g[1] = 0.0, g[2] = 0.0, g[3] = 1.0;
  }

 private:
  ParameterDriftPlantParams p_;
};

}  // namespace afc::design
