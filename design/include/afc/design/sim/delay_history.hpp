// Past states of a delayed plant, interpolated to any earlier time at RK4's order.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace afc::design {

/// Stores x(t_k) and x'(t_k) on the plant grid t_k = k h for the last delay / h + 3 points and
/// evaluates x(tau) by cubic Hermite interpolation (error O(h^4), matching RK4). Before t = 0 the
/// history is the constant initial state. Memory is sized at construction.
class DelayHistory {
 public:
  DelayHistory(Eigen::Index n, double h, double max_delay, const Eigen::VectorXd& initial)
      : h_(h),
        capacity_(static_cast<long>(std::ceil(max_delay / h)) + 3),
        initial_(initial),
        states_(static_cast<std::size_t>(capacity_), Eigen::VectorXd::Zero(n)),
        rates_(static_cast<std::size_t>(capacity_), Eigen::VectorXd::Zero(n)) {}

  /// Records the state and its derivative at grid point k (called with k = 0, 1, 2, ...).
  void push(long k, const Eigen::VectorXd& x, const Eigen::VectorXd& rate) {
    states_[static_cast<std::size_t>(k % capacity_)] = x;
    rates_[static_cast<std::size_t>(k % capacity_)] = rate;
    newest_ = k;
  }

  /// x(tau) into out; tau must not exceed the newest recorded time.
  void evaluate(double tau, Eigen::VectorXd& out) const {
    if (tau <= 0.0 || newest_ < 0) {
      out = initial_;
      return;
    }
    const double position = tau / h_;
    long k = static_cast<long>(std::floor(position));
    double s = position - static_cast<double>(k);
    if (k >= newest_) {  // at (or by rounding just past) the newest point
      out = states_[static_cast<std::size_t>(newest_ % capacity_)];
      return;
    }
    if (s < 1e-12)
      s = 0.0;
    const Eigen::VectorXd& x0 = states_[static_cast<std::size_t>(k % capacity_)];
    const Eigen::VectorXd& x1 = states_[static_cast<std::size_t>((k + 1) % capacity_)];
    const Eigen::VectorXd& f0 = rates_[static_cast<std::size_t>(k % capacity_)];
    const Eigen::VectorXd& f1 = rates_[static_cast<std::size_t>((k + 1) % capacity_)];
    const double s2 = s * s, s3 = s2 * s;
    out = (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * h_ * f0 + (-2 * s3 + 3 * s2) * x1 +
          (s3 - s2) * h_ * f1;
  }

 private:
  double h_;
  long capacity_;
  Eigen::VectorXd initial_;
  std::vector<Eigen::VectorXd> states_, rates_;
  long newest_ = -1;
};

}  // namespace afc::design
