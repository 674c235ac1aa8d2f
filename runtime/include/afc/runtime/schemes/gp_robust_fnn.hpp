// Seed 000: robust adaptive fuzzy-neural controller with the generalized projection update law
// and a variable-structure term (Wang, Leu, Hsu 2001, Section III, Theorem 1).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "afc/runtime/adaptation/generalized_projection.hpp"
#include "afc/runtime/conditioning/bounds.hpp"
#include "afc/runtime/faults.hpp"
#include "afc/runtime/robust/variable_structure.hpp"
#include "afc/runtime/rules/grid_basis.hpp"

namespace afc::runtime {

/// Where the Taylor linearisation of seed 000 eq. (3) is taken, i.e. what x_0 and u_0 are. The
/// paper's "[x_0, u_0] = [x(t), u(t)]" is literally an algebraic loop (specs A.11 item 1).
enum class NominalPoint {
  /// R-B, the default: x_0 = x(t_k), u_0 = 0, so x_delta = 0, u_delta = u and F_hat, b_hat
  /// estimate f(x), g(x) of an affine plant.
  kAffine,
  /// R-A, "literal": x_0 = x(t_{k-1}), u_0 = u(t_{k-1}) (an incremental law).
  kPreviousSample,
  /// R-C: x_0 = x(t_k), u_0 = u(t_{k-1}).
  kPreviousInput,
  /// A fixed operating point given in the parameters.
  kFixed,
};

/// Everything the seed-000 controller needs; GpRobustFnnParams (Tunable = double) is what the
/// frozen file stores. n = order, h = rule count = prod of the partitions' set counts.
///
/// `Tunable` is the scalar of the continuous quantities a tuner moves or derives (gamma, zeta,
/// y_f, phi, b_min, kappa, P, Q): double everywhere, except for forward-mode derivatives of a
/// simulated cost with respect to them, where it is the controller's scalar (e.g. ceres::Jet;
/// see cast()). The structure (sizes, memberships, radii, initial consequents, switches) is
/// always double.
template <typename Tunable>
struct GpRobustFnnParamsT {
  using TunableVector = Eigen::Matrix<Tunable, Eigen::Dynamic, 1>;
  using TunableMatrix = Eigen::Matrix<Tunable, Eigen::Dynamic, Eigen::Dynamic>;

  int order = 2;                           ///< n, the plant order
  double sample_time = 1e-4;               ///< T_s of step() [s]
  std::vector<InputPartition> partitions;  ///< n + 1 inputs: x_{0,1..n}, u_0
  GaussianForm membership_form = GaussianForm::kUnitExponent;
  TunableVector kappa;                  ///< n error-dynamics gains (companion last row -kappa)
  TunableMatrix lyapunov_p;             ///< n x n, Lambda^T P + P Lambda = -Q (eq. (40))
  TunableMatrix lyapunov_q;             ///< n x n, the Q that P was solved for
  Eigen::MatrixXd initial_consequents;  ///< h x (n + 2): [theta_0, theta_1..theta_n, theta_{n+1}]
  AdaptationLaw law = AdaptationLaw::kGeneralizedProjection;
  Tunable learning_rate = Tunable(10.0);   ///< gamma
  Tunable zeta = Tunable(2.0);             ///< in [1, 2]
  Eigen::VectorXd radii;                   ///< n + 2 radii m_theta_k
  bool clip_to_outer_radius = true;        ///< rescale to ||theta_k|| <= zeta m_k after a step
  Tunable switching_gain = Tunable(20.0);  ///< y_f
  Tunable boundary_layer = Tunable(0.0);   ///< 0: y_f sgn(e_delta); > 0: y_f sat(e_delta / phi)
  Tunable b_hat_floor = Tunable(0.05);     ///< b_min > 0 used in the division (Assumption 2)
  bool b_hat_projection = false;           ///< also project theta_{n+1} onto w^T theta >= b_min
  NominalPoint nominal_point = NominalPoint::kAffine;
  Eigen::VectorXd fixed_x0;  ///< n, used by NominalPoint::kFixed
  double fixed_u0 = 0.0;     ///< used by NominalPoint::kFixed
  double output_limit = std::numeric_limits<double>::infinity();  ///< |u| <= limit (hard clip)

