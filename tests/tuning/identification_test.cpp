#include "afc/tuning/identification.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace afc::tuning {
namespace {

using runtime::GaussianForm;
using runtime::InputPartition;

// Two inputs, three Gaussian sets each (centres -1, 0, 1, common width): nine rules.
std::vector<InputPartition> grid(double width) {
  const InputPartition p{{-1.0, 0.0, 1.0}, {width, width, width}, false};
  return {p, p};
}

// The normalised firing strengths of the 3 x 3 grid, written out from the definition
// wbar_i = mu_{i1}(x1) mu_{i2}(x2) / sum_l mu_{l1}(x1) mu_{l2}(x2), mu = exp(-((x - c) / s)^2),
// rule i = 3 i1 + i2 (independent of runtime::GridBasis).
Eigen::VectorXd firing_by_definition(double x1, double x2, double width) {
  const double centres[3] = {-1.0, 0.0, 1.0};
  Eigen::VectorXd w(9);
  for (int i1 = 0; i1 < 3; ++i1) {
    for (int i2 = 0; i2 < 3; ++i2) {
      const double d1 = (x1 - centres[i1]) / width, d2 = (x2 - centres[i2]) / width;
      w(3 * i1 + i2) = std::exp(-d1 * d1) * std::exp(-d2 * d2);
    }
  }
  return w / w.sum();
}

// Known consequents: rule i has a_i = (0.5 + 0.1 i, -0.3 + 0.05 i^2), b_i = 1 - 0.2 i.
Eigen::MatrixXd known_consequents() {
  Eigen::MatrixXd theta(9, 3);
  for (int i = 0; i < 9; ++i)
    theta.row(i) << 0.5 + 0.1 * i, -0.3 + 0.05 * i * i, 1.0 - 0.2 * i;
  return theta;
}

struct Data {
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
};

// N samples uniform on [x1_low, x1_high] x [-1.5, 1.5] of y = sum_i wbar_i (a_i^T x + b_i),
// plus Gaussian noise of the given standard deviation.
Data synthetic(int n, double width, double x1_low, double x1_high, double noise = 0.0) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u1(x1_low, x1_high), u2(-1.5, 1.5);
  std::normal_distribution<double> e(0.0, 1.0);
  const Eigen::MatrixXd theta = known_consequents();
  Data d{Eigen::MatrixXd(n, 2), Eigen::VectorXd(n)};
  for (int k = 0; k < n; ++k) {
    d.x(k, 0) = u1(rng);
    d.x(k, 1) = u2(rng);
    const Eigen::VectorXd w = firing_by_definition(d.x(k, 0), d.x(k, 1), width);
    double y = 0.0;
    for (int i = 0; i < 9; ++i)
      y += w(i) * (theta(i, 0) * d.x(k, 0) + theta(i, 1) * d.x(k, 1) + theta(i, 2));
    d.y(k) = y + noise * e(rng);
  }
  return d;
}

