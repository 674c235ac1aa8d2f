// Seed 001: observer-based adaptive interval type-2 fuzzy-neural control with an adaptive
// compensator (Mohammadzadeh & Hashemzadeh 2015, eqs. (6), (10), (31), (34), (36), (43)-(45)),
// for p decentralised subsystems of order n (Ex. 1: p = 1, n = 4; Ex. 2, 3: p = 2, n = 2).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/runtime/conditioning/bounds.hpp"
#include "afc/runtime/conditioning/gain_guards.hpp"
#include "afc/runtime/faults.hpp"
#include "afc/runtime/observers/error_observer.hpp"
#include "afc/runtime/robust/adaptive_compensator.hpp"
#include "afc/runtime/type2/simplified_interval_fnn.hpp"

namespace afc::runtime {

/// Where the compensator's and the laws' scalar s = e_tilde^T P_o B comes from (specs A3).
enum class ObservationErrorSignal {
  /// e_tilde = (x - y_r) - e_hat from the full state the caller passes (the paper's figures need
  /// it; x_2..x_n are not measurable on a real plant).
  kOracle,
  /// Output feedback: only the measurable part, s = (P_o B)_1 e_tilde_1 (specs A3 (a)).
  kOutputOnly,
};

/// One subsystem's estimators. An ST2FNN reads the signals listed in `*_inputs`, indices into
/// z = [x_hat of every subsystem (p n values), u_{k-1} of every subsystem (p values)]; the sets'
/// arities must add up to the list's length. Empty g_sets: g is known and equal to known_g.
struct ObserverIt2FnnChannel {
  std::vector<PairPartition> f_sets, g_sets;
  std::vector<int> f_inputs, g_inputs;
  Eigen::VectorXd theta_f0, theta_g0;  ///< [w_r (M), w_l (M), q_r, q_l]
  double known_g = 1.0;
};

struct ObserverIt2FnnParams {
  int subsystems = 1;  ///< p
  int order = 2;       ///< n
  double sample_time = 1e-3;
  Eigen::VectorXd kc, ko;  ///< n each, companion conventions of ErrorObserver
  Eigen::MatrixXd pc, po;  ///< n x n: A_c^T P_c + P_c A_c = -Q_c, A_o^T P_o + P_o A_o = -Q_o
  std::vector<ObserverIt2FnnChannel> channels;
  double gamma_f = 10.0, gamma_g = 10.0;
  double gamma_ef = 0.1, gamma_eg = 0.1, gamma_d = 0.1;
  double eps = 1e-3;
  double bound_cap = 10.0;                         ///< Max of the bound estimates (Remark 2)
  double weight_f_limit = 100.0;                   ///< box [-W, W] on the f weights
  double weight_g_min = 0.1, weight_g_max = 10.0;  ///< box on the g weights (g_hat > 0)
  CompensatorForm compensator = CompensatorForm::kExact;
  double smoothing = 0.0;  ///< 0: sgn(s); > 0: tanh(s / smoothing) (eq. (52): 1)
  ObservationErrorSignal error_signal = ObservationErrorSignal::kOracle;
  double output_limit = std::numeric_limits<double>::infinity();
};

/// Per sample and subsystem i (e = x - y_r, e_1 = y - y_r measured):
///   x_hat = e_hat + y_r,  e_tilde_1 = e_1 - e_hat_1,  s = e_tilde^T P_o B,
///   X = e_hat^T P_c K_o e_tilde_1,  u_s = compensator(s, X, u_{k-1})          (36)/(52)
///   u = [g_hat + eps sgn(g_hat)]^{-1} [-f_hat + y_r^(n) - K_c^T e_hat + u_s]   (6)
/// (known g: u = g^{-1}[...], no eps terms), then one Euler step of
///   theta_f' = gamma_f s zeta_f,  theta_g' = gamma_g s zeta_g u                  (31)
///   E_f' = gamma_Ef |s|, E_g' = gamma_Eg |s| |u|, d' = gamma_d |s|  (capped)      (34), (45)
/// with box clipping (q in [0, 1], f weights in [-W, W], g weights in [g_min, g_max] so that
/// g_hat >= g_min > 0), and of the observer (10). step() is noexcept and does not allocate.
template <typename Scalar>
class ObserverIt2FnnController {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  explicit ObserverIt2FnnController(const ObserverIt2FnnParams& p) : params_(p) {
    validate(p);
    const int n = p.order;
    z_.resize(p.subsystems * (n + 1));
    previous_.assign(static_cast<std::size_t>(p.subsystems), Scalar(0));
    for (const auto& c : p.channels) {
      Channel ch{SimplifiedIntervalFnn<Scalar>(c.f_sets),
                 c.g_sets.empty() ? SimplifiedIntervalFnn<Scalar>(c.f_sets)
                                  : SimplifiedIntervalFnn<Scalar>(c.g_sets),
                 ErrorObserver<Scalar>(p.kc, p.ko, p.sample_time)};
      ch.f_in.resize(static_cast<Eigen::Index>(c.f_inputs.size()));
      ch.g_in.resize(static_cast<Eigen::Index>(c.g_inputs.size()));
      ch.grad_f.resize(c.theta_f0.size());
      ch.grad_g.resize(c.g_sets.empty() ? 0 : c.theta_g0.size());
      channels_.push_back(std::move(ch));
    }
    po_b_ = p.po.col(n - 1).template cast<Scalar>();
    pc_ko_ = (p.pc * p.ko).template cast<Scalar>();
    reset();
  }