  std::size_t rule_count() const {
    std::size_t h = 1;
    for (const auto& p : partitions)
      h *= p.centres.size();
    return h;
  }

  /// The same parameters with the tunables converted to T (T(value) each): from double to a Jet
  /// this gives zero derivatives, which the caller then seeds.
  template <typename T>
  GpRobustFnnParamsT<T> cast() const {
    GpRobustFnnParamsT<T> out;
    out.order = order;
    out.sample_time = sample_time;
    out.partitions = partitions;
    out.membership_form = membership_form;
    out.kappa = kappa.template cast<T>();
    out.lyapunov_p = lyapunov_p.template cast<T>();
    out.lyapunov_q = lyapunov_q.template cast<T>();
    out.initial_consequents = initial_consequents;
    out.law = law;
    out.learning_rate = T(learning_rate);
    out.zeta = T(zeta);
    out.radii = radii;
    out.clip_to_outer_radius = clip_to_outer_radius;
    out.switching_gain = T(switching_gain);
    out.boundary_layer = T(boundary_layer);
    out.b_hat_floor = T(b_hat_floor);
    out.b_hat_projection = b_hat_projection;
    out.nominal_point = nominal_point;
    out.fixed_x0 = fixed_x0;
    out.fixed_u0 = fixed_u0;
    out.output_limit = output_limit;
    return out;
  }
};

using GpRobustFnnParams = GpRobustFnnParamsT<double>;

/// Seed 000's controller (eqs. (36)-(38) with the update laws (41)-(49)), discretised for a
/// sampled implementation: at each sample the control law is evaluated with the current
/// consequents, then each block theta_k takes one forward-Euler step of its update law.
///
///   e = r - x,  s = e (C = I),  e_delta = s^T P b_e = (P e)_n
///   u = (-w^T theta_0 - w^T [theta_1..theta_n] x_delta + u_s + r^{(n)} + kappa^T s) / b_hat + u_0
///   theta_k' = -gamma w phi_k b_e^T P e - gamma sigma_k theta_k,
///   phi_0 = 1, phi_k = x_delta_k, phi_{n+1} = u_delta
/// with b_hat = max(w^T theta_{n+1}, b_min) (Assumption 2 enforced, specs A.11 item 9).
///
/// Construction validates the parameters and sizes every buffer; step() is noexcept and does not
/// allocate. Non-finite inputs are handled as documented in faults.hpp.
///
/// For a floating-point Scalar the tunables are held in double (so float and double runs are what
/// they always were); for any other Scalar (ceres::Jet) they are held in Scalar, so a controller
/// built from GpRobustFnnParamsT<Scalar> carries derivatives with respect to them.
template <typename Scalar>
class GpRobustFnnController {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Tunable = std::conditional_t<std::is_floating_point_v<Scalar>, double, Scalar>;
  using Params = GpRobustFnnParamsT<Tunable>;

  /// Throws std::invalid_argument naming the offending parameter.
  explicit GpRobustFnnController(const GpRobustFnnParams& params)
      : GpRobustFnnController(params.template cast<Tunable>(), params) {}

  /// Tunables in the controller's scalar (only for a non-floating-point Scalar). Throws
  /// std::invalid_argument naming the offending parameter.
  template <typename S = Scalar, typename = std::enable_if_t<!std::is_floating_point_v<S>>>
  explicit GpRobustFnnController(const GpRobustFnnParamsT<S>& params)
      : GpRobustFnnController(params, params) {}

  /// Restores the initial consequents and clears the sample history.
  void reset() noexcept {
    theta_ = initial_theta_;
    x_previous_.setZero();
    sigma_.setZero();
    u_previous_ = Scalar(0);
    has_previous_ = false;
    faults_ = kFaultNone;
    e_delta_ = Scalar(0);
  }

  /// One control period. `x` holds the n measured states [x, x', ..., x^{(n-1)}]; `reference`
  /// holds n + 1 values [r, r', ..., r^{(n)}]. Returns the control input u for the coming period.
  Scalar step(const Scalar* x, const Scalar* reference) noexcept {
    const Eigen::Index n = params_.order;
    faults_ = kFaultNone;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!valid_input(x[i]) || !valid_input(reference[i]))
        return hold(kFaultNonFiniteInput);
    }
    if (!valid_input(reference[n]))
      return hold(kFaultNonFiniteInput);

