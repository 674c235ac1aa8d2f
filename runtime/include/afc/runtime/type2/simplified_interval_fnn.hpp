// Seed 001's simplified interval type-2 fuzzy neural network (ST2FNN): two-input interval
// type-2 Gaussian memberships, a full grid of rules over the input pairs, and the q-weighted
// type reduction that needs no sorting (Mohammadzadeh & Hashemzadeh 2015, eqs. (12)-(17),
// (21)-(23)).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace afc::runtime {

/// The membership family of one input pair (x_p, x_q): N isotropic 2-D Gaussians with centres
/// (m_p^j, m_q^j) and an uncertain width in [narrow, wide]:
///   upper_j = exp(-[(x_p - m_p)^2 + (x_q - m_q)^2] / (2 wide_j^2)),
///   lower_j = the same with narrow_j  (narrow < wide, so lower <= upper).
/// An empty centre_q makes it a 1-D set over one input x_p (seed 001 Ex. 2 feeds the other
/// subsystem's input u this way; narrow = wide gives a type-1 set).
struct PairPartition {
  std::vector<double> centre_p, centre_q, narrow, wide;
  std::size_t size() const { return centre_p.size(); }
  bool single() const { return centre_q.empty(); }
  /// Inputs this set reads: 2 for a pair, 1 for a single input.
  std::size_t arity() const { return single() ? 1 : 2; }
};

/// y = (y_r + y_l) / 2 with (eq. (15), (17))
///   y_r = [q_r sum Zl_j wr_j + (1 - q_r) sum Zu_j wr_j] / [q_r sum Zl + (1 - q_r) sum Zu],
///   y_l = [q_l sum Zu_j wl_j + (1 - q_l) sum Zl_j wl_j] / [q_l sum Zu + (1 - q_l) sum Zl],
/// where Zu_j, Zl_j are the products of the upper / lower memberships of rule j over the pairs
/// (rule order: first pair slowest). Parameters theta = [w_r (M), w_l (M), q_r, q_l]; the gradient
/// dy/dtheta is the adaptation regressor zeta of eq. (20). Sized at construction; evaluate() does
/// not allocate.
template <typename Scalar>
class SimplifiedIntervalFnn {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  /// Throws std::invalid_argument for an empty pair, mismatched lengths or widths with
  /// 0 < narrow <= wide violated.
  explicit SimplifiedIntervalFnn(std::vector<PairPartition> pairs) : pairs_(std::move(pairs)) {
    if (pairs_.empty())
      throw std::invalid_argument("ST2FNN: needs at least one input pair");
    std::size_t rules = 1, sets = 0;
    for (const auto& p : pairs_) {
      const std::size_t n = p.size();
      if (n == 0 || (!p.single() && p.centre_q.size() != n) || p.narrow.size() != n ||
          p.wide.size() != n) {
        throw std::invalid_argument(
            "ST2FNN: each pair needs equal, non-empty centre and width lists");
      }
      for (std::size_t j = 0; j < n; ++j) {
        if (!(p.narrow[j] > 0.0) || !(p.wide[j] >= p.narrow[j])) {
          throw std::invalid_argument("ST2FNN: widths need 0 < narrow <= wide");
        }
      }
      rules *= n;
      sets += n;
      inputs_ += p.arity();
    }
    rules_ = rules;
    upper_sets_.resize(static_cast<Eigen::Index>(sets));
    lower_sets_.resize(static_cast<Eigen::Index>(sets));
    upper_.resize(static_cast<Eigen::Index>(rules));
    lower_.resize(static_cast<Eigen::Index>(rules));
  }

  std::size_t pair_count() const { return pairs_.size(); }
  /// Length of the input vector z (2 per pair, 1 per single-input set).
  std::size_t input_count() const { return inputs_; }
  std::size_t rule_count() const { return rules_; }
  /// 2M + 2
  std::size_t parameter_count() const { return 2 * rules_ + 2; }

  /// Upper and lower firing strengths of the last evaluate(), divided by firing_scale() (the
  /// product over the pairs of each pair's largest upper membership; see evaluate()).
  const Vector& upper_firing() const { return upper_; }
  const Vector& lower_firing() const { return lower_; }
  /// The true firing strengths are upper_firing() * firing_scale() (may underflow to 0 far out).
  Scalar firing_scale() const {
    using std::exp;
    return exp(log_scale_);
  }

