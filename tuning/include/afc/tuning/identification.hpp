// Offline least-squares identification of the consequents of a Takagi-Sugeno fuzzy model
//   y = sum_i wbar_i(x) (a_i^T x + b_i)
// (wbar_i the normalised firing strengths of the R rules) from data, with SuiteSparseQR.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "afc/runtime/membership/gaussian.hpp"
#include "afc/runtime/rules/grid_basis.hpp"

namespace afc::tuning {

struct IdentificationOptions {
  /// lambda >= 0 of the ridge term lambda ||theta||^2 (all parameters, offsets b_i included).
  /// With 0 a rank-deficient problem is an error; with lambda > 0 every rule gets a unique
  /// consequent (the ones without data are pulled to 0).
  double ridge = 0.0;
  /// Firing strengths below this are dropped (treated as 0) before the regression matrix is
  /// formed: it bounds the fill of Phi without changing theta beyond ~threshold |y|.
  double firing_threshold = 1e-12;
  /// SuiteSparseQR's column tolerance for the rank decision; negative: its default
  /// 20 (N + P) eps max_j ||Phi(:, j)||.
  double rank_tolerance = -1.0;
};

struct IdentificationResult {
  /// R x (d + 1): row i = [a_i^T, b_i].
  Eigen::MatrixXd consequents;
  /// ||Phi theta - y|| (the data misfit, without the ridge term).
  double residual_norm = 0.0;
  /// SuiteSparseQR's numerical rank of Phi (N x P, P = R (d + 1)).
  Eigen::Index rank = 0;
  Eigen::Index unknowns = 0;  ///< P
  /// Per rule: the number of samples whose firing strength was kept (>= firing_threshold), and
  /// the sum of the kept strengths (an effective sample count).
  std::vector<Eigen::Index> rule_samples;
  std::vector<double> rule_weight;
  /// Rules with (almost) no data: fired by fewer than d + 1 samples (their own d + 1 columns of
  /// Phi cannot be independent), or whose columns SuiteSparseQR found dependent.
  std::vector<Eigen::Index> unsupported_rules;
};

/// Solves min ||Phi theta - y||^2 + lambda ||theta||^2, where row k of the sparse regression
/// matrix Phi holds the blocks wbar_ik [x_k^T, 1] (rule i's columns i (d + 1) ... i (d + 1) + d),
/// by a sparse QR factorisation of Phi (lambda = 0) or of [Phi; sqrt(lambda) I] (lambda > 0).
///
/// `firing` is N x R (wbar_ik, entries below options.firing_threshold dropped), `inputs` N x d
/// (x_k^T in row k), `outputs` N.
///
/// Throws std::invalid_argument("field: reason") for mismatched sizes, non-finite data, a
/// negative ridge or threshold, and ("data: ...") when lambda = 0 and Phi is rank deficient; that
/// message names the rules with too little data and suggests a ridge.
IdentificationResult identify_consequents(const Eigen::SparseMatrix<double>& firing,
                                          const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                                          const Eigen::Ref<const Eigen::VectorXd>& outputs,
                                          const IdentificationOptions& options = {});

/// The same for a full-grid rule base on the inputs themselves: the firing strengths are the
/// normalised basis of runtime::GridBasis(partitions, form) at x_k (one partition per input
/// column, rule order as GridBasis: first input slowest). Rules are named in messages by index
/// and grid position, e.g. "rule 6 (sets 2, 0)".
IdentificationResult identify_consequents(const std::vector<runtime::InputPartition>& partitions,
                                          runtime::GaussianForm form,
                                          const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                                          const Eigen::Ref<const Eigen::VectorXd>& outputs,
                                          const IdentificationOptions& options = {});

/// The firing-strength matrix (N x R) the grid overload uses, entries below `threshold` dropped.
Eigen::SparseMatrix<double> grid_firing_strengths(
    const std::vector<runtime::InputPartition>& partitions, runtime::GaussianForm form,
    const Eigen::Ref<const Eigen::MatrixXd>& inputs, double threshold = 1e-12);

}  // namespace afc::tuning