    // Nominal point (x_0, u_0) and the deviations from it.
    Scalar u_nominal(0);
    for (Eigen::Index i = 0; i < n; ++i) {
      switch (params_.nominal_point) {
        case NominalPoint::kAffine:
        case NominalPoint::kPreviousInput:
          x_nominal_[i] = x[i];
          break;
        case NominalPoint::kPreviousSample:
          x_nominal_[i] = has_previous_ ? x_previous_[i] : x[i];
          break;
        case NominalPoint::kFixed:
          x_nominal_[i] = Scalar(params_.fixed_x0[i]);
          break;
      }
      x_delta_[i] = x[i] - x_nominal_[i];
      error_[i] = reference[i] - x[i];
    }
    if (params_.nominal_point == NominalPoint::kPreviousSample ||
        params_.nominal_point == NominalPoint::kPreviousInput) {
      u_nominal = u_previous_;
    } else if (params_.nominal_point == NominalPoint::kFixed) {
      u_nominal = Scalar(params_.fixed_u0);
    }

    // Fuzzy-neural linear approximator (eqs. (5)-(7)): p = Theta^T w.
    for (Eigen::Index i = 0; i < n; ++i)
      premise_[i] = x_nominal_[i];
    premise_[n] = u_nominal;
    basis_.evaluate(premise_.data(), weights_.data());
    outputs_.noalias() = theta_.transpose() * weights_;

    // Control law (36) with the variable-structure term (37)-(38).
    const Scalar e_delta = p_last_row_.dot(error_);
    const Scalar u_s =
        variable_structure_term(e_delta, params_.switching_gain, params_.boundary_layer);
    Scalar numerator = -outputs_[0] + u_s + reference[n] + kappa_.dot(error_);
    for (Eigen::Index k = 0; k < n; ++k)
      numerator -= outputs_[k + 1] * x_delta_[k];
    Scalar b_hat = outputs_[n + 1];
    const Scalar floor(params_.b_hat_floor);
    if (!(b_hat >= floor)) {
      b_hat = floor;
      faults_ |= kFaultGainFloorActive;
    }
    Scalar u = numerator / b_hat + u_nominal;
    if (!is_finite(u))
      return hold(kFaultNonFiniteOutput);
    if (clip_output(u, params_.output_limit))
      faults_ |= kFaultOutputSaturated;

    // Update laws (41)-(49), one forward-Euler step, staged so a non-finite update is discarded.
    const Scalar gamma(params_.learning_rate);
    const Scalar dt(params_.sample_time);
    const Scalar u_delta = u - u_nominal;
    bool finite = true;
    for (Eigen::Index k = 0; k < n + 2; ++k) {
      const Scalar phi = k == 0 ? Scalar(1) : (k <= n ? x_delta_[k - 1] : u_delta);
      auto update = theta_next_.col(k);
      update.noalias() = (-gamma * phi * e_delta) * weights_;
      sigma_[k] = Scalar(0);
      if (params_.law == AdaptationLaw::kGeneralizedProjection) {
        const ProjectionBandT<Tunable> band{Tunable(params_.radii[k]), params_.zeta};
        sigma_[k] = apply_generalized_projection(theta_.col(k), update, band, gamma);
      }
      update = theta_.col(k) + dt * update;
      if (params_.law == AdaptationLaw::kGeneralizedProjection && params_.clip_to_outer_radius) {
        clip_to_ball(update, Scalar(params_.zeta * params_.radii[k]));
      }
      if (!is_finite(update.sum()))
        finite = false;
    }
    if (params_.b_hat_projection)
      project_gain_block(theta_next_.col(n + 1));
    if (!finite)
      return hold(kFaultNonFiniteOutput);
    theta_.swap(theta_next_);

