// Seed 004: adaptive fuzzy control of MIMO systems with a regularised inverse, an adaptive robust
// term and smoothly bounded inputs (Song, Fang, Liu, Lu 2020, eqs. (27)-(36)), for outputs of
// relative degree 2 (the paper's example; s_i = e_i' + lambda_i e_i).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/runtime/conditioning/bounds.hpp"
#include "afc/runtime/conditioning/regularised_inverse.hpp"
#include "afc/runtime/faults.hpp"
#include "afc/runtime/robust/delta_term.hpp"
#include "afc/runtime/rules/grid_basis.hpp"

namespace afc::runtime {

struct MimoRegularisedFuzzyParams {
  int outputs = 2;  ///< p (= number of inputs m here)
  double sample_time = 1e-4;
  std::vector<InputPartition> partitions;  ///< one per state (2p), shared basis xi
  GaussianForm membership_form = GaussianForm::kHalfExponent;
  Eigen::VectorXd lambda;    ///< p
  Eigen::VectorXd k0;        ///< p (K_0 = diag)
  Eigen::MatrixXd theta_f0;  ///< h x p: F_hat_i = theta_fi^T xi
  Eigen::MatrixXd theta_g0;  ///< h x (p p): column i p + j holds theta_gij
  double eta_f = 0.5, eta_g = 0.5, eta_0 = 0.2;
  double delta0 = 0.0;
  double eps0 = 1e-3;                                            ///< regularisation of the inverse
  Eigen::VectorXd epsbar_f;                                      ///< p
  Eigen::MatrixXd epsbar_g;                                      ///< p x p
  double input_bound = std::numeric_limits<double>::infinity();  ///< u_M (tanh bound); inf: none
  double guard = 1e-12;                                          ///< ||s||^2 below which u_r = 0
};

/// Per sample (e = y_d - y, the spec's restored signs):
///   s = e' + lambda e,  v = y_d'' + lambda e',  nu = -F_hat + v + K_0 s,
///   u_0 = (eps_0 I + G_hat G_hat^T)^{-1} nu,  u_c = G_hat^T u_0                       (28), (31)
///   W = |s|^T (epsbar_f + epsbar_g |u_c|) + eps_0 |s^T u_0|,  u_r = delta W s / ||s||^2  (30)
///   u = u_c + u_r,  applied u_a = u_M tanh(u / u_M)                                     (29), (36)
///   delta' = eta_0 W,  theta_fi' = -eta_f s_i xi,  theta_gij' = -eta_g s_i u_cj xi      (32)-(34)
/// with one forward-Euler step of the laws per sample. step() is noexcept and does not allocate.
template <typename Scalar>
class MimoRegularisedFuzzyController {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  explicit MimoRegularisedFuzzyController(const MimoRegularisedFuzzyParams& p)
      : params_((validate(p), p)),
        basis_(p.partitions, p.membership_form),
        inverse_(p.outputs, p.eps0) {
    const Eigen::Index n = p.outputs, h = static_cast<Eigen::Index>(basis_.rule_count());
    xi_.resize(h);
    s_.resize(n);
    nu_.resize(n);
    u0_.resize(n);
    uc_.resize(n);
    ur_.resize(n);
    f_hat_.resize(n);
    g_hat_.resize(n, n);
    reset();
  }

  void reset() noexcept {
    theta_f_ = params_.theta_f0.template cast<Scalar>();
    theta_g_ = params_.theta_g0.template cast<Scalar>();
    delta_ = Scalar(params_.delta0);
    faults_ = kFaultNone;
  }

  std::uint32_t faults() const { return faults_; }
  Scalar delta() const { return delta_; }
  const Vector& filtered_error() const { return s_; }