  void reset() noexcept {
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      Channel& ch = channels_[i];
      ch.theta_f = params_.channels[i].theta_f0.template cast<Scalar>();
      ch.theta_g = params_.channels[i].theta_g0.template cast<Scalar>();
      ch.bounds = CompensatorBounds<Scalar>{};
      ch.observer.reset(Vector::Zero(params_.order));
      previous_[i] = Scalar(0);
    }
    faults_ = kFaultNone;
  }

  std::uint32_t faults() const { return faults_; }
  Eigen::Index parameter_block_count() const {
    return 2 * static_cast<Eigen::Index>(channels_.size());
  }
  /// Block 2 i: theta_f of subsystem i; 2 i + 1: theta_g (0 when g is known).
  Scalar consequent_norm(Eigen::Index k) const {
    const Channel& ch = channels_[static_cast<std::size_t>(k / 2)];
    return k % 2 == 0 ? ch.theta_f.norm() : ch.theta_g.norm();
  }
  const Vector& error_estimate(int subsystem) const {
    return channels_[static_cast<std::size_t>(subsystem)].observer.estimate();
  }
  /// x_hat = e_hat + y_r of the last step() (p n entries, subsystem-major): the estimate the
  /// fuzzy systems read. Meaningful after a step() that did not hold for a non-finite input.
  auto state_estimate() const { return z_.head(params_.subsystems * params_.order); }
  const CompensatorBounds<Scalar>& bound_estimates(int subsystem) const {
    return channels_[static_cast<std::size_t>(subsystem)].bounds;
  }