    for (Eigen::Index i = 0; i < n; ++i)
      x_previous_[i] = x[i];
    u_previous_ = u;
    has_previous_ = true;
    e_delta_ = e_delta;
    return u;
  }

  /// The same step in the array form every controller offers: u[0] = step(x, reference).
  void step(const Scalar* x, const Scalar* reference, Scalar* u) noexcept {
    u[0] = step(x, reference);
  }

  const Params& params() const { return params_; }
  std::uint32_t faults() const { return faults_; }
  const Matrix& consequents() const { return theta_; }
  /// Parameter blocks theta_0..theta_{n+1}.
  Eigen::Index parameter_block_count() const { return params_.order + 2; }
  /// ||theta_k|| for k = 0..n+1.
  Scalar consequent_norm(Eigen::Index k) const { return theta_.col(k).norm(); }
  /// sigma_k of the last step (>= 0).
  const Vector& sigma() const { return sigma_; }
  /// e_delta = s^T P b_e of the last valid step.
  Scalar switching_variable() const { return e_delta_; }
  std::size_t rule_count() const { return basis_.rule_count(); }

  /// Checks the invariants the control law relies on; throws std::invalid_argument. Tunables in
  /// a Jet are checked on their values (and must have finite derivatives).
  template <typename T>
  static void validate(const GpRobustFnnParamsT<T>& p) {
    auto fail = [](const std::string& field, const std::string& why) {
      throw std::invalid_argument(field + ": " + why);
    };
    if (p.order < 1)
      fail("order", "must be >= 1");
    const Eigen::Index n = p.order;
    if (!(p.sample_time > 0.0) || !std::isfinite(p.sample_time))
      fail("sample_time", "must be > 0");
    if (static_cast<Eigen::Index>(p.partitions.size()) != n + 1) {
      fail("memberships", "needs n + 1 = " + std::to_string(n + 1) + " inputs (x_0 and u_0)");
    }
    if (p.kappa.size() != n)
      fail("kappa", "needs n = " + std::to_string(n) + " entries");
    if (p.lyapunov_p.rows() != n || p.lyapunov_p.cols() != n)
      fail("P", "must be n x n");
    if (p.lyapunov_q.rows() != n || p.lyapunov_q.cols() != n)
      fail("Q", "must be n x n");
    if (p.initial_consequents.rows() != static_cast<Eigen::Index>(p.rule_count()) ||
        p.initial_consequents.cols() != n + 2) {
      fail("initial_consequents", "must be h x (n + 2) = " + std::to_string(p.rule_count()) +
                                      " x " + std::to_string(n + 2));
    }
    if (p.radii.size() != n + 2)
      fail("radii", "needs n + 2 entries");
    if (!all_finite(p.kappa) || !all_finite(p.lyapunov_p) || !all_finite(p.lyapunov_q) ||
        !p.initial_consequents.allFinite() || !p.radii.allFinite()) {
      fail("controller", "all matrices must be finite");
    }
    if (!(p.learning_rate > 0.0) || !is_finite(p.learning_rate)) {
      fail("learning_rate", "must be > 0");
    }
    if (!(p.zeta >= 1.0 && p.zeta <= 2.0))
      fail("zeta", "must lie in [1, 2]");
    for (Eigen::Index k = 0; k < n + 2; ++k) {
      if (!(p.radii[k] > 0.0))
        fail("radii", "must be > 0");
      if (p.law == AdaptationLaw::kGeneralizedProjection &&
          p.initial_consequents.col(k).norm() > p.zeta * p.radii[k] * (1.0 + 1e-12)) {
        fail("initial_consequents",
             "block " + std::to_string(k) + " starts outside the ball of radius zeta * m_theta");
      }
    }
    if (!(p.switching_gain >= 0.0) || !is_finite(p.switching_gain)) {
      fail("switching_gain", "must be >= 0");
    }
    if (!(p.boundary_layer >= 0.0) || !is_finite(p.boundary_layer)) {
      fail("boundary_layer", "must be >= 0");
    }
    if (!(p.b_hat_floor > 0.0) || !is_finite(p.b_hat_floor)) {
      fail("b_hat_floor", "must be > 0 (b_hat is divided by)");
    }
    if (!(p.output_limit > 0.0))
      fail("output_limit", "must be > 0");
    if (p.nominal_point == NominalPoint::kFixed &&
        (p.fixed_x0.size() != n || !p.fixed_x0.allFinite() || !std::isfinite(p.fixed_u0))) {
      fail("nominal_point", "a fixed point needs n finite x0 values and a finite u0");
    }
  }

 private:
  // Validates `checked` (the same parameters as `params`, possibly in double) and sizes buffers.
  template <typename Checked>
  GpRobustFnnController(const Params& params, const GpRobustFnnParamsT<Checked>& checked)
      : params_(params), basis_(params.partitions, params.membership_form) {
    validate(checked);
    const Eigen::Index n = params.order;
    const Eigen::Index h = static_cast<Eigen::Index>(basis_.rule_count());
    p_last_row_ = params.lyapunov_p.row(n - 1).transpose().template cast<Scalar>();
    kappa_ = params.kappa.template cast<Scalar>();
    initial_theta_ = params.initial_consequents.template cast<Scalar>();
    theta_.resize(h, n + 2);
    theta_next_.resize(h, n + 2);
    weights_.resize(h);
    premise_.resize(n + 1);
    outputs_.resize(n + 2);
    error_.resize(n);
    x_nominal_.resize(n);
    x_delta_.resize(n);
    x_previous_.resize(n);
    sigma_.resize(n + 2);
    reset();
  }

  template <typename T>
  static bool is_finite(const T& v) {
    using std::isfinite;
    return isfinite(v);
  }
  // Eigen's allFinite() for double; an element loop for a Jet (finite value and derivatives).
  template <typename Derived>
  static bool all_finite(const Eigen::MatrixBase<Derived>& m) {
    if constexpr (std::is_floating_point_v<typename Derived::Scalar>) {
      return m.allFinite();
    } else {
      for (Eigen::Index j = 0; j < m.cols(); ++j) {
        for (Eigen::Index i = 0; i < m.rows(); ++i) {
          if (!is_finite(m(i, j)))
            return false;
        }
      }
      return true;
    }
  }

  Scalar hold(std::uint32_t fault) noexcept {
    faults_ |= fault;
    return u_previous_;
  }

  // Projects theta_{n+1} onto the half-space w^T theta >= b_min for the current basis w, so that
  // b_hat stays away from zero at this operating point (optional; specs A.11 item 9).
  template <typename Block>
  void project_gain_block(Block theta_gain) noexcept {
    using std::sqrt;
    const Scalar floor(params_.b_hat_floor);
    const Scalar value = weights_.dot(theta_gain);
    if (value >= floor)
      return;
    const Scalar w2 = weights_.squaredNorm();
    theta_gain += ((floor - value) / w2) * weights_;
    if (!(params_.law == AdaptationLaw::kGeneralizedProjection && params_.clip_to_outer_radius))
      return;
    // The half-space step can leave the ball ||theta|| <= zeta m that the clip established. The
    // point now lies on the hyperplane w^T theta = b_min, whose part inside the ball is a ball of
    // radius rho around c = b_min w / ||w||^2; moving to its nearest point keeps both constraints.
    const Scalar outer(params_.zeta * params_.radii[params_.order + 1]);
    if (!(theta_gain.squaredNorm() > outer * outer))
      return;
    const Scalar c2 = floor * floor / w2;
    const Scalar rho2 = outer * outer - c2;
    if (!(rho2 > Scalar(0)))
      return;  // the floor lies outside the ball: keep the floor (b_hat's guard comes first)
    const Scalar shift = floor / w2;  // c = shift w
    const Scalar rest = sqrt((theta_gain - shift * weights_).squaredNorm());
    const Scalar rho = sqrt(rho2) * Scalar(1.0 - 1e-15);
    if (rest > rho)
      theta_gain = shift * weights_ + (rho / rest) * (theta_gain - shift * weights_);
  }

  Params params_;
  GridBasis<Scalar> basis_;
  Vector p_last_row_;
  Vector kappa_;
  Matrix initial_theta_;
  Matrix theta_;
  Matrix theta_next_;
  Vector weights_;
  Vector premise_;
  Vector outputs_;
  Vector error_;
  Vector x_nominal_;
  Vector x_delta_;
  Vector x_previous_;
  Vector sigma_;
  Scalar u_previous_ = Scalar(0);
  Scalar e_delta_ = Scalar(0);
  bool has_previous_ = false;
  std::uint32_t faults_ = kFaultNone;
};

}  // namespace afc::runtime
