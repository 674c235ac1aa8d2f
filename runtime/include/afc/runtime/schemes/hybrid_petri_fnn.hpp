// Seed 002: hybrid direct/indirect adaptive Petri fuzzy-neural output-feedback control with a
// state observer (Chien et al. 2012, Theorem 2, eqs. (11), (16)-(18), (26)-(38)), for p outputs
// with chains of order n.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/runtime/adaptation/generalized_projection.hpp"
#include "afc/runtime/adaptation/improved_projection.hpp"
#include "afc/runtime/conditioning/bounds.hpp"
#include "afc/runtime/conditioning/mu_switched_solve.hpp"
#include "afc/runtime/faults.hpp"
#include "afc/runtime/observers/error_observer.hpp"
#include "afc/runtime/petri/petri_basis.hpp"
#include "afc/runtime/robust/variable_structure.hpp"

namespace afc::runtime {

struct HybridPetriFnnParams {
  int outputs = 1;  ///< p
  int order = 2;    ///< n (chain length of every output)
  double sample_time = 1e-3;
  std::vector<InputPartition> partitions;  ///< one per estimated state (p n), grid basis psi
  GaussianForm membership_form = GaussianForm::kUnitExponent;
  UnfiredRuleNormalisation normalisation = UnfiredRuleNormalisation::kMaskedRenormalised;
  double k_a = 0.4, k_b = 300.0;     ///< dynamic threshold (16); k_a = 0 turns the tokens off
  Eigen::VectorXd kc, ko;            ///< n each, ErrorObserver conventions
  Eigen::VectorXd initial_estimate;  ///< x_hat(0) (p n); e_hat(0) = y_m(0) - x_hat(0)
  double alpha = 0.3;                ///< weight of the indirect law
  double gamma_f = 5.0, gamma_g = 5.0, gamma_d = 5.0;
  ProjectionBand band_f{50.0, 1.5}, band_g{20.0, 1.5}, band_d{100.0, 1.5};
  ImprovedProjectionMode projection = ImprovedProjectionMode::kRecommended;
  double mu = 0.5, eps_g = 0.1;  ///< (8)-(9): k_G = 1 when |det G_hat| <= eps_G
  Eigen::VectorXd rho, varpi;    ///< p each: u_s = rho sat(e_o / varpi) (35)
  Eigen::MatrixXd theta_f0;      ///< h x p
  Eigen::MatrixXd theta_g0;      ///< h x p^2, column i p + j holds theta_gij
  Eigen::MatrixXd theta_d0;      ///< h x p
  double output_limit = std::numeric_limits<double>::infinity();
};

/// Per sample (e_o = y_m - y measured, e_hat the observer state, x_hat = y_m - e_hat):
///   E = sum e_o^2 / 2,  d_th = k_a e^{-k_b E} / (1 + e^{-k_b E}),  psi = Petri basis (x_hat)
///   nu = -F_hat + y_m^(n) + [K_c^T e_hat_i],  u_I = (G_hat + k_G mu I)^{-1} nu        (5)-(9)
///   u = alpha u_I + (1 - alpha) theta_D^T psi + rho sat(e_o / varpi)                   (36)
/// then one Euler step of theta' = gamma Proj(theta, tau) with tau_f = -e_o psi,
/// tau_g = -e_o psi u_I, tau_D = +e_o psi (the sign fix of specs 5.3), a radial clip to zeta m
/// in the recommended mode, and of the observer (11). With alpha = 0 the f, g laws are frozen,
/// with alpha = 1 the direct law. With the kUnmasked normalisation the tokens only select which
/// consequents adapt (specs 2.5 (C)). step() is noexcept and does not allocate.
template <typename Scalar>
class HybridPetriFnnController {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  explicit HybridPetriFnnController(const HybridPetriFnnParams& p)
      : params_(p),
        basis_((validate(p), p.partitions), p.membership_form),
        solver_(p.outputs, p.mu, p.eps_g) {
    const Eigen::Index np = p.outputs, h = static_cast<Eigen::Index>(basis_.rule_count());
    for (int i = 0; i < p.outputs; ++i)
      observers_.emplace_back(p.kc, p.ko, p.sample_time);
    psi_.resize(h);
    tau_.resize(h);
    z_.resize(np * p.order);
    initial_error_.resize(p.order);
    e_o_.resize(np);
    nu_.resize(np);
    u_i_.resize(np);
    g_hat_.resize(np, np);
    reset();
  }

  void reset() noexcept {
    theta_f_ = params_.theta_f0.template cast<Scalar>();
    theta_g_ = params_.theta_g0.template cast<Scalar>();
    theta_d_ = params_.theta_d0.template cast<Scalar>();
    initialised_ = false;
    for (int i = 0; i < params_.outputs; ++i)
      previous_[i] = Scalar(0);
    faults_ = kFaultNone;
  }

