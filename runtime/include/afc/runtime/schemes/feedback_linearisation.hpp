// Baseline: feedback linearisation with the known model, for block-companion plants
// y_i^(r_i) = F_i(x) + sum_j G_ij(x) u_j (every output of relative degree 2, as in the seeds' arms
// and pendulums). It is what the adaptive schemes approximate, and what a user compares them with.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <cstdint>
#include <stdexcept>

#include "afc/runtime/faults.hpp"

namespace afc::runtime {

/// u = G(x)^{-1} (-F(x) + v + K_0 s), with e_i = r_i - y_i, s_i = e_i' + lambda_i e_i and
/// v_i = r_i'' + lambda_i e_i' (seed 004 eq. (11)): the filtered errors then obey s' = -K_0 s
/// exactly, s_i(t) = s_i(0) e^{-k_i t}. `Model` provides
///   void drift(const double* x, double* f) const;         // p values
///   void input_gain(const double* x, double* g) const;    // p x p, row-major
/// State x = [y_1, y_1', y_2, y_2', ...], reference r = [r_1, r_1', r_1'', r_2, ...].
template <typename Model>
class FeedbackLinearisation {
 public:
  FeedbackLinearisation(Model model, const Eigen::VectorXd& lambda, const Eigen::VectorXd& k0)
      : model_(std::move(model)),
        lambda_(lambda),
        k0_(k0),
        p_(lambda.size()),
        f_(p_),
        g_(p_, p_),
        gain_row_major_(p_ * p_),
        nu_(p_),
        solution_(Eigen::VectorXd::Zero(p_)),
        previous_(Eigen::VectorXd::Zero(p_)),
        lu_(p_) {
    // The sizes are fixed here, once: step() writes G(x) into a buffer of p x p entries.
    if (lambda.size() < 1 || lambda.size() != k0.size()) {
      throw std::invalid_argument(
          "feedback linearisation: lambda and k0 need the same size, at least 1 output");
    }
  }

  void reset() noexcept {
    faults_ = kFaultNone;
    previous_.setZero();
  }
  std::uint32_t faults() const { return faults_; }

  void step(const double* x, const double* r, double* u) noexcept {
    faults_ = kFaultNone;
    Eigen::Map<Eigen::VectorXd> out(u, p_);
    for (Eigen::Index i = 0; i < p_; ++i) {
      if (!valid_input(x[2 * i]) || !valid_input(x[2 * i + 1]) || !valid_input(r[3 * i]) ||
          !valid_input(r[3 * i + 1]) || !valid_input(r[3 * i + 2])) {
        out = previous_;
        faults_ |= kFaultNonFiniteInput;
        return;
      }
    }
    model_.drift(x, f_.data());
    double* const gain = gain_row_major_.data();
    model_.input_gain(x, gain);
    for (Eigen::Index i = 0; i < p_; ++i) {
      for (Eigen::Index j = 0; j < p_; ++j)
        g_(i, j) = gain[i * p_ + j];
      const double e = r[3 * i] - x[2 * i], e_dot = r[3 * i + 1] - x[2 * i + 1];
      const double s = e_dot + lambda_[i] * e;
      nu_[i] = -f_[i] + r[3 * i + 2] + lambda_[i] * e_dot + k0_[i] * s;
    }
    lu_.compute(g_);
    solution_.noalias() = lu_.solve(nu_);
    if (!solution_.allFinite()) {
      out = previous_;
      faults_ |= kFaultNonFiniteOutput;
      return;
    }
    out = solution_;
    previous_ = solution_;
  }

 private:
  Model model_;
  Eigen::VectorXd lambda_, k0_;
  Eigen::Index p_;
  Eigen::VectorXd f_;
  Eigen::MatrixXd g_;
  Eigen::VectorXd gain_row_major_;  ///< G(x) as the model writes it (row-major, p x p)
  Eigen::VectorXd nu_, solution_, previous_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  std::uint32_t faults_ = kFaultNone;
};

}  // namespace afc::runtime