  /// Evaluates y for inputs z = [x_p1, x_q1, x_p2, x_q2, ...] (one value for a single-input set)
  /// and parameters theta; writes
  /// dy/dtheta into `gradient` when it is not null (2M + 2 entries).
  Scalar evaluate(const Scalar* z, const Scalar* theta, Scalar* gradient) noexcept {
    using std::exp;
    std::size_t offset = 0, input = 0;
    log_scale_ = Scalar(0);
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      const PairPartition& p = pairs_[k];
      for (std::size_t j = 0; j < p.size(); ++j) {
        const Scalar dp = z[input] - Scalar(p.centre_p[j]);
        Scalar r2 = dp * dp;
        if (!p.single()) {
          const Scalar dq = z[input + 1] - Scalar(p.centre_q[j]);
          r2 += dq * dq;
        }
        upper_sets_[static_cast<Eigen::Index>(offset + j)] =
            -r2 / Scalar(2.0 * p.wide[j] * p.wide[j]);
        lower_sets_[static_cast<Eigen::Index>(offset + j)] =
            -r2 / Scalar(2.0 * p.narrow[j] * p.narrow[j]);
      }
      // Divide the set's upper and lower memberships by the same factor, its largest upper
      // membership (done in the log domain): the type reduction is a ratio of sums homogeneous in
      // the memberships, so its value is unchanged, but the largest rule product is 1 and no
      // input, however far outside the sets, makes every firing strength underflow.
      Scalar largest = upper_sets_[static_cast<Eigen::Index>(offset)];
      for (std::size_t j = 1; j < p.size(); ++j) {
        if (upper_sets_[static_cast<Eigen::Index>(offset + j)] > largest)
          largest = upper_sets_[static_cast<Eigen::Index>(offset + j)];
      }
      log_scale_ += largest;
      for (std::size_t j = 0; j < p.size(); ++j) {
        const auto at = static_cast<Eigen::Index>(offset + j);
        upper_sets_[at] = exp(upper_sets_[at] - largest);
        lower_sets_[at] = exp(lower_sets_[at] - largest);
      }
      offset += p.size();
      input += p.arity();
    }
    // Products over the grid, expanded pair by pair (as in GridBasis).
    upper_[0] = Scalar(1);
    lower_[0] = Scalar(1);
    std::size_t length = 1;
    offset = 0;
    for (const auto& p : pairs_) {
      const std::size_t n = p.size();
      for (std::size_t a = length; a-- > 0;) {
        const Scalar bu = upper_[static_cast<Eigen::Index>(a)],
                     bl = lower_[static_cast<Eigen::Index>(a)];
        for (std::size_t j = n; j-- > 0;) {
          upper_[static_cast<Eigen::Index>(a * n + j)] =
              bu * upper_sets_[static_cast<Eigen::Index>(offset + j)];
          lower_[static_cast<Eigen::Index>(a * n + j)] =
              bl * lower_sets_[static_cast<Eigen::Index>(offset + j)];
        }
      }
      length *= n;
      offset += n;
    }

    const std::size_t m = rules_;
    const Scalar* w_r = theta;
    const Scalar* w_l = theta + m;
    const Scalar q_r = theta[2 * m], q_l = theta[2 * m + 1];
    Scalar sum_u(0), sum_l(0), sum_u_wr(0), sum_l_wr(0), sum_u_wl(0), sum_l_wl(0);
    for (std::size_t j = 0; j < m; ++j) {
      const Scalar zu = upper_[static_cast<Eigen::Index>(j)],
                   zl = lower_[static_cast<Eigen::Index>(j)];
      sum_u += zu;
      sum_l += zl;
      sum_u_wr += zu * w_r[j];
      sum_l_wr += zl * w_r[j];
      sum_u_wl += zu * w_l[j];
      sum_l_wl += zl * w_l[j];
    }
    // Far outside the sets the lower memberships can all underflow although the upper ones do not
    // (lower = upper^(wide/narrow)^2). A weight q = 1 on the lower sums would then give 0/0; the
    // lower sums carry no information there, so that side falls back to its q = 0 limit (the
    // upper memberships alone) and its q gradient is 0.
    // "Vanished" is relative: sum_u >= 1 after the rescaling, and below 1e-100 the squared
    // denominator of the q gradient would underflow.
    const bool lower_vanished = !(sum_l > Scalar(1e-100) * sum_u);
    const Scalar qr = lower_vanished ? Scalar(0) : q_r, ql = lower_vanished ? Scalar(1) : q_l;
    const Scalar d_r = qr * sum_l + (Scalar(1) - qr) * sum_u;
    const Scalar d_l = ql * sum_u + (Scalar(1) - ql) * sum_l;
    const Scalar y_r = (qr * sum_l_wr + (Scalar(1) - qr) * sum_u_wr) / d_r;
    const Scalar y_l = (ql * sum_u_wl + (Scalar(1) - ql) * sum_l_wl) / d_l;
    if (gradient != nullptr) {
      for (std::size_t j = 0; j < m; ++j) {
        const Scalar zu = upper_[static_cast<Eigen::Index>(j)],
                     zl = lower_[static_cast<Eigen::Index>(j)];
        gradient[j] = Scalar(0.5) * (qr * zl + (Scalar(1) - qr) * zu) / d_r;
        gradient[m + j] = Scalar(0.5) * (ql * zu + (Scalar(1) - ql) * zl) / d_l;
      }
      gradient[2 * m] = lower_vanished
                            ? Scalar(0)
                            : Scalar(0.5) * (sum_l_wr * sum_u - sum_u_wr * sum_l) / (d_r * d_r);
      gradient[2 * m + 1] = lower_vanished
                                ? Scalar(0)
                                : Scalar(0.5) * (sum_u_wl * sum_l - sum_l_wl * sum_u) / (d_l * d_l);
    }
    y_r_ = y_r;
    y_l_ = y_l;
    return Scalar(0.5) * (y_r + y_l);
  }

  Scalar right_output() const { return y_r_; }
  Scalar left_output() const { return y_l_; }

 private:
  std::vector<PairPartition> pairs_;
  std::size_t rules_ = 0, inputs_ = 0;
  Vector upper_sets_, lower_sets_, upper_, lower_;
  Scalar y_r_ = Scalar(0), y_l_ = Scalar(0), log_scale_ = Scalar(0);
};

}  // namespace afc::runtime
