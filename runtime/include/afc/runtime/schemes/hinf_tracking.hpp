// Seed 003 (Yu 2004): H-infinity tracking with an adaptive gain for delayed-state uncertainty
// (Lemma 1, eq. (54)) and, optionally, its adaptive fuzzy-neural part (AFNC, Theorem 1, eq. (55)),
// for the gyroscope surrogate of specs seed-003 A2. The reference model is part of the controller.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/runtime/faults.hpp"
#include "afc/runtime/robust/hinf_term.hpp"
#include "afc/runtime/rules/grid_basis.hpp"

namespace afc::runtime {

/// The weight law of the fuzzy-neural part (specs seed-003 5.7; the printed (28) needs the true
/// weights and is not implementable).
enum class FuzzyNeuralLaw {
  /// B (recommended): composite adaptation, c' = -P1 (W^T s + W_f^T eps_f / 2), with the
  /// prediction error eps_f = W_f c - y_f of the filtered model (H = lambda_f / (s + lambda_f)),
  /// and (P1^{-1})' = -alpha P1^{-1} + W_f^T W_f.
  kComposite,
  /// C: gradient with the P1 gain, c' = -P1 W^T s, (P1^{-1})' = -alpha P1^{-1} + W^T W.
  kGradient,
};

/// The AFNC part: W c with W = [theta' phi^T, theta phi^T, psi phi^T] (1 x 3N) and phi the
/// normalised basis over x = [theta', theta, psi] (specs 7.7, 7.8).
struct FuzzyNeuralPart {
  bool enabled = false;
  std::vector<InputPartition> partitions;  ///< over [theta', theta, psi]
  GaussianForm membership_form = GaussianForm::kHalfExponent;
  FuzzyNeuralLaw law = FuzzyNeuralLaw::kComposite;
  double initial_weight = 10.0;   ///< c_hat(0), every entry (the example's value)
  double initial_gain = 1.0;      ///< P1(0) = initial_gain I
  double alpha0 = 1.0, k0 = 1.0;  ///< alpha = alpha0 max(0, 1 - lambda_max(P1) / k0)
  double filter_rate = 10.0;      ///< lambda_f of the composite law [1/s]
  double b_hat = 1.0;             ///< B_hat (J = 1 in the example)
};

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
  FuzzyNeuralPart fuzzy_neural;
};

/// tau = theta_m'' - F e_bar [+ W c_hat] - K(t) s,  s = B^T P e_bar,  K(t) = 1/rho^2 + (1/2)
/// E_bar^T vartheta_hat, vartheta_hat' = (1/2) Gamma E_bar s^2 (eqs. (11), (15), (54), (55)); the
/// reference model advances one RK4 step per sample. With the fuzzy-neural part, c_hat and P1
/// follow the chosen FuzzyNeuralLaw; P1 is propagated in its inverse form exactly over a sample
/// (a rank-one Sherman-Morrison update, so it stays symmetric positive definite for any step)
/// and lambda_max(P1) is tracked by one warm-started power iteration per sample.
/// x = [theta, theta', psi]; reference[0] = r_m; u[0] = tau. step() does not allocate.
class HInfinityTrackingController {
 public:
  explicit HInfinityTrackingController(const HInfinityTrackingParams& p)
      : p_((validate(p), p)), gain_(p.rho, p.eps, p.gamma, p.sample_time) {
    if (p.fuzzy_neural.enabled) {
      basis_ = GridBasis<double>(p.fuzzy_neural.partitions, p.fuzzy_neural.membership_form);
      const Eigen::Index n = static_cast<Eigen::Index>(basis_.rule_count());
      phi_.resize(n);
      w_.resize(3 * n);
      w_filtered_.resize(3 * n);
      p1_w_.resize(3 * n);
      power_.resize(3 * n);
      power_next_.resize(3 * n);
      weights_.resize(3 * n);
      p1_.resize(3 * n, 3 * n);
    }
    reset();
  }

