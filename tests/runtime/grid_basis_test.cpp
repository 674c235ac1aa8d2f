#include "afc/runtime/rules/grid_basis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace afc::runtime {
namespace {

std::vector<InputPartition> three_inputs() {
  return {{{-1.0, 0.0, 1.0}, {0.5, 0.5, 0.5}},
          {{-2.0, 2.0}, {1.0, 1.5}},
          {{-0.3, 0.0, 0.2, 0.9}, {0.2, 0.3, 0.4, 0.5}}};
}

// Direct evaluation of eq. (6): products over the grid in the documented rule order, normalised.
std::vector<double> brute_force(const std::vector<InputPartition>& parts, const double* z,
                                GaussianForm form) {
  std::vector<double> w{1.0};
  for (std::size_t j = 0; j < parts.size(); ++j) {
    std::vector<double> next;
    for (double base : w) {
      for (std::size_t k = 0; k < parts[j].centres.size(); ++k) {
        const double d = (z[j] - parts[j].centres[k]) / parts[j].widths[k];
        next.push_back(base *
                       std::exp(form == GaussianForm::kUnitExponent ? -d * d : -0.5 * d * d));
      }
    }
    w = next;
  }
  double sum = 0.0;
  for (double v : w)
    sum += v;
  for (double& v : w)
    v /= sum;
  return w;
}

TEST(GridBasis, MatchesDirectProductAndSumsToOne) {
  const auto parts = three_inputs();
  for (GaussianForm form : {GaussianForm::kUnitExponent, GaussianForm::kHalfExponent}) {
    GridBasis<double> basis(parts, form);
    ASSERT_EQ(basis.rule_count(), 24u);
    const double z[] = {0.3, -0.7, 0.1};
    std::vector<double> w(basis.rule_count());
    basis.evaluate(z, w.data());
    const std::vector<double> expected = brute_force(parts, z, form);
    double sum = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      EXPECT_NEAR(w[i], expected[i], 1e-15);
      EXPECT_GE(w[i], 0.0);
      sum += w[i];
    }
    EXPECT_NEAR(sum, 1.0, 1e-15);
  }
}

TEST(GridBasis, FarOutsideInputsStayWellDefined) {
  // Direct evaluation underflows to 0/0 here; the rescaled evaluation picks the nearest sets.
  GridBasis<double> basis(three_inputs(), GaussianForm::kUnitExponent);
  const double z[] = {1e3, -1e3, 50.0};
  std::vector<double> w(basis.rule_count());
  basis.evaluate(z, w.data());
  double sum = 0.0;
  for (double v : w) {
    ASSERT_TRUE(std::isfinite(v));
    sum += v;
  }
  EXPECT_NEAR(sum, 1.0, 1e-15);
  // The largest log-membership wins per input: centre 1 (index 2); for z = -1e3 the wider set at
  // centre 2 (index 1: -(1002/1.5)^2 > -(998/1)^2); centre 0.9 (index 3). Rule (2*2 + 1)*4 + 3.
  EXPECT_NEAR(w[23], 1.0, 1e-12);
}

TEST(GridBasis, RejectsBadPartitions) {
  EXPECT_THROW(GridBasis<double>({}, GaussianForm::kUnitExponent), std::invalid_argument);
  EXPECT_THROW(GridBasis<double>({{{0.0, 1.0}, {1.0}}}, GaussianForm::kUnitExponent),
               std::invalid_argument);
  EXPECT_THROW(GridBasis<double>({{{0.0}, {0.0}}}, GaussianForm::kUnitExponent),
               std::invalid_argument);
}

}  // namespace
}  // namespace afc::runtime
