// The tracking-error observers of seeds 001 and 002 (Mohammadzadeh & Hashemzadeh 2015 eq. (10);
// Chien et al. 2012 eq. (11)), discretised by forward Euler at the sample time.
#pragma once

#include <Eigen/Core>

namespace afc::runtime {

/// e_hat' = (A - B Kc^T) e_hat + Ko (e_1 - C^T e_hat), with A the n x n shift matrix, B = e_n and
/// C = e_1: the observer needs only the measured output error e_1. Kc is in the controller's
/// companion convention (its first entry is the constant coefficient); Ko in the observer's
/// (A - Ko C^T has first column -Ko, characteristic polynomial s^n + Ko_1 s^{n-1} + ... + Ko_n).
/// Euler is stable when T_s times the fastest observer pole stays below 2.
template <typename Scalar>
class ErrorObserver {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  ErrorObserver(const Eigen::VectorXd& kc, const Eigen::VectorXd& ko, double sample_time)
      : kc_(kc.template cast<Scalar>()),
        ko_(ko.template cast<Scalar>()),
        dt_(sample_time),
        estimate_(Vector::Zero(kc.size())),
        rate_(kc.size()) {}

  void reset(const Vector& initial) noexcept { estimate_ = initial; }
  const Vector& estimate() const { return estimate_; }
  /// e_1 - e_hat_1 before the last update.
  Scalar innovation() const { return innovation_; }

  /// One Euler step driven by the measured output error e_1.
  void update(const Scalar& measured_error) noexcept {
    const Eigen::Index n = estimate_.size();
    innovation_ = measured_error - estimate_[0];
    for (Eigen::Index i = 0; i + 1 < n; ++i)
      rate_[i] = estimate_[i + 1];
    rate_[n - 1] = -kc_.dot(estimate_);
    rate_ += innovation_ * ko_;
    estimate_ += Scalar(dt_) * rate_;
  }

 private:
  Vector kc_, ko_;
  double dt_;
  Vector estimate_, rate_;
  Scalar innovation_ = Scalar(0);
};

}  // namespace afc::runtime
