// Full-grid rule base with normalised fuzzy basis functions (seed 000 eq. (6)).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/runtime/membership/gaussian.hpp"

namespace afc::runtime {

/// The fuzzy sets of one input: Gaussian centres and widths (same length, widths > 0). With
/// `shoulders` the outer sets saturate: the first is 1 below its centre, the last 1 above its
/// centre (seed 003 eqs. (44)-(49)), so an input far outside the grid still has a full membership.
struct InputPartition {
  std::vector<double> centres;
  std::vector<double> widths;
  bool shoulders = false;
};

/// Normalised basis w_i = prod_j mu_j^{(i_j)}(z_j) / sum_l prod_j mu_j^{(l_j)}(z_j) over the full
/// grid of the inputs' fuzzy sets. Rule i has grid index (i_1, ..., i_N) with the first input
/// varying slowest: i = ((i_1 M_2 + i_2) M_3 + i_3) ... .
///
/// Evaluation is separable. The full-grid denominator factorises,
///   sum_l prod_j mu_j^{(l_j)} = prod_j S_j,  S_j = sum_k mu_j^{(k)}(z_j),
/// so w_i = prod_j (mu_j^{(i_j)} / S_j): each input's M_j memberships are normalised once, then
/// the h = prod_j M_j products are formed by expanding one input at a time (about h M/(M-1)
/// multiplications), with no pass over the rules for a denominator. When every membership of an
/// input would underflow (z far outside its sets) they are taken relative to the largest in the
/// log domain; each normalised factor's largest entry is then >= 1/M_j, so for any finite z no
/// basis becomes 0/0.
///
/// Memory is sized in the constructor; evaluate() does not allocate.
template <typename Scalar>
class GridBasis {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  GridBasis() = default;

  /// Throws std::invalid_argument for an empty partition, mismatched lengths or a width <= 0.
  GridBasis(const std::vector<InputPartition>& partitions, GaussianForm form) : form_(form) {
    if (partitions.empty()) {
      throw std::invalid_argument("rule base needs at least one input");
    }
    std::size_t rules = 1;
    std::size_t offset = 0;
    for (std::size_t j = 0; j < partitions.size(); ++j) {
      const InputPartition& p = partitions[j];
      if (p.centres.empty() || p.centres.size() != p.widths.size()) {
        throw std::invalid_argument("input " + std::to_string(j) +
                                    ": centres and widths must be non-empty and of equal length");
      }
      for (double w : p.widths) {
        if (!(w > 0.0)) {
          throw std::invalid_argument("input " + std::to_string(j) + ": widths must be > 0");
        }
      }
      set_offsets_.push_back(offset);
      set_counts_.push_back(p.centres.size());
      shoulders_.push_back(p.shoulders ? 1 : 0);
      offset += p.centres.size();
      rules *= p.centres.size();
    }
    centres_.resize(static_cast<Eigen::Index>(offset));
    curvatures_.resize(static_cast<Eigen::Index>(offset));
    memberships_.resize(static_cast<Eigen::Index>(offset));
    for (std::size_t j = 0; j < partitions.size(); ++j) {
      for (std::size_t k = 0; k < set_counts_[j]; ++k) {
        const auto idx = static_cast<Eigen::Index>(set_offsets_[j] + k);
        centres_[idx] = Scalar(partitions[j].centres[k]);
        const double w = partitions[j].widths[k];
        // log mu = curvature (z - c)^2 (see GaussianForm).
        curvatures_[idx] =
            Scalar(form == GaussianForm::kUnitExponent ? -1.0 / (w * w) : -0.5 / (w * w));
      }
    }
    rules_ = rules;
  }

  std::size_t input_count() const { return set_counts_.size(); }
  std::size_t rule_count() const { return rules_; }

  /// Writes the normalised basis for the inputs z[0..N-1] into w[0..h-1]. The caller guarantees
  /// finite z (the schemes check their inputs first).
  void evaluate(const Scalar* z, Scalar* w) noexcept {
    for (std::size_t j = 0; j < set_counts_.size(); ++j)
      memberships(j, z[j]);
    // Expand the grid one input at a time, in place and back to front, so that w[a] is read
    // before any write to an index <= a.
    w[0] = Scalar(1);
    std::size_t length = 1;
    for (std::size_t j = 0; j < set_counts_.size(); ++j) {
      const std::size_t count = set_counts_[j];
      const Scalar* mu = memberships_.data() + set_offsets_[j];
      for (std::size_t a = length; a-- > 0;) {
        const Scalar base = w[a];
        for (std::size_t k = count; k-- > 0;)
          w[a * count + k] = base * mu[k];
      }
      length *= count;
    }
  }

 private:
  /// Normalised memberships of input j, one exponential per set.
  void memberships(std::size_t j, const Scalar& z) noexcept {
    using std::exp;
    const auto begin = static_cast<Eigen::Index>(set_offsets_[j]);
    const auto count = static_cast<Eigen::Index>(set_counts_[j]);
    const bool shoulders = shoulders_[j] != 0;
    Scalar* mu = memberships_.data() + begin;
    const Scalar* c = centres_.data() + begin;
    const Scalar* k2 = curvatures_.data() + begin;
    Scalar largest(0);
    for (Eigen::Index k = 0; k < count; ++k) {
      const Scalar d = z - c[k];
      const bool saturated =
          shoulders && ((k == 0 && d < Scalar(0)) || (k + 1 == count && d > Scalar(0)));
      mu[k] = saturated ? Scalar(0) : Scalar(k2[k] * d * d);
      if (k == 0 || mu[k] > largest)
        largest = mu[k];
    }
    // Shift by the largest log only when the memberships could underflow: without the shift
    // every value >= e^-600 keeps full precision, and smaller ones are < e^-108 relative to the
    // largest.
    const Scalar shift = largest > Scalar(-600) ? Scalar(0) : largest;
    Scalar sum(0);
    for (Eigen::Index k = 0; k < count; ++k) {
      mu[k] = exp(mu[k] - shift);
      sum += mu[k];
    }
    const Scalar inverse = Scalar(1) / sum;
    for (Eigen::Index k = 0; k < count; ++k)
      mu[k] *= inverse;
  }

  GaussianForm form_ = GaussianForm::kUnitExponent;
  std::vector<std::size_t> set_offsets_;
  std::vector<std::size_t> set_counts_;
  std::vector<unsigned char> shoulders_;
  std::size_t rules_ = 0;
  Vector centres_;
  Vector curvatures_;  ///< -1/s^2 or -1/(2 s^2) per set
  Vector memberships_;
};

}  // namespace afc::runtime
