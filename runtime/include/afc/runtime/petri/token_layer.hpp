// The Petri token layer of seed 002 (Chien et al. 2012, eqs. (15)-(16)): rules fire only when
// every one of their memberships reaches a dynamic threshold.
#pragma once

#include <cstddef>
#include <vector>

namespace afc::runtime {

/// d_th = k_a exp(-k_b E) / (1 + exp(-k_b E)), k_a, k_b > 0 (eq. (16)). Largest (k_a / 2) at
/// E = 0 and decreasing to 0 as the error energy E grows: a large error lets more rules fire.
template <typename Scalar>
Scalar dynamic_threshold(const Scalar& error_energy, double k_a, double k_b) noexcept {
  using std::exp;
  const Scalar decay = exp(Scalar(-k_b) * error_energy);
  return Scalar(k_a) * decay / (Scalar(1) + decay);
}

/// How the basis treats rules without a token (specs seed-002 2.5).
enum class UnfiredRuleNormalisation {
  kMaskedRenormalised,     ///< psi_i = w_i / sum over fired rules (default): fired psi sum to 1
  kMaskedFullDenominator,  ///< psi_i = w_i / sum over all rules: the basis sums to < 1
  kUnmasked,               ///< tokens only decide which consequents adapt; psi is the plain basis
};

/// Token gating of a full-grid rule base with per-input membership vectors.
///
/// Tokens (eq. (15)): t_j^k = 1 iff mu_j^k(z_j) >= d_th. A rule fires iff all its terms hold a
/// token. When no rule fires, the layer falls back to the ungated basis (as if d_th = 0), so the
/// controller is never left without a basis; the rule order is the grid order of GridBasis (first
/// input slowest). Buffers are sized at construction; apply() does not allocate.
class PetriTokenLayer {
 public:
  PetriTokenLayer() = default;
  explicit PetriTokenLayer(std::vector<std::size_t> set_counts) : counts_(std::move(set_counts)) {
    std::size_t rules = 1;
    for (std::size_t c : counts_) {
      rules *= c;
      total_sets_ += c;
    }
    fired_.assign(rules, 0);
  }

  std::size_t rule_count() const { return fired_.size(); }
  /// 1 for rules that fired in the last apply(), else 0.
  const std::vector<unsigned char>& fired() const { return fired_; }
  std::size_t fired_count() const { return fired_count_; }
  bool fell_back() const { return fell_back_; }

  /// `memberships` holds the 1-D membership values of every input back to back (sum of the set
  /// counts); `raw` the products w_i (unnormalised, >= 0). Writes the gated basis psi into `psi`.
  template <typename Scalar>
  void apply(const Scalar* memberships, const Scalar* raw, const Scalar& threshold,
             UnfiredRuleNormalisation mode, Scalar* psi) noexcept {
    const std::size_t h = fired_.size();
    fired_count_ = 0;
    for (std::size_t i = 0; i < h; ++i) {
      // Decode rule i into its grid indices, last input fastest.
      std::size_t rest = i;
      bool fires = true;
      std::size_t offset = total_sets_;
      for (std::size_t j = counts_.size(); j-- > 0;) {
        offset -= counts_[j];
        const std::size_t k = rest % counts_[j];
        rest /= counts_[j];
        if (!(memberships[offset + k] >= threshold))
          fires = false;
      }
      fired_[i] = fires ? 1 : 0;
      fired_count_ += fires ? 1 : 0;
    }
    fell_back_ = fired_count_ == 0;
    Scalar all(0), gated(0);
    for (std::size_t i = 0; i < h; ++i) {
      all += raw[i];
      if (fired_[i] || fell_back_)
        gated += raw[i];
    }
    const bool masked = mode != UnfiredRuleNormalisation::kUnmasked && !fell_back_;
    const Scalar denominator =
        mode == UnfiredRuleNormalisation::kMaskedRenormalised && masked ? gated : all;
    if (!(denominator > Scalar(0))) {
      for (std::size_t i = 0; i < h; ++i)
        psi[i] = Scalar(0);
      return;
    }
    for (std::size_t i = 0; i < h; ++i) {
      psi[i] = (!masked || fired_[i]) ? raw[i] / denominator : Scalar(0);
    }
  }

 private:
  std::vector<std::size_t> counts_;
  std::size_t total_sets_ = 0;
  std::vector<unsigned char> fired_;
  std::size_t fired_count_ = 0;
  bool fell_back_ = false;
};

}  // namespace afc::runtime
