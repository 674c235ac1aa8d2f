// SuiteSparseQR adapter for the Takagi-Sugeno consequent regression. SuiteSparse's headers stay
// in this file.
#include "afc/tuning/identification.hpp"

#include <cholmod.h>

#include <Eigen/QR>
#include <SuiteSparseQR.hpp>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace afc::tuning {
namespace {

using Long = SuiteSparse_long;
using RuleNamer = std::function<std::string(Eigen::Index)>;

// cholmod's workspace for the 64-bit-index interface that SuiteSparseQR uses.
class CholmodCommon {
 public:
  CholmodCommon() { cholmod_l_start(&common_); }
  ~CholmodCommon() { cholmod_l_finish(&common_); }
  CholmodCommon(const CholmodCommon&) = delete;
  CholmodCommon& operator=(const CholmodCommon&) = delete;
  cholmod_common* get() { return &common_; }

 private:
  cholmod_common common_;
};

// Owners of the cholmod objects (freed with the workspace that made them).
struct SparseDeleter {
  cholmod_common* common;
  void operator()(cholmod_sparse* a) const { cholmod_l_free_sparse(&a, common); }
};
struct DenseDeleter {
  cholmod_common* common;
  void operator()(cholmod_dense* a) const { cholmod_l_free_dense(&a, common); }
};
using SparsePtr = std::unique_ptr<cholmod_sparse, SparseDeleter>;
using DensePtr = std::unique_ptr<cholmod_dense, DenseDeleter>;

// The kept firing strengths of rule i: (sample, strength) pairs in sample order.
struct RuleColumn {
  std::vector<Eigen::Index> samples;
  std::vector<double> strengths;
};

std::vector<RuleColumn> kept_columns(const Eigen::SparseMatrix<double>& firing, double threshold) {
  std::vector<RuleColumn> rules(static_cast<std::size_t>(firing.cols()));
  for (Eigen::Index i = 0; i < firing.outerSize(); ++i) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(firing, i); it; ++it) {
      if (!std::isfinite(it.value()) || it.value() < 0.0) {
        throw std::invalid_argument("firing: strength " + std::to_string(it.value()) +
                                    " of sample " + std::to_string(it.row()) + ", rule " +
                                    std::to_string(it.col()) + " is not a finite value >= 0");
      }
      if (it.value() >= threshold && it.value() > 0.0) {
        rules[static_cast<std::size_t>(it.col())].samples.push_back(it.row());
        rules[static_cast<std::size_t>(it.col())].strengths.push_back(it.value());
      }
    }
  }
  for (RuleColumn& r : rules) {  // an uncompressed or unsorted input: put samples in order
    if (!std::is_sorted(r.samples.begin(), r.samples.end())) {
      std::vector<std::size_t> order(r.samples.size());
      for (std::size_t k = 0; k < order.size(); ++k)
        order[k] = k;
      std::sort(order.begin(), order.end(),
                [&](std::size_t a, std::size_t b) { return r.samples[a] < r.samples[b]; });
      RuleColumn sorted;
      for (std::size_t k : order) {
        sorted.samples.push_back(r.samples[k]);
        sorted.strengths.push_back(r.strengths[k]);
      }
      r = std::move(sorted);
    }
  }
  return rules;
}

// Entry (k, j) of Phi for rule column `rule`, component c (c = d: the offset).
double phi_entry(const Eigen::Ref<const Eigen::MatrixXd>& inputs, Eigen::Index k, Eigen::Index c,
                 double strength) {
  return c == inputs.cols() ? strength : strength * inputs(k, c);
}

// Phi (N x P), with the rows sqrt(ridge) I below it when ridge > 0, in compressed columns.
SparsePtr regression_matrix(const std::vector<RuleColumn>& rules,
                            const Eigen::Ref<const Eigen::MatrixXd>& inputs, double ridge,
                            cholmod_common* common) {
  const Eigen::Index n_samples = inputs.rows();
  const Eigen::Index width = inputs.cols() + 1;
  const auto unknowns = static_cast<Long>(rules.size()) * width;
  std::size_t kept = 0;
  for (const RuleColumn& r : rules)
    kept += r.samples.size();
  const bool augmented = ridge > 0.0;
  const std::size_t rows = static_cast<std::size_t>(n_samples) + (augmented ? unknowns : 0);
  const std::size_t nnz = kept * static_cast<std::size_t>(width) + (augmented ? unknowns : 0);
  SparsePtr a(
      cholmod_l_allocate_sparse(rows, static_cast<std::size_t>(unknowns), nnz,
                                /*sorted=*/1, /*packed=*/1, /*stype=*/0, CHOLMOD_REAL, common),
      SparseDeleter{common});
  if (!a)
    throw std::runtime_error("identification: out of memory for the regression matrix");
  auto* p = static_cast<Long*>(a->p);
  auto* row = static_cast<Long*>(a->i);
  auto* value = static_cast<double*>(a->x);
  Long next = 0;
  const double root = std::sqrt(ridge);
  for (std::size_t i = 0; i < rules.size(); ++i) {
    for (Eigen::Index c = 0; c < width; ++c) {
      const Long j = static_cast<Long>(i) * width + c;
      p[j] = next;
      for (std::size_t e = 0; e < rules[i].samples.size(); ++e) {
        row[next] = rules[i].samples[e];
        value[next] = phi_entry(inputs, rules[i].samples[e], c, rules[i].strengths[e]);
        ++next;
      }
      if (augmented) {
        row[next] = n_samples + j;
        value[next] = root;
        ++next;
      }
    }
  }
  p[unknowns] = next;
  return a;
}

