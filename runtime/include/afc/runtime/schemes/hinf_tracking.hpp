// Seed 003 (Yu 2004) without its fuzzy-neural part: H-infinity tracking with an adaptive gain for
// delayed-state uncertainty, for the gyroscope surrogate of specs seed-003 A2, the paper's own
// comparison case. The reference model is part of the controller.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#include "afc/runtime/faults.hpp"
#include "afc/runtime/robust/hinf_term.hpp"

namespace afc::runtime {

struct HInfinityTrackingParams {
  double sample_time = 1e-4;
  /// Error feedback on e_bar = [e_theta', e_theta, e_psi] (e = q - q_m), eq. (54): 15, 75, 125.
  Eigen::Vector3d feedback{15.0, 75.0, 125.0};
  /// B^T P with P the Lyapunov solution for Lambda_c5 and B = [1 0 1]^T (specs 3.5).
  Eigen::Vector3d bt_p{0.04206, 4.8884, 9.1665};
  double rho = 0.5;
  Eigen::VectorXd eps = Eigen::VectorXd::Constant(1, 0.8);
  Eigen::MatrixXd gamma = Eigen::MatrixXd::Constant(1, 1, 2.0);
  /// Reference model psi_m''' + a2 psi_m'' + a1 psi_m' + a0 psi_m = b0 r_m, theta_m = psi_m'.
  double a2 = 15.0, a1 = 75.0, a0 = 125.0, b0 = 1.0;
};

/// tau = theta_m'' - F e_bar - K(t) s,  s = B^T P e_bar,  K(t) = 1/rho^2 + (1/2) E_bar^T
/// vartheta_hat, vartheta_hat' = (1/2) Gamma E_bar s^2 (eqs. (11), (15), (54)); the reference model
/// advances one RK4 step per sample. x = [theta, theta', psi]; reference[0] = r_m; u[0] = tau.
class HInfinityTrackingController {
 public:
  explicit HInfinityTrackingController(const HInfinityTrackingParams& p)
      : p_(p), gain_(p.rho, p.eps, p.gamma, p.sample_time) {
    reset();
  }

  void reset() noexcept {
    model_.setZero();
    gain_.reset(Eigen::VectorXd::Zero(p_.eps.size()));
    faults_ = kFaultNone;
    tau_ = 0.0;
  }
  std::uint32_t faults() const { return faults_; }
  double adaptive_gain() const { return gain_.gain(); }
  /// [psi_m, theta_m, theta_m'] of the reference model now.
  const Eigen::Vector3d& reference_model() const { return model_; }

  void step(const double* x, const double* reference, double* u) noexcept {
    faults_ = kFaultNone;
    if (!valid_input(x[0]) || !valid_input(x[1]) || !valid_input(x[2]) ||
        !valid_input(reference[0])) {
      faults_ |= kFaultNonFiniteInput;
      u[0] = tau_;
      return;
    }
    const double r = reference[0];
    const double theta_m_ddot = model_rate(model_, r)[2];
    const Eigen::Vector3d e_bar(x[1] - model_[2], x[0] - model_[1], x[2] - model_[0]);
    const double s = p_.bt_p.dot(e_bar);
    tau_ = theta_m_ddot - p_.feedback.dot(e_bar) - gain_.gain() * s;
    u[0] = tau_;
    gain_.update(s * s);
    // RK4 on the reference model with r held over the sample.
    const double h = p_.sample_time;
    const Eigen::Vector3d k1 = model_rate(model_, r), k2 = model_rate(model_ + 0.5 * h * k1, r),
                          k3 = model_rate(model_ + 0.5 * h * k2, r),
                          k4 = model_rate(model_ + h * k3, r);
    model_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }

 private:
  // [psi_m, psi_m', psi_m'']' with psi_m''' from the model equation.
  Eigen::Vector3d model_rate(const Eigen::Vector3d& m, double r) const {
    return {m[1], m[2], p_.b0 * r - p_.a2 * m[2] - p_.a1 * m[1] - p_.a0 * m[0]};
  }

  HInfinityTrackingParams p_;
  HInfinityDelayTerm<double> gain_;
  Eigen::Vector3d model_ = Eigen::Vector3d::Zero();
  double tau_ = 0.0;
  std::uint32_t faults_ = kFaultNone;
};

}  // namespace afc::runtime