  /// x = [x_11..x_1n, x_21.., ...] (only x_i1 is read in kOutputOnly mode), r = per subsystem
  /// [y_r, y_r', ..., y_r^(n)]; writes u (p values).
  void step(const Scalar* x, const Scalar* r, Scalar* u) noexcept {
    using std::isfinite;
    const int n = params_.order, p = params_.subsystems;
    const bool oracle = params_.error_signal == ObservationErrorSignal::kOracle;
    faults_ = kFaultNone;
    for (int i = 0; i < p; ++i) {
      for (int k = 0; k < n; ++k) {
        if ((oracle || k == 0) && !valid_input(x[i * n + k]))
          return hold(u, kFaultNonFiniteInput);
      }
      for (int k = 0; k <= n; ++k) {
        if (!valid_input(r[i * (n + 1) + k]))
          return hold(u, kFaultNonFiniteInput);
      }
    }
    // State estimates of every subsystem first: each estimator may read all of them.
    for (int i = 0; i < p; ++i) {
      const Vector& e_hat = channels_[static_cast<std::size_t>(i)].observer.estimate();
      for (int k = 0; k < n; ++k)
        z_[i * n + k] = e_hat[k] + r[i * (n + 1) + k];
      z_[p * n + i] = previous_[static_cast<std::size_t>(i)];
    }
    for (int i = 0; i < p; ++i) {
      Channel& ch = channels_[static_cast<std::size_t>(i)];
      const ObserverIt2FnnChannel& cfg = params_.channels[static_cast<std::size_t>(i)];
      const Scalar* ri = r + i * (n + 1);
      const Vector& e_hat = ch.observer.estimate();
      const Scalar e1 = x[i * n] - ri[0];
      const Scalar e1_tilde = e1 - e_hat[0];
      Scalar s(0);
      if (oracle) {
        for (int k = 0; k < n; ++k)
          s += (x[i * n + k] - ri[k] - e_hat[k]) * po_b_[k];
      } else {
        s = po_b_[0] * e1_tilde;
      }
      const Scalar x_term = pc_ko_.dot(e_hat) * e1_tilde;
      for (Eigen::Index k = 0; k < ch.f_in.size(); ++k)
        ch.f_in[k] = z_[cfg.f_inputs[static_cast<std::size_t>(k)]];
      const Scalar f_hat = ch.f_net.evaluate(ch.f_in.data(), ch.theta_f.data(), ch.grad_f.data());
      const bool known_g = cfg.g_sets.empty();
      Scalar divisor(cfg.known_g), g_sign(0);
      if (!known_g) {
        for (Eigen::Index k = 0; k < ch.g_in.size(); ++k)
          ch.g_in[k] = z_[cfg.g_inputs[static_cast<std::size_t>(k)]];
        const Scalar g_hat = ch.g_net.evaluate(ch.g_in.data(), ch.theta_g.data(), ch.grad_g.data());
        divisor = epsilon_sign_guard(g_hat, params_.eps);
        g_sign = g_hat >= Scalar(0) ? Scalar(1) : Scalar(-1);
      }
      const Scalar u_prev = previous_[static_cast<std::size_t>(i)];
      // The loop u <-> u_s is broken with u_{k-1} (specs 4.4), so the E_g |u_{k-1}| term makes
      // |u_k| grow like (E_g / |g_hat + eps sgn|) |u_{k-1}|: geometric growth, then overflow,
      // once the estimate E_g passes the divisor. afc limits the E_g the compensator uses to half
      // the divisor, which keeps that recursion a contraction (factor <= 1/2); E_g itself still
      // follows (34).
      CompensatorBounds<Scalar> bounds = ch.bounds;
      if (!known_g) {
        using std::abs;
        const Scalar limit = Scalar(0.5) * abs(divisor);
        if (bounds.e_g > limit)
          bounds.e_g = limit;
      }
      const Scalar u_s =
          adaptive_compensator(s, x_term, u_prev, bounds, params_.eps, double_of(g_sign),
                               params_.compensator, params_.smoothing);
      Scalar kc_e(0);
      for (int k = 0; k < n; ++k)
        kc_e += Scalar(params_.kc[k]) * e_hat[k];
      Scalar value = (-f_hat + ri[n] - kc_e + u_s) / divisor;
      if (!isfinite(value))
        return hold(u, kFaultNonFiniteOutput);
      if (clip_output(value, params_.output_limit))
        faults_ |= kFaultOutputSaturated;
      u[i] = value;
      ch.s = s;
      ch.e1 = e1;
    }
    // Adaptation and observers, after every output is known (one Euler step each). A non-finite
    // regressor (an overflow far outside the sets) discards the whole update, so the adaptive
    // state stays finite; the output of this step is kept.
    const double dt = params_.sample_time;
    {
      using std::isfinite;
      for (int i = 0; i < p; ++i) {
        const Channel& ch = channels_[static_cast<std::size_t>(i)];
        if (!isfinite(ch.grad_f.sum()) || (ch.grad_g.size() > 0 && !isfinite(ch.grad_g.sum())) ||
            !isfinite(ch.s)) {
          faults_ |= kFaultNonFiniteOutput;
          for (int j = 0; j < p; ++j)
            previous_[static_cast<std::size_t>(j)] = u[j];
          return;
        }
      }
    }
    for (int i = 0; i < p; ++i) {
      Channel& ch = channels_[static_cast<std::size_t>(i)];
      const Eigen::Index m = ch.theta_f.size() - 2;
      ch.theta_f += (Scalar(dt * params_.gamma_f) * ch.s) * ch.grad_f;
      clip_box(ch.theta_f, m, -params_.weight_f_limit, params_.weight_f_limit);
      if (ch.grad_g.size() > 0) {
        ch.theta_g += (Scalar(dt * params_.gamma_g) * ch.s * u[i]) * ch.grad_g;
        clip_box(ch.theta_g, ch.theta_g.size() - 2, params_.weight_g_min, params_.weight_g_max);
      }
      ch.bounds.update(ch.s, u[i], params_.gamma_ef, ch.grad_g.size() > 0 ? params_.gamma_eg : 0.0,
                       params_.gamma_d, params_.bound_cap, dt);
      ch.observer.update(ch.e1);
      previous_[static_cast<std::size_t>(i)] = u[i];
    }
  }