DensePtr dense_column(const Eigen::VectorXd& v, cholmod_common* common) {
  DensePtr b(cholmod_l_allocate_dense(static_cast<std::size_t>(v.size()), 1,
                                      static_cast<std::size_t>(v.size()), CHOLMOD_REAL, common),
             DenseDeleter{common});
  if (!b)
    throw std::runtime_error("identification: out of memory for the right-hand side");
  std::copy(v.data(), v.data() + v.size(), static_cast<double*>(b->x));
  return b;
}

// SuiteSparseQR's default column tolerance, 20 (m + n) eps max_j ||A(:, j)||.
double default_tolerance(const std::vector<RuleColumn>& rules,
                         const Eigen::Ref<const Eigen::MatrixXd>& inputs) {
  double largest = 0.0;
  for (const RuleColumn& r : rules) {
    for (Eigen::Index c = 0; c <= inputs.cols(); ++c) {
      double s = 0.0;
      for (std::size_t e = 0; e < r.samples.size(); ++e)
        s += std::pow(phi_entry(inputs, r.samples[e], c, r.strengths[e]), 2);
      largest = std::max(largest, std::sqrt(s));
    }
  }
  const double m = static_cast<double>(inputs.rows());
  const double n = static_cast<double>(rules.size()) * static_cast<double>(inputs.cols() + 1);
  return 20.0 * (m + n) * std::numeric_limits<double>::epsilon() * largest;
}