  /// x = [q_1, q_1', q_2, q_2', ...], r = [y_d1, y_d1', y_d1'', y_d2, ...]; writes the applied
  /// (bounded) inputs u_a.
  void step(const Scalar* x, const Scalar* r, Scalar* u) noexcept {
    using std::isfinite;
    const Eigen::Index n = params_.outputs;
    faults_ = kFaultNone;
    for (Eigen::Index i = 0; i < 2 * n; ++i) {
      if (!valid_input(x[i]))
        return hold(u, kFaultNonFiniteInput);
    }
    for (Eigen::Index i = 0; i < 3 * n; ++i) {
      if (!valid_input(r[i]))
        return hold(u, kFaultNonFiniteInput);
    }
    basis_.evaluate(x, xi_.data());
    f_hat_.noalias() = theta_f_.transpose() * xi_;
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j)
        g_hat_(i, j) = theta_g_.col(i * n + j).dot(xi_);
      const Scalar e = r[3 * i] - x[2 * i], e_dot = r[3 * i + 1] - x[2 * i + 1];
      s_[i] = e_dot + Scalar(params_.lambda[i]) * e;
      nu_[i] = -f_hat_[i] + r[3 * i + 2] + Scalar(params_.lambda[i]) * e_dot +
               Scalar(params_.k0[i]) * s_[i];
    }
    // u_0 = (eps_0 I + G G^T)^{-1} nu, then u_c = G^T u_0 (the inverse computes G^T y directly).
    if (!inverse_.apply(g_hat_, nu_, uc_))
      return hold(u, kFaultNonFiniteOutput);
    u0_ = inverse_.last_solution();
    const Scalar w =
        DeltaRobustTerm::weight(s_, uc_, u0_, params_.epsbar_f, params_.epsbar_g, params_.eps0);
    DeltaRobustTerm{params_.guard}.apply(s_, delta_, w, ur_);
    for (Eigen::Index j = 0; j < n; ++j) {
      Scalar value = uc_[j] + ur_[j];
      if (std::isfinite(params_.input_bound))
        value = smooth_bound(value, params_.input_bound);
      if (!isfinite(value))
        return hold(u, kFaultNonFiniteOutput);
      u[j] = value;
    }
    // Adaptation, one Euler step.
    const Scalar dt(params_.sample_time);
    for (Eigen::Index i = 0; i < n; ++i) {
      theta_f_.col(i) -= (dt * Scalar(params_.eta_f) * s_[i]) * xi_;
      for (Eigen::Index j = 0; j < n; ++j) {
        theta_g_.col(i * n + j) -= (dt * Scalar(params_.eta_g) * s_[i] * uc_[j]) * xi_;
      }
    }
    delta_ += dt * Scalar(params_.eta_0) * w;
    for (Eigen::Index j = 0; j < n; ++j)
      previous_[j] = u[j];
  }

  static bool validate(const MimoRegularisedFuzzyParams& p) {
    auto fail = [](const std::string& field, const std::string& why) {
      throw std::invalid_argument(field + ": " + why);
    };
    const Eigen::Index n = p.outputs;
    if (n < 1 || n > 8)
      fail("outputs", "must lie in [1, 8]");
    if (static_cast<Eigen::Index>(p.partitions.size()) != 2 * n)
      fail("memberships", "needs one input per state (2p)");
    std::size_t h = 1;
    for (const auto& part : p.partitions)
      h *= part.centres.size();
    if (p.lambda.size() != n || p.k0.size() != n)
      fail("lambda", "lambda and k0 need p entries");
    if (p.theta_f0.rows() != static_cast<Eigen::Index>(h) || p.theta_f0.cols() != n)
      fail("theta_f0", "must be h x p");
    if (p.theta_g0.rows() != static_cast<Eigen::Index>(h) || p.theta_g0.cols() != n * n)
      fail("theta_g0", "must be h x p^2");
    if (p.epsbar_f.size() != n || p.epsbar_g.rows() != n || p.epsbar_g.cols() != n)
      fail("epsbar", "sizes must be p and p x p");
    if (!(p.eps0 > 0.0))
      fail("eps0", "must be > 0 (it regularises the inverse)");
    if (!(p.sample_time > 0.0))
      fail("sample_time", "must be > 0");
    if (!(p.input_bound > 0.0))
      fail("input_bound", "must be > 0");
    if (!(p.eta_f >= 0.0 && p.eta_g >= 0.0 && p.eta_0 >= 0.0 && p.delta0 >= 0.0) ||
        !std::isfinite(p.eta_f + p.eta_g + p.eta_0 + p.delta0))
      fail("eta", "rates and delta0 must be finite and >= 0");
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!(p.lambda[i] > 0.0) || !std::isfinite(p.lambda[i]))
        fail("lambda", "entries must be finite and > 0 (s_i = e_i' + lambda_i e_i must be stable)");
      if (!(p.k0[i] > 0.0) || !std::isfinite(p.k0[i]))
        fail("k0", "entries must be finite and > 0");
    }
    if (!(p.epsbar_f.minCoeff() >= 0.0 && p.epsbar_g.minCoeff() >= 0.0) ||
        !p.epsbar_f.allFinite() || !p.epsbar_g.allFinite())
      fail("epsbar", "bounds must be finite and >= 0");
    if (!(p.guard > 0.0) || !std::isfinite(p.guard))
      fail("guard", "must be finite and > 0 (it keeps u_r finite at s = 0)");
    if (!std::isfinite(p.sample_time) || !std::isfinite(p.eps0))
      fail("sample_time", "sample_time and eps0 must be finite");
    if (!p.theta_f0.allFinite() || !p.theta_g0.allFinite())
      fail("theta_f0", "initial weights must be finite");
    return true;
  }

 private:
  void hold(Scalar* u, std::uint32_t fault) noexcept {
    faults_ |= fault;
    for (Eigen::Index j = 0; j < params_.outputs; ++j)
      u[j] = previous_[j];
  }

  MimoRegularisedFuzzyParams params_;
  GridBasis<Scalar> basis_;
  RegularisedRightInverse<Scalar> inverse_;
  Matrix theta_f_, theta_g_;
  Vector xi_, s_, nu_, u0_, uc_, ur_, f_hat_;
  Matrix g_hat_;
  Scalar delta_ = Scalar(0);
  Scalar previous_[8] = {};
  std::uint32_t faults_ = kFaultNone;
};

}  // namespace afc::runtime