template <typename F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Acceptance criterion of the project: a 2-input 3 x 3 Gaussian T-S system's consequents are
// recovered to 1e-8 from 2000 noise-free samples.
TEST(Identification, RecoversTheConsequentsOfASyntheticTakagiSugenoSystem) {
  const double width = 0.5;
  const Data d = synthetic(2000, width, -1.5, 1.5);
  const IdentificationResult r =
      identify_consequents(grid(width), GaussianForm::kUnitExponent, d.x, d.y);
  ASSERT_EQ(r.consequents.rows(), 9);
  ASSERT_EQ(r.consequents.cols(), 3);
  EXPECT_LT((r.consequents - known_consequents()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(r.rank, 27);
  EXPECT_EQ(r.unknowns, 27);
  EXPECT_TRUE(r.unsupported_rules.empty());
  EXPECT_LT(r.residual_norm, 1e-10);
  // Every sample's strengths sum to 1, so the rule weights sum to N (up to the dropped tails).
  double total = 0.0;
  for (double w : r.rule_weight)
    total += w;
  EXPECT_NEAR(total, 2000.0, 1e-8);
}

TEST(Identification, SparseFiringOverloadMatchesTheDefinition) {
  // The firing strengths given explicitly (by the definition, not by GridBasis).
  const double width = 0.5;
  const Data d = synthetic(2000, width, -1.5, 1.5);
  std::vector<Eigen::Triplet<double>> entries;
  for (Eigen::Index k = 0; k < d.x.rows(); ++k) {
    const Eigen::VectorXd w = firing_by_definition(d.x(k, 0), d.x(k, 1), width);
    for (int i = 0; i < 9; ++i) {
      if (w(i) >= 1e-12)
        entries.emplace_back(k, i, w(i));
    }
  }
  Eigen::SparseMatrix<double> firing(d.x.rows(), 9);
  firing.setFromTriplets(entries.begin(), entries.end());
  const IdentificationResult r = identify_consequents(firing, d.x, d.y);
  EXPECT_LT((r.consequents - known_consequents()).cwiseAbs().maxCoeff(), 1e-8);
  // And GridBasis' strengths agree with the definition.
  const Eigen::SparseMatrix<double> from_grid =
      grid_firing_strengths(grid(width), GaussianForm::kUnitExponent, d.x);
  EXPECT_LT((Eigen::MatrixXd(from_grid) - Eigen::MatrixXd(firing)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Identification, RuleNeverFiredIsReported) {
  // Narrow sets (width 0.2) and x1 <= -0.2: the sets at x1 = 1 have mu <= exp(-36), so the rules
  // 6, 7, 8 (first input in set 2) never fire above the threshold and their 9 columns of Phi
  // are empty: rank 27 - 9 = 18.
  const double width = 0.2;
  const Data d = synthetic(2000, width, -1.5, -0.2);
  const std::string message = invalid_argument_message(
      [&] { identify_consequents(grid(width), GaussianForm::kUnitExponent, d.x, d.y); });
  EXPECT_NE(message.find("data: the regression matrix has rank 18 < 27 unknowns"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("rule 6 (sets 2, 0), rule 7 (sets 2, 1), rule 8 (sets 2, 2)"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("set a ridge > 0"), std::string::npos) << message;

  // With a ridge the same data is solved and the rules are reported; their consequents, on
  // which only the ridge term acts, are 0.
  IdentificationOptions o;
  o.ridge = 1e-8;
  const IdentificationResult r =
      identify_consequents(grid(width), GaussianForm::kUnitExponent, d.x, d.y, o);
  EXPECT_EQ(r.rank, 18);
  EXPECT_EQ(r.unsupported_rules, (std::vector<Eigen::Index>{6, 7, 8}));
  for (Eigen::Index i : {6, 7, 8}) {
    EXPECT_EQ(r.rule_samples[static_cast<std::size_t>(i)], 0);
    EXPECT_EQ(r.consequents.row(i).cwiseAbs().maxCoeff(), 0.0);
  }
  EXPECT_GT(r.rule_samples[0], 0);
}

TEST(Identification, SparseOverloadNamesAnEmptyRule) {
  // Three rules, d = 1; rule 1 has no entries at all.
  Eigen::MatrixXd x(6, 1);
  x << 0, 1, 2, 3, 4, 5;
  Eigen::VectorXd y = x.col(0);
  Eigen::SparseMatrix<double> firing(6, 3);
  std::vector<Eigen::Triplet<double>> entries;
  for (int k = 0; k < 6; ++k)
    entries.emplace_back(k, k < 3 ? 0 : 2, 1.0);
  firing.setFromTriplets(entries.begin(), entries.end());
  const std::string message = invalid_argument_message([&] { identify_consequents(firing, x, y); });
  EXPECT_NE(message.find("rank 4 < 6"), std::string::npos) << message;
  EXPECT_NE(message.find("for rule 1;"), std::string::npos) << message;
}

TEST(Identification, RidgeMatchesTheNormalEquations) {
  // theta = (Phi^T Phi + lambda I)^{-1} Phi^T y with Phi formed densely here from the
  // definition's strengths (noisy data, so the fit does not interpolate).
  const double width = 0.5, lambda = 0.3;
  const Data d = synthetic(500, width, -1.5, 1.5, 0.05);
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(d.x.rows(), 27);
  for (Eigen::Index k = 0; k < d.x.rows(); ++k) {
    const Eigen::VectorXd w = firing_by_definition(d.x(k, 0), d.x(k, 1), width);
    for (int i = 0; i < 9; ++i) {
      if (w(i) < 1e-12)
        continue;  // dropped as by the default threshold
      phi(k, 3 * i) = w(i) * d.x(k, 0);
      phi(k, 3 * i + 1) = w(i) * d.x(k, 1);
      phi(k, 3 * i + 2) = w(i);
    }
  }
  const Eigen::MatrixXd normal = phi.transpose() * phi + lambda * Eigen::MatrixXd::Identity(27, 27);
  const Eigen::VectorXd reference = normal.ldlt().solve(phi.transpose() * d.y);

  IdentificationOptions o;
  o.ridge = lambda;
  const IdentificationResult r =
      identify_consequents(grid(width), GaussianForm::kUnitExponent, d.x, d.y, o);
  Eigen::VectorXd theta(27);
  for (int i = 0; i < 9; ++i)
    theta.segment(3 * i, 3) = r.consequents.row(i).transpose();
  EXPECT_LT((theta - reference).norm() / reference.norm(), 1e-10);
  EXPECT_NEAR(r.residual_norm, (phi * theta - d.y).norm(), 1e-10);
  EXPECT_EQ(r.rank, 27);
  // The ridge solution is not the unregularised one: its misfit is larger.
  const IdentificationResult plain =
      identify_consequents(grid(width), GaussianForm::kUnitExponent, d.x, d.y);
  EXPECT_GT(r.residual_norm, plain.residual_norm);
}

TEST(Identification, RejectsBadInput) {
  const Data d = synthetic(50, 0.5, -1.5, 1.5);
  const auto partitions = grid(0.5);
  EXPECT_EQ(invalid_argument_message([&] {
              identify_consequents(partitions, GaussianForm::kUnitExponent, d.x, d.y.head(49));
            }),
            "outputs: 49 values for 50 samples");
  EXPECT_EQ(invalid_argument_message([&] {
              identify_consequents(partitions, GaussianForm::kUnitExponent, d.x.leftCols(1), d.y);
            }),
            "inputs: 1 columns for 2 input partitions");
  IdentificationOptions o;
  o.ridge = -1.0;
  EXPECT_EQ(invalid_argument_message([&] {
              identify_consequents(partitions, GaussianForm::kUnitExponent, d.x, d.y, o);
            }),
            "ridge: must be a finite value >= 0");
  Eigen::MatrixXd bad_x = d.x;
  bad_x(3, 1) = std::nan("");
  EXPECT_EQ(invalid_argument_message(
                [&] { identify_consequents(partitions, GaussianForm::kUnitExponent, bad_x, d.y); }),
            "inputs: not all finite");
  std::vector<InputPartition> bad_partitions = partitions;
  bad_partitions[1].widths[2] = 0.0;
  EXPECT_EQ(invalid_argument_message([&] {
              identify_consequents(bad_partitions, GaussianForm::kUnitExponent, d.x, d.y);
            }),
            "partitions: input 1: widths must be > 0");
  Eigen::SparseMatrix<double> negative(50, 2);
  negative.insert(4, 1) = -0.5;
  EXPECT_EQ(invalid_argument_message([&] { identify_consequents(negative, d.x, d.y); }),
            "firing: strength -0.500000 of sample 4, rule 1 is not a finite value >= 0");
}

}  // namespace
}  // namespace afc::tuning