  static void validate(const ObserverIt2FnnParams& p) {
    auto fail = [](const std::string& field, const std::string& why) {
      throw std::invalid_argument(field + ": " + why);
    };
    if (p.subsystems < 1 || p.subsystems > 8)
      fail("subsystems", "must lie in [1, 8]");
    if (p.order < 1 || p.order > 8)
      fail("order", "must lie in [1, 8]");
    const int n = p.order;
    if (p.kc.size() != n || p.ko.size() != n)
      fail("kc", "kc and ko need n entries");
    if (p.pc.rows() != n || p.pc.cols() != n || p.po.rows() != n || p.po.cols() != n)
      fail("pc", "pc and po must be n x n");
    if (static_cast<int>(p.channels.size()) != p.subsystems)
      fail("channels", "needs one entry per subsystem");
    const int signals = p.subsystems * (n + 1);
    for (std::size_t i = 0; i < p.channels.size(); ++i) {
      const auto& c = p.channels[i];
      const std::string at = "channels[" + std::to_string(i) + "].";
      check_network(c.f_sets, c.f_inputs, c.theta_f0, signals, at + "f", fail);
      if (!c.g_sets.empty()) {
        check_network(c.g_sets, c.g_inputs, c.theta_g0, signals, at + "g", fail);
      } else if (!(c.known_g != 0.0) || !std::isfinite(c.known_g)) {
        fail(at + "known_g", "must be finite and non-zero when g is not estimated");
      }
    }
    if (!(p.sample_time > 0.0))
      fail("sample_time", "must be > 0");
    if (!(p.eps > 0.0))
      fail("eps", "must be > 0");
    if (!(p.gamma_f >= 0 && p.gamma_g >= 0 && p.gamma_ef >= 0 && p.gamma_eg >= 0 && p.gamma_d >= 0))
      fail("gamma", "learning rates must be >= 0");
    if (!(p.weight_f_limit > 0.0))
      fail("weight_f_limit", "must be > 0");
    if (!(p.weight_g_min > 0.0 && p.weight_g_max >= p.weight_g_min))
      fail("weight_g_min", "needs 0 < weight_g_min <= weight_g_max (keeps g_hat > 0)");
    if (!(p.bound_cap >= 0.0) || !std::isfinite(p.bound_cap))
      fail("bound_cap", "must be finite and >= 0");
    if (!(p.smoothing >= 0.0) || !std::isfinite(p.smoothing))
      fail("smoothing", "must be finite and >= 0");
    if (!(p.output_limit > 0.0))
      fail("output_limit", "must be > 0");
    if (!p.kc.allFinite() || !p.ko.allFinite() || !p.pc.allFinite() || !p.po.allFinite())
      fail("kc", "gains and Lyapunov matrices must be finite");
    for (std::size_t i = 0; i < p.channels.size(); ++i) {
      const auto& c = p.channels[i];
      if (c.g_sets.empty())
        continue;
      const Eigen::Index m = c.theta_g0.size() - 2;
      if (c.theta_g0.head(m).minCoeff() < p.weight_g_min ||
          c.theta_g0.head(m).maxCoeff() > p.weight_g_max)
        fail("channels[" + std::to_string(i) + "].theta_g0",
             "g weights must start inside [weight_g_min, weight_g_max] (so g_hat > 0)");
    }
  }