  void reset() noexcept {
    model_.setZero();
    gain_.reset(Eigen::VectorXd::Zero(p_.eps.size()));
    faults_ = kFaultNone;
    tau_ = 0.0;
    if (p_.fuzzy_neural.enabled) {
      weights_.setConstant(p_.fuzzy_neural.initial_weight);
      p1_.setIdentity();
      p1_ *= p_.fuzzy_neural.initial_gain;
      power_.setConstant(1.0 / std::sqrt(static_cast<double>(power_.size())));
      lambda_max_ = p_.fuzzy_neural.initial_gain;
      w_filtered_.setZero();
      filtered_tau_ = filtered_rate_ = 0.0;
      filters_started_ = false;
    }
  }
  std::uint32_t faults() const { return faults_; }
  double adaptive_gain() const { return gain_.gain(); }
  /// a_hat_l = phi^T c_l (l = 1, 2, 3) at the last sample: the estimated model coefficients.
  Eigen::Vector3d model_estimates() const {
    if (!p_.fuzzy_neural.enabled)
      return Eigen::Vector3d::Zero();
    const Eigen::Index n = phi_.size();
    return {phi_.dot(weights_.segment(0, n)), phi_.dot(weights_.segment(n, n)),
            phi_.dot(weights_.segment(2 * n, n))};
  }
  double lambda_max_p1() const { return lambda_max_; }
  Eigen::Index parameter_block_count() const { return p_.fuzzy_neural.enabled ? 1 : 0; }
  double consequent_norm(Eigen::Index) const { return weights_.norm(); }