  std::uint32_t faults() const { return faults_; }
  /// Blocks: theta_f1..p, then theta_g11..pp, then theta_D1..p.
  Eigen::Index parameter_block_count() const {
    return theta_f_.cols() + theta_g_.cols() + theta_d_.cols();
  }
  Scalar consequent_norm(Eigen::Index k) const {
    if (k < theta_f_.cols())
      return theta_f_.col(k).norm();
    k -= theta_f_.cols();
    if (k < theta_g_.cols())
      return theta_g_.col(k).norm();
    return theta_d_.col(k - theta_g_.cols()).norm();
  }
  const PetriTokenLayer& tokens() const { return basis_.tokens(); }
  GainSwitch last_gain_switch() const { return last_switch_; }
  const Vector& error_estimate(int output) const {
    return observers_[static_cast<std::size_t>(output)].estimate();
  }
  /// x_hat = y_m - e_hat of the last step() (p n entries, output-major): the estimate the Petri
  /// basis reads. Meaningful after a step() that did not hold for a non-finite input.
  const Vector& state_estimate() const { return z_; }

  /// x = [x_11..x_1n, x_21, ...] of which only the outputs x_i1 are read; r = per output
  /// [y_m, y_m', ..., y_m^(n)]; writes u (p values).
  void step(const Scalar* x, const Scalar* r, Scalar* u) noexcept {
    using std::isfinite;
    const int n = params_.order, p = params_.outputs;
    faults_ = kFaultNone;
    for (int i = 0; i < p; ++i) {
      if (!valid_input(x[i * n]))
        return hold(u, kFaultNonFiniteInput);
      for (int k = 0; k <= n; ++k) {
        if (!valid_input(r[i * (n + 1) + k]))
          return hold(u, kFaultNonFiniteInput);
      }
    }
    if (!initialised_) {
      for (int i = 0; i < p; ++i) {
        for (int k = 0; k < n; ++k)
          initial_error_[k] = r[i * (n + 1) + k] - Scalar(params_.initial_estimate[i * n + k]);
        observers_[static_cast<std::size_t>(i)].reset(initial_error_);
      }
      initialised_ = true;
    }
    Scalar energy(0);
    for (int i = 0; i < p; ++i) {
      const Vector& e_hat = observers_[static_cast<std::size_t>(i)].estimate();
      e_o_[i] = r[i * (n + 1)] - x[i * n];
      energy += Scalar(0.5) * e_o_[i] * e_o_[i];
      for (int k = 0; k < n; ++k)
        z_[i * n + k] = r[i * (n + 1) + k] - e_hat[k];
    }
    const Scalar threshold =
        params_.k_a > 0.0 ? dynamic_threshold(energy, params_.k_a, params_.k_b) : Scalar(0);
    basis_.evaluate(z_.data(), threshold, params_.normalisation, psi_.data());

    for (int i = 0; i < p; ++i) {
      const Vector& e_hat = observers_[static_cast<std::size_t>(i)].estimate();
      Scalar kc_e(0);
      for (int k = 0; k < n; ++k)
        kc_e += Scalar(params_.kc[k]) * e_hat[k];
      nu_[i] = -theta_f_.col(i).dot(psi_) + r[i * (n + 1) + n] + kc_e;
      for (int j = 0; j < p; ++j)
        g_hat_(i, j) = theta_g_.col(i * p + j).dot(psi_);
    }
    last_switch_ = solver_.solve(g_hat_, nu_, u_i_);
    if (last_switch_ == GainSwitch::kFailed)
      return hold(u, kFaultNonFiniteOutput);
    if (last_switch_ != GainSwitch::kPlain)
      faults_ |= kFaultGainFloorActive;
    const Scalar alpha(params_.alpha);
    for (int i = 0; i < p; ++i) {
      Scalar value = alpha * u_i_[i] + (Scalar(1) - alpha) * theta_d_.col(i).dot(psi_) +
                     variable_structure_term(e_o_[i], params_.rho[i], params_.varpi[i]);
      if (!isfinite(value))
        return hold(u, kFaultNonFiniteOutput);
      if (clip_output(value, params_.output_limit))
        faults_ |= kFaultOutputSaturated;
      u[i] = value;
    }

    const Scalar dt(params_.sample_time);
    const bool adapt_indirect = params_.alpha > 0.0, adapt_direct = params_.alpha < 1.0;
    for (int i = 0; i < p; ++i) {
      if (adapt_indirect) {
        tau_ = -e_o_[i] * psi_;
        adapt(theta_f_.col(i), params_.gamma_f, params_.band_f, dt);
        for (int j = 0; j < p; ++j) {
          tau_ = (-e_o_[i] * u_i_[j]) * psi_;
          adapt(theta_g_.col(i * p + j), params_.gamma_g, params_.band_g, dt);
        }
      }
      if (adapt_direct) {
        tau_ = e_o_[i] * psi_;
        adapt(theta_d_.col(i), params_.gamma_d, params_.band_d, dt);
      }
      observers_[static_cast<std::size_t>(i)].update(e_o_[i]);
      previous_[i] = u[i];
    }
  }