 private:
  struct Channel {
    SimplifiedIntervalFnn<Scalar> f_net, g_net;
    ErrorObserver<Scalar> observer;
    Vector theta_f{}, theta_g{}, grad_f{}, grad_g{}, f_in{}, g_in{};
    CompensatorBounds<Scalar> bounds{};
    Scalar s = Scalar(0), e1 = Scalar(0);
  };

  template <typename Fail>
  static void check_network(const std::vector<PairPartition>& sets, const std::vector<int>& inputs,
                            const Eigen::VectorXd& theta0, int signals, const std::string& at,
                            Fail fail) {
    if (sets.empty())
      fail(at + "_sets", "needs at least one membership set");
    std::size_t arity = 0, rules = 1;
    for (const auto& s : sets) {
      arity += s.arity();
      rules *= s.size();
    }
    if (inputs.size() != arity)
      fail(at + "_inputs", "must list one signal per set input (" + std::to_string(arity) + ")");
    for (int k : inputs) {
      if (k < 0 || k >= signals)
        fail(at + "_inputs", "index out of [0, p (n + 1))");
    }
    if (theta0.size() != static_cast<Eigen::Index>(2 * rules + 2))
      fail(at.substr(0, at.size() - 1) + "theta_" + at.substr(at.size() - 1) + "0",
           "needs 2 M + 2 entries");
    if (!theta0.allFinite())
      fail(at.substr(0, at.size() - 1) + "theta_" + at.substr(at.size() - 1) + "0",
           "must be finite");
    const Eigen::Index m = theta0.size() - 2;
    if (!(theta0[m] >= 0.0 && theta0[m] <= 1.0 && theta0[m + 1] >= 0.0 && theta0[m + 1] <= 1.0))
      fail(at.substr(0, at.size() - 1) + "theta_" + at.substr(at.size() - 1) + "0",
           "q_r and q_l (the last two entries) must lie in [0, 1]");
  }

  static double double_of(const Scalar& v) {
    if constexpr (std::is_arithmetic_v<Scalar>) {
      return static_cast<double>(v);
    } else {
      return v > Scalar(0) ? 1.0 : (v < Scalar(0) ? -1.0 : 0.0);
    }
  }

  /// Weights (first `weights` entries) into [lower, upper], the two q's into [0, 1].
  static void clip_box(Vector& theta, Eigen::Index weights, double lower, double upper) noexcept {
    for (Eigen::Index k = 0; k < theta.size(); ++k) {
      const Scalar lo(k < weights ? lower : 0.0), hi(k < weights ? upper : 1.0);
      if (theta[k] < lo)
        theta[k] = lo;
      if (theta[k] > hi)
        theta[k] = hi;
    }
  }

  void hold(Scalar* u, std::uint32_t fault) noexcept {
    faults_ |= fault;
    for (int i = 0; i < params_.subsystems; ++i)
      u[i] = previous_[static_cast<std::size_t>(i)];
  }

  ObserverIt2FnnParams params_;
  std::vector<Channel> channels_;
  Vector z_, po_b_, pc_ko_;
  std::vector<Scalar> previous_;
  std::uint32_t faults_ = kFaultNone;
};

}  // namespace afc::runtime
