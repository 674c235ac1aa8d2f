// Baseline: PD control per output, with an optional model term (gravity compensation for robot
// arms, or a full computed-torque feed-forward), for block-companion plants whose outputs have
// relative degree 2. The simplest controller a user compares an adaptive scheme with.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "afc/runtime/faults.hpp"

namespace afc::runtime {

/// u_i = kp_i e_i + kd_i e_i' + feedforward_i(x, r), e = r - y. `Feedforward` provides
///   void operator()(const double* x, const double* r, double* out) const;   // p values
/// (use NoFeedforward for plain PD). State x = [y_1, y_1', y_2, ...], r = [r_1, r_1', r_1'', ...].
struct NoFeedforward {
  void operator()(const double*, const double*, double* out) const {
    for (int i = 0; i < 16; ++i)
      out[i] = 0.0;
  }
};

template <typename Feedforward = NoFeedforward>
class PdController {
 public:
  PdController(const Eigen::VectorXd& kp, const Eigen::VectorXd& kd, Feedforward feedforward = {})
      : kp_(kp), kd_(kd), feedforward_(std::move(feedforward)) {
    if (kp.size() != kd.size() || kp.size() < 1 || kp.size() > 16) {
      throw std::invalid_argument("PD: kp and kd need the same size, 1 to 16 outputs");
    }
  }

  void reset() noexcept {
    faults_ = kFaultNone;
    for (double& v : previous_)
      v = 0.0;
  }
  std::uint32_t faults() const { return faults_; }

  void step(const double* x, const double* r, double* u) noexcept {
    const Eigen::Index p = kp_.size();
    faults_ = kFaultNone;
    for (Eigen::Index i = 0; i < p; ++i) {
      if (!valid_input(x[2 * i]) || !valid_input(x[2 * i + 1]) || !valid_input(r[3 * i]) ||
          !valid_input(r[3 * i + 1]) || !valid_input(r[3 * i + 2]))
        return hold(u, kFaultNonFiniteInput);
    }
    double extra[16];
    feedforward_(x, r, extra);
    double value[16];
    for (Eigen::Index i = 0; i < p; ++i) {
      const double e = r[3 * i] - x[2 * i], e_dot = r[3 * i + 1] - x[2 * i + 1];
      value[i] = kp_[i] * e + kd_[i] * e_dot + extra[i];
      if (!std::isfinite(value[i]))
        return hold(u, kFaultNonFiniteOutput);
    }
    for (Eigen::Index i = 0; i < p; ++i)
      u[i] = previous_[i] = value[i];
  }

 private:
  /// Invalid data: the previous output is held (faults.hpp).
  void hold(double* u, std::uint32_t fault) noexcept {
    faults_ |= fault;
    for (Eigen::Index i = 0; i < kp_.size(); ++i)
      u[i] = previous_[i];
  }

  Eigen::VectorXd kp_, kd_;
  Feedforward feedforward_;
  double previous_[16] = {};
  std::uint32_t faults_ = kFaultNone;
};

}  // namespace afc::runtime