  static bool validate(const HybridPetriFnnParams& p) {
    auto fail = [](const std::string& field, const std::string& why) {
      throw std::invalid_argument(field + ": " + why);
    };
    if (p.outputs < 1 || p.outputs > 8)
      fail("outputs", "must lie in [1, 8]");
    if (p.order < 1 || p.order > 8)
      fail("order", "must lie in [1, 8]");
    const Eigen::Index np = p.outputs, n = p.order;
    if (static_cast<Eigen::Index>(p.partitions.size()) != np * n)
      fail("memberships", "needs one input per estimated state (p n)");
    Eigen::Index h = 1;
    for (const auto& part : p.partitions)
      h *= static_cast<Eigen::Index>(part.centres.size());
    if (p.kc.size() != n || p.ko.size() != n)
      fail("kc", "kc and ko need n entries");
    if (p.initial_estimate.size() != np * n || !p.initial_estimate.allFinite())
      fail("initial_estimate", "needs p n finite entries");
    if (p.theta_f0.rows() != h || p.theta_f0.cols() != np)
      fail("theta_f0", "must be h x p");
    if (p.theta_g0.rows() != h || p.theta_g0.cols() != np * np)
      fail("theta_g0", "must be h x p^2");
    if (p.theta_d0.rows() != h || p.theta_d0.cols() != np)
      fail("theta_d0", "must be h x p");
    if (p.rho.size() != np || p.varpi.size() != np)
      fail("rho", "rho and varpi need p entries");
    for (Eigen::Index i = 0; i < np; ++i) {
      if (!(p.rho[i] >= 0.0) || !(p.varpi[i] >= 0.0))
        fail("rho", "rho and varpi must be >= 0");
    }
    if (!(p.alpha >= 0.0 && p.alpha <= 1.0))
      fail("alpha", "must lie in [0, 1]");
    if (!(p.sample_time > 0.0))
      fail("sample_time", "must be > 0");
    if (!(p.mu > p.eps_g && p.eps_g > 0.0))
      fail("mu", "needs mu > eps_G > 0 (keeps the shifted gain away from 0)");
    if (!(p.k_a >= 0.0 && p.k_b >= 0.0))
      fail("k_a", "k_a and k_b must be >= 0");
    for (const ProjectionBand* b : {&p.band_f, &p.band_g, &p.band_d}) {
      if (!(b->radius > 0.0) || !(b->zeta >= 1.0 && b->zeta <= 2.0))
        fail("projection", "radii must be > 0 and zeta in [1, 2]");
    }
    if (!(p.gamma_f >= 0.0 && p.gamma_g >= 0.0 && p.gamma_d >= 0.0))
      fail("gamma", "learning rates must be >= 0");
    if (!(p.output_limit > 0.0))
      fail("output_limit", "must be > 0");
    if (!p.kc.allFinite() || !p.ko.allFinite() || !std::isfinite(p.mu) || !std::isfinite(p.alpha))
      fail("kc", "gains, mu and alpha must be finite");
    struct Block {
      const Eigen::MatrixXd* theta;
      const ProjectionBand* band;
      const char* name;
    };
    for (const Block& b :
         {Block{&p.theta_f0, &p.band_f, "theta_f0"}, Block{&p.theta_g0, &p.band_g, "theta_g0"},
          Block{&p.theta_d0, &p.band_d, "theta_d0"}}) {
      if (!b.theta->allFinite())
        fail(b.name, "must be finite");
      for (Eigen::Index k = 0; k < b.theta->cols(); ++k) {
        if (b.theta->col(k).norm() > b.band->zeta * b.band->radius)
          fail(b.name, "every column must start inside its projection bound zeta m");
      }
    }
    return true;
  }

 private:
  template <typename Block>
  void adapt(Block theta, double gamma, const ProjectionBand& band, const Scalar& dt) noexcept {
    if (params_.normalisation == UnfiredRuleNormalisation::kUnmasked &&
        !basis_.tokens().fell_back()) {
      const auto& fired = basis_.tokens().fired();
      for (Eigen::Index k = 0; k < tau_.size(); ++k) {
        if (!fired[static_cast<std::size_t>(k)])
          tau_[k] = Scalar(0);
      }
    }
    apply_improved_projection(theta, tau_, band, params_.projection);
    theta += (dt * Scalar(gamma)) * tau_;
    if (params_.projection == ImprovedProjectionMode::kRecommended)
      clip_to_ball(theta, Scalar(band.zeta * band.radius));
  }

  void hold(Scalar* u, std::uint32_t fault) noexcept {
    faults_ |= fault;
    for (int i = 0; i < params_.outputs; ++i)
      u[i] = previous_[i];
  }

  HybridPetriFnnParams params_;
  PetriFuzzyBasis<Scalar> basis_;
  MuSwitchedSolver<Scalar> solver_;
  std::vector<ErrorObserver<Scalar>> observers_;
  Matrix theta_f_, theta_g_, theta_d_, g_hat_;
  Vector psi_, tau_, z_, e_o_, nu_, u_i_, initial_error_;
  bool initialised_ = false;
  GainSwitch last_switch_ = GainSwitch::kPlain;
  Scalar previous_[8] = {};
  std::uint32_t faults_ = kFaultNone;
};

}  // namespace afc::runtime