// Whether rule i's own block of Phi has full column rank d + 1 (pivots of a column-pivoted QR
// above `tolerance`): without it Phi cannot have full rank.
bool rule_block_has_full_rank(const RuleColumn& r, const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                              double tolerance) {
  const Eigen::Index width = inputs.cols() + 1;
  if (static_cast<Eigen::Index>(r.samples.size()) < width)
    return false;
  Eigen::MatrixXd block(static_cast<Eigen::Index>(r.samples.size()), width);
  for (std::size_t e = 0; e < r.samples.size(); ++e) {
    for (Eigen::Index c = 0; c < width; ++c)
      block(static_cast<Eigen::Index>(e), c) = phi_entry(inputs, r.samples[e], c, r.strengths[e]);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(block);
  for (Eigen::Index c = 0; c < width; ++c) {
    if (!(std::abs(qr.matrixQR()(c, c)) > tolerance))
      return false;
  }
  return true;
}

// Back substitution R z = c for the upper triangular, compressed-column R of a full-rank QR.
Eigen::VectorXd solve_upper(const cholmod_sparse& r, const double* c_in, Long n) {
  const auto* p = static_cast<const Long*>(r.p);
  const auto* row = static_cast<const Long*>(r.i);
  const auto* value = static_cast<const double*>(r.x);
  Eigen::VectorXd c = Eigen::Map<const Eigen::VectorXd>(c_in, n);
  Eigen::VectorXd z(n);
  for (Long j = n; j-- > 0;) {
    double diagonal = 0.0;
    for (Long e = p[j]; e < p[j + 1]; ++e) {
      if (row[e] == j)
        diagonal = value[e];
    }
    z(j) = c(j) / diagonal;
    for (Long e = p[j]; e < p[j + 1]; ++e) {
      if (row[e] < j)
        c(row[e]) -= value[e] * z(j);
    }
  }
  return z;
}

void validate(const Eigen::SparseMatrix<double>& firing,
              const Eigen::Ref<const Eigen::MatrixXd>& inputs,
              const Eigen::Ref<const Eigen::VectorXd>& outputs,
              const IdentificationOptions& options) {
  if (inputs.rows() == 0)
    throw std::invalid_argument("inputs: no samples");
  if (outputs.size() != inputs.rows()) {
    throw std::invalid_argument("outputs: " + std::to_string(outputs.size()) + " values for " +
                                std::to_string(inputs.rows()) + " samples");
  }
  if (firing.rows() != inputs.rows()) {
    throw std::invalid_argument("firing: " + std::to_string(firing.rows()) + " rows for " +
                                std::to_string(inputs.rows()) + " samples");
  }
  if (firing.cols() == 0)
    throw std::invalid_argument("firing: no rules");
  if (!inputs.allFinite())
    throw std::invalid_argument("inputs: not all finite");
  if (!outputs.allFinite())
    throw std::invalid_argument("outputs: not all finite");
  if (!(options.ridge >= 0.0) || !std::isfinite(options.ridge))
    throw std::invalid_argument("ridge: must be a finite value >= 0");
  if (!(options.firing_threshold >= 0.0))
    throw std::invalid_argument("firing_threshold: must be >= 0");
}

IdentificationResult identify(const Eigen::SparseMatrix<double>& firing,
                              const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                              const Eigen::Ref<const Eigen::VectorXd>& outputs,
                              const IdentificationOptions& options, const RuleNamer& name) {
  validate(firing, inputs, outputs, options);
  const std::vector<RuleColumn> rules = kept_columns(firing, options.firing_threshold);
  const Eigen::Index n_rules = firing.cols();
  const Eigen::Index width = inputs.cols() + 1;
  const Long unknowns = static_cast<Long>(n_rules * width);
  const double tolerance =
      options.rank_tolerance < 0.0 ? default_tolerance(rules, inputs) : options.rank_tolerance;

  IdentificationResult result;
  result.unknowns = unknowns;
  for (Eigen::Index i = 0; i < n_rules; ++i) {
    const RuleColumn& r = rules[static_cast<std::size_t>(i)];
    result.rule_samples.push_back(static_cast<Eigen::Index>(r.samples.size()));
    double weight = 0.0;
    for (double w : r.strengths)
      weight += w;
    result.rule_weight.push_back(weight);
    if (!rule_block_has_full_rank(r, inputs, tolerance))
      result.unsupported_rules.push_back(i);
  }

  CholmodCommon common;
  cholmod_common* cc = common.get();
  const int ordering = SPQR_ORDERING_DEFAULT;
  const Eigen::VectorXd y = outputs;

  // Phi = Q R E^T with C = Q^T y: the rank of Phi, and (full rank) theta = E R^{-1} C.
  SparsePtr phi = regression_matrix(rules, inputs, 0.0, cc);
  DensePtr b = dense_column(y, cc);
  cholmod_dense* c_raw = nullptr;
  cholmod_sparse* r_raw = nullptr;
  Long* permutation = nullptr;
  const Long rank = SuiteSparseQR<double>(ordering, tolerance, 0, phi.get(), b.get(), &c_raw,
                                          &r_raw, &permutation, cc);
  DensePtr c(c_raw, DenseDeleter{cc});
  SparsePtr r(r_raw, SparseDeleter{cc});
  if (rank < 0)
    throw std::runtime_error("identification: SuiteSparseQR failed (status " +
                             std::to_string(cc->status) + ")");
  result.rank = rank;

  Eigen::VectorXd theta(unknowns);
  if (options.ridge == 0.0) {
    if (rank < unknowns) {
      if (permutation != nullptr)
        cholmod_l_free(static_cast<std::size_t>(unknowns), sizeof(Long), permutation, cc);
      std::string names;
      for (Eigen::Index i : result.unsupported_rules)
        names += (names.empty() ? "" : ", ") + name(i);
      std::string message = "data: the regression matrix has rank " + std::to_string(rank) + " < " +
                            std::to_string(unknowns) + " unknowns; ";
      message += names.empty()
                     ? "every rule has data, so the inputs are degenerate (e.g. collinear) "
                       "within some rules"
                     : "too little data (fewer than d + 1 = " + std::to_string(width) +
                           " independent samples) for " + names;
      throw std::invalid_argument(message + "; add samples there or set a ridge > 0");
    }
    const Eigen::VectorXd z = solve_upper(*r, static_cast<const double*>(c->x), unknowns);
    for (Long j = 0; j < unknowns; ++j)
      theta(permutation != nullptr ? permutation[j] : j) = z(j);
  } else {
    // min ||[Phi; sqrt(lambda) I] theta - [y; 0]||: full rank for any data.
    SparsePtr augmented = regression_matrix(rules, inputs, options.ridge, cc);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(inputs.rows() + unknowns);
    rhs.head(inputs.rows()) = y;
    DensePtr rhs_dense = dense_column(rhs, cc);
    DensePtr x(
        SuiteSparseQR<double>(ordering, SPQR_DEFAULT_TOL, augmented.get(), rhs_dense.get(), cc),
        DenseDeleter{cc});
    if (!x)
      throw std::runtime_error("identification: SuiteSparseQR failed (status " +
                               std::to_string(cc->status) + ")");
    theta = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(x->x), unknowns);
  }
  if (permutation != nullptr)
    cholmod_l_free(static_cast<std::size_t>(unknowns), sizeof(Long), permutation, cc);

  result.consequents.resize(n_rules, width);
  for (Eigen::Index i = 0; i < n_rules; ++i)
    result.consequents.row(i) = theta.segment(i * width, width).transpose();

  // ||Phi theta - y|| from the kept strengths.
  Eigen::VectorXd residual = -y;
  for (Eigen::Index i = 0; i < n_rules; ++i) {
    const RuleColumn& rc = rules[static_cast<std::size_t>(i)];
    const Eigen::VectorXd a = result.consequents.row(i).head(inputs.cols()).transpose();
    const double offset = result.consequents(i, inputs.cols());
    for (std::size_t e = 0; e < rc.samples.size(); ++e) {
      const Eigen::Index k = rc.samples[e];
      // Zero-order consequents have no input columns (and `inputs` then has no data: a row
      // block of it would offset a null pointer).
      const double affine = inputs.cols() > 0 ? inputs.row(k).dot(a) : 0.0;
      residual(k) += rc.strengths[e] * (affine + offset);
    }
  }
  result.residual_norm = residual.norm();
  return result;
}

}  // namespace

