// The Petri fuzzy basis of seed 002 (Chien et al. 2012, eqs. (14)-(18)): Gaussian memberships on a
// full grid, token gating against the dynamic threshold, and the normalised basis psi.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/runtime/membership/gaussian.hpp"
#include "afc/runtime/petri/token_layer.hpp"
#include "afc/runtime/rules/grid_basis.hpp"

namespace afc::runtime {

/// Tokens compare the true memberships mu_j^k(z_j) with d_th; the rule products are formed from
/// memberships divided by each input's largest one (as GridBasis does), which changes every
/// product by the same factor, so every normalisation mode of the token layer gives the same psi
/// while no product underflows for a state far outside the universe. Sized at construction;
/// evaluate() does not allocate.
template <typename Scalar>
class PetriFuzzyBasis {
 public:
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  PetriFuzzyBasis(const std::vector<InputPartition>& partitions, GaussianForm form) : form_(form) {
    if (partitions.empty())
      throw std::invalid_argument("Petri basis needs at least one input");
    std::vector<std::size_t> counts;
    std::size_t rules = 1;
    for (std::size_t j = 0; j < partitions.size(); ++j) {
      const InputPartition& p = partitions[j];
      if (p.centres.empty() || p.centres.size() != p.widths.size())
        throw std::invalid_argument("input " + std::to_string(j) +
                                    ": centres and widths must be non-empty and of equal length");
      for (double w : p.widths) {
        if (!(w > 0.0))
          throw std::invalid_argument("input " + std::to_string(j) + ": widths must be > 0");
      }
      counts.push_back(p.centres.size());
      rules *= p.centres.size();
      for (std::size_t k = 0; k < p.centres.size(); ++k) {
        centres_.push_back(p.centres[k]);
        widths_.push_back(p.widths[k]);
      }
    }
    counts_ = counts;
    tokens_ = PetriTokenLayer(counts);
    memberships_.resize(static_cast<Eigen::Index>(centres_.size()));
    scaled_.resize(static_cast<Eigen::Index>(centres_.size()));
    products_.resize(static_cast<Eigen::Index>(rules));
  }

  std::size_t rule_count() const { return static_cast<std::size_t>(products_.size()); }
  std::size_t input_count() const { return counts_.size(); }
  const PetriTokenLayer& tokens() const { return tokens_; }

  /// psi for inputs z (input_count() values) at threshold d_th; psi has rule_count() entries.
  void evaluate(const Scalar* z, const Scalar& threshold, UnfiredRuleNormalisation mode,
                Scalar* psi) noexcept {
    using std::exp;
    std::size_t offset = 0;
    for (std::size_t j = 0; j < counts_.size(); ++j) {
      Scalar largest(0);
      for (std::size_t k = 0; k < counts_[j]; ++k) {
        const auto at = static_cast<Eigen::Index>(offset + k);
        const Scalar log_mu = gaussian_log_membership(z[j], Scalar(centres_[offset + k]),
                                                      Scalar(widths_[offset + k]), form_);
        scaled_[at] = log_mu;
        if (k == 0 || log_mu > largest)
          largest = log_mu;
      }
      for (std::size_t k = 0; k < counts_[j]; ++k) {
        const auto at = static_cast<Eigen::Index>(offset + k);
        memberships_[at] = exp(scaled_[at]);
        scaled_[at] = exp(scaled_[at] - largest);
      }
      offset += counts_[j];
    }
    products_[0] = Scalar(1);
    std::size_t length = 1;
    offset = 0;
    for (std::size_t count : counts_) {
      for (std::size_t a = length; a-- > 0;) {
        const Scalar base = products_[static_cast<Eigen::Index>(a)];
        for (std::size_t k = count; k-- > 0;)
          products_[static_cast<Eigen::Index>(a * count + k)] =
              base * scaled_[static_cast<Eigen::Index>(offset + k)];
      }
      length *= count;
      offset += count;
    }
    tokens_.apply(memberships_.data(), products_.data(), threshold, mode, psi);
  }

 private:
  GaussianForm form_;
  std::vector<std::size_t> counts_;
  std::vector<double> centres_, widths_;
  PetriTokenLayer tokens_;
  Vector memberships_, scaled_, products_;
};

}  // namespace afc::runtime
