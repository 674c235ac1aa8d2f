// The H-infinity robust term and the delayed-state gain estimate of seed 003 (Yu 2004,
// eqs. (11), (15)/(29)).
#pragma once

#include <Eigen/Core>

namespace afc::runtime {

/// With s = B^T P e_bar (B = [I; 0]), the robust part of the torque is -K(t) s where
///   K(t) = 1 / rho^2 + (1/2) sum_j vartheta_hat_j / eps_j,
/// and the delay bounds adapt as vartheta_hat' = (1/2) Gamma E_bar ||s||^2 (E_bar_j = 1/eps_j), a
/// non-decreasing estimate when Gamma E_bar >= 0 (no leakage, as printed; specs seed-003 4.2).
template <typename Scalar>
class HInfinityDelayTerm {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  /// `eps` holds eps_j > 0, `gamma` the r x r gain Gamma (positive definite).
  HInfinityDelayTerm(double rho, const Eigen::VectorXd& eps, const Eigen::MatrixXd& gamma,
                     double sample_time)
      : inverse_rho_squared_(1.0 / (rho * rho)),
        e_bar_(eps.cwiseInverse().template cast<Scalar>()),
        gamma_e_bar_((gamma * eps.cwiseInverse()).template cast<Scalar>()),
        dt_(sample_time),
        estimate_(Vector::Zero(eps.size())) {}

  void reset(const Vector& initial) noexcept { estimate_ = initial; }
  const Vector& estimate() const { return estimate_; }

  /// K(t) for the current estimate.
  Scalar gain() const noexcept {
    return Scalar(inverse_rho_squared_) + Scalar(0.5) * e_bar_.dot(estimate_);
  }

  /// One Euler step of the estimate for the current ||s||^2.
  void update(const Scalar& s_norm_squared) noexcept {
    estimate_ += (Scalar(dt_) * Scalar(0.5) * s_norm_squared) * gamma_e_bar_;
  }

 private:
  double inverse_rho_squared_;
  Vector e_bar_, gamma_e_bar_;
  double dt_;
  Vector estimate_;
};

}  // namespace afc::runtime