Eigen::SparseMatrix<double> grid_firing_strengths(
    const std::vector<runtime::InputPartition>& partitions, runtime::GaussianForm form,
    const Eigen::Ref<const Eigen::MatrixXd>& inputs, double threshold) {
  if (inputs.cols() != static_cast<Eigen::Index>(partitions.size())) {
    throw std::invalid_argument("inputs: " + std::to_string(inputs.cols()) + " columns for " +
                                std::to_string(partitions.size()) + " input partitions");
  }
  if (!inputs.allFinite())
    throw std::invalid_argument("inputs: not all finite");
  runtime::GridBasis<double> basis;
  try {
    basis = runtime::GridBasis<double>(partitions, form);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("partitions: ") + e.what());
  }
  const auto n_rules = static_cast<Eigen::Index>(basis.rule_count());
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd z(inputs.cols()), w(n_rules);
  for (Eigen::Index k = 0; k < inputs.rows(); ++k) {
    z = inputs.row(k).transpose();
    basis.evaluate(z.data(), w.data());
    for (Eigen::Index i = 0; i < n_rules; ++i) {
      if (w(i) >= threshold && w(i) > 0.0)
        entries.emplace_back(k, i, w(i));
    }
  }
  Eigen::SparseMatrix<double> firing(inputs.rows(), n_rules);
  firing.setFromTriplets(entries.begin(), entries.end());
  return firing;
}

IdentificationResult identify_consequents(const Eigen::SparseMatrix<double>& firing,
                                          const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                                          const Eigen::Ref<const Eigen::VectorXd>& outputs,
                                          const IdentificationOptions& options) {
  return identify(firing, inputs, outputs, options,
                  [](Eigen::Index i) { return "rule " + std::to_string(i); });
}

IdentificationResult identify_consequents(const std::vector<runtime::InputPartition>& partitions,
                                          runtime::GaussianForm form,
                                          const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                                          const Eigen::Ref<const Eigen::VectorXd>& outputs,
                                          const IdentificationOptions& options) {
  if (!(options.firing_threshold >= 0.0))
    throw std::invalid_argument("firing_threshold: must be >= 0");
  const Eigen::SparseMatrix<double> firing =
      grid_firing_strengths(partitions, form, inputs, options.firing_threshold);
  // Rule i's grid position (first input slowest, as GridBasis numbers them).
  const auto name = [&](Eigen::Index i) {
    std::vector<std::size_t> sets(partitions.size());
    auto rest = static_cast<std::size_t>(i);
    for (std::size_t j = partitions.size(); j-- > 0;) {
      sets[j] = rest % partitions[j].centres.size();
      rest /= partitions[j].centres.size();
    }
    std::string s = "rule " + std::to_string(i) + " (sets ";
    for (std::size_t j = 0; j < sets.size(); ++j)
      s += (j ? ", " : "") + std::to_string(sets[j]);
    return s + ")";
  };
  return identify(firing, inputs, outputs, options, name);
}

}  // namespace afc::tuning