  static bool validate(const HInfinityTrackingParams& p) {
    auto fail = [](const std::string& field, const std::string& why) {
      throw std::invalid_argument(field + ": " + why);
    };
    if (!(p.sample_time > 0.0))
      fail("sample_time", "must be > 0");
    if (!(p.rho > 0.0) || !std::isfinite(p.rho))
      fail("rho", "must be finite and > 0");
    if (!p.feedback.allFinite() || !p.bt_p.allFinite())
      fail("feedback", "feedback and bt_p must be finite");
    if (p.eps.size() < 1 || p.gamma.rows() != p.eps.size() || p.gamma.cols() != p.eps.size())
      fail("gamma", "must be r x r for r = size of eps");
    for (Eigen::Index j = 0; j < p.eps.size(); ++j) {
      if (!(p.eps[j] > 0.0) || !std::isfinite(p.eps[j]))
        fail("eps", "entries must be finite and > 0");
    }
    if (!p.gamma.allFinite() || !(p.gamma - p.gamma.transpose()).isZero(0.0))
      fail("gamma", "must be finite and symmetric");
    // Reference model s^3 + a2 s^2 + a1 s + a0 Hurwitz (Routh: all > 0 and a2 a1 > a0).
    if (!(p.a2 > 0.0 && p.a1 > 0.0 && p.a0 > 0.0 && p.a2 * p.a1 > p.a0))
      fail("a2", "the reference model s^3 + a2 s^2 + a1 s + a0 must be Hurwitz");
    const FuzzyNeuralPart& f = p.fuzzy_neural;
    if (!f.enabled)
      return true;
    if (f.partitions.size() != 3)
      fail("fuzzy_neural.partitions", "needs three inputs: theta', theta, psi");
    std::size_t rules = 1;
    for (const auto& part : f.partitions)
      rules *= part.centres.size();
    if (rules > 4096)
      fail("fuzzy_neural.partitions", "more than 4096 rules (P1 would be larger than 12288^2)");
    if (!(f.initial_gain > 0.0) || !(f.k0 > 0.0) || !(f.alpha0 >= 0.0))
      fail("fuzzy_neural.initial_gain", "initial_gain and k0 must be > 0, alpha0 >= 0");
    if (!(f.filter_rate > 0.0))
      fail("fuzzy_neural.filter_rate", "must be > 0");
    if (!(f.b_hat != 0.0) || !std::isfinite(f.b_hat) || !std::isfinite(f.initial_weight))
      fail("fuzzy_neural.b_hat", "b_hat must be finite and non-zero, initial_weight finite");
    return true;
  }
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
    double tau = theta_m_ddot - p_.feedback.dot(e_bar) - gain_.gain() * s;
    if (p_.fuzzy_neural.enabled) {
      const double features[3] = {x[1], x[0], x[2]};  // [theta', theta, psi]
      basis_.evaluate(features, phi_.data());
      const Eigen::Index n = phi_.size();
      for (int l = 0; l < 3; ++l)
        w_.segment(l * n, n) = features[l] * phi_;
      tau += w_.dot(weights_);
      tau /= p_.fuzzy_neural.b_hat;
    }
    if (!std::isfinite(tau)) {
      faults_ |= kFaultNonFiniteOutput;
      u[0] = tau_;
      return;
    }
    tau_ = tau;
    u[0] = tau_;
    gain_.update(s * s);
    if (p_.fuzzy_neural.enabled)
      adapt_fuzzy_neural(s, x[1]);
    // RK4 on the reference model with r held over the sample.
    const double h = p_.sample_time;
    const Eigen::Vector3d k1 = model_rate(model_, r), k2 = model_rate(model_ + 0.5 * h * k1, r),
                          k3 = model_rate(model_ + 0.5 * h * k2, r),
                          k4 = model_rate(model_ + h * k3, r);
    model_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }

 private:
  void adapt_fuzzy_neural(double s, double theta_rate) noexcept {
    const FuzzyNeuralPart& f = p_.fuzzy_neural;
    const double dt = p_.sample_time;
    // The regressor that drives P1: W itself (law C) or its filtered version (law B).
    const Eigen::VectorXd* regressor = &w_;
    double prediction_error = 0.0;
    if (f.law == FuzzyNeuralLaw::kComposite) {
      // H = lambda_f / (s + lambda_f), discretised exactly for inputs held over the sample.
      const double a = std::exp(-f.filter_rate * dt);
      if (!filters_started_) {
        filtered_rate_ = theta_rate;  // H[q'](0) = q'(0) makes H[q''] exact
        filters_started_ = true;
      }
      w_filtered_ = a * w_filtered_ + (1.0 - a) * w_;
      filtered_tau_ = a * filtered_tau_ + (1.0 - a) * f.b_hat * tau_;
      filtered_rate_ = a * filtered_rate_ + (1.0 - a) * theta_rate;
      const double y_f = filtered_tau_ - f.filter_rate * (theta_rate - filtered_rate_);
      prediction_error = w_filtered_.dot(weights_) - y_f;
      regressor = &w_filtered_;
    }
    // c' = -P1 (W^T s + W_f^T eps_f / 2), one Euler step with the current P1.
    p1_w_.noalias() = p1_ * w_;
    weights_ -= (dt * s) * p1_w_;
    if (f.law == FuzzyNeuralLaw::kComposite) {
      p1_w_.noalias() = p1_ * w_filtered_;
      weights_ -= (0.5 * dt * prediction_error) * p1_w_;
    }
    // Here p1_w_ = P1 v for the regressor v of either law.
    // P1^{-1} <- (1 - alpha dt) P1^{-1} + dt v v^T with v the regressor, inverted exactly:
    // P1 <- [P1 - dt (P1 v)(P1 v)^T / (beta + dt v^T P1 v)] / beta, beta = 1 - alpha dt.
    const double alpha = f.alpha0 * std::max(0.0, 1.0 - lambda_max_ / f.k0);
    const double beta = std::max(1.0 - alpha * dt, 1e-12);
    const double quadratic = regressor->dot(p1_w_);
    p1_.noalias() -= (dt / (beta + dt * quadratic)) * p1_w_ * p1_w_.transpose();
    p1_ /= beta;
    // lambda_max(P1) by one power iteration from the last estimate's vector.
    power_next_.noalias() = p1_ * power_;
    const double norm = power_next_.norm();
    if (norm > 0.0 && std::isfinite(norm)) {
      lambda_max_ = power_.dot(power_next_);
      power_ = power_next_ / norm;
    }
  }

  // [psi_m, psi_m', psi_m'']' with psi_m''' from the model equation.
  Eigen::Vector3d model_rate(const Eigen::Vector3d& m, double r) const {
    return {m[1], m[2], p_.b0 * r - p_.a2 * m[2] - p_.a1 * m[1] - p_.a0 * m[0]};
  }

  HInfinityTrackingParams p_;
  HInfinityDelayTerm<double> gain_;
  Eigen::Vector3d model_ = Eigen::Vector3d::Zero();
  GridBasis<double> basis_;
  Eigen::VectorXd phi_, w_, w_filtered_, p1_w_, power_, power_next_, weights_;
  Eigen::MatrixXd p1_;
  double lambda_max_ = 1.0, filtered_tau_ = 0.0, filtered_rate_ = 0.0;
  bool filters_started_ = false;
  double tau_ = 0.0;
  std::uint32_t faults_ = kFaultNone;
};

}  // namespace afc::runtime
