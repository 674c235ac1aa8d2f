// The classical fourth-order Runge-Kutta step.
#pragma once

#include <Eigen/Core>

namespace afc::design {

/// Stage buffers of rk4_step, sized once.
struct Rk4Workspace {
  explicit Rk4Workspace(Eigen::Index n) : k1(n), k2(n), k3(n), k4(n), stage(n) {}
  Eigen::VectorXd k1, k2, k3, k4, stage;
};

/// As rk4_step, with the first stage k1 = f(t, x) already in w.k1.
template <typename Rhs>
void rk4_step_with_first_stage(Rhs&& f, double t, double h, Eigen::VectorXd& x, Rk4Workspace& w) {
  w.stage = x + (0.5 * h) * w.k1;
  f(t + 0.5 * h, w.stage, w.k2);
  w.stage = x + (0.5 * h) * w.k2;
  f(t + 0.5 * h, w.stage, w.k3);
  w.stage = x + h * w.k3;
  f(t + h, w.stage, w.k4);
  x += (h / 6.0) * (w.k1 + 2.0 * w.k2 + 2.0 * w.k3 + w.k4);
}

/// x <- x + h/6 (k1 + 2 k2 + 2 k3 + k4) for x' = f(t, x); f(t, x, out) writes x' into out.
template <typename Rhs>
void rk4_step(Rhs&& f, double t, double h, Eigen::VectorXd& x, Rk4Workspace& w) {
  f(t, x, w.k1);
  rk4_step_with_first_stage(f, t, h, x, w);
}

}  // namespace afc::design
