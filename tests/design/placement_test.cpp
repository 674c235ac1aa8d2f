#include "afc/design/placement.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "afc/runtime/math/companion.hpp"

namespace afc::design {
namespace {

TEST(Placement, DoublePoleAtMinusOneGivesSeed000Gains) {
  const Eigen::VectorXd kappa = companion_gains_repeated_pole(2, 1.0);
  EXPECT_EQ(kappa, Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(companion_gains_repeated_pole(3, 2.0), Eigen::Vector3d(8.0, 12.0, 6.0));  // (s+2)^3
}

TEST(Placement, CompanionMatrixHasThePoles) {
  const std::vector<std::complex<double>> poles = {
      {-1.0, 2.0}, {-1.0, -2.0}, {-3.0, 0.0}, {-0.5, 0.0}};
  const Eigen::VectorXd kappa = companion_gains_from_poles(poles);
  Eigen::VectorXcd eig =
      Eigen::EigenSolver<Eigen::MatrixXd>(runtime::companion_matrix(kappa)).eigenvalues();
  for (const auto& p : poles) {
    double nearest = 1e9;
    for (Eigen::Index i = 0; i < eig.size(); ++i)
      nearest = std::min(nearest, std::abs(eig[i] - p));
    EXPECT_LT(nearest, 1e-12);
  }
}

TEST(Placement, RejectsUnpairedComplexPoles) {
  EXPECT_THROW(companion_gains_from_poles({{-1.0, 1.0}}), std::invalid_argument);
  EXPECT_THROW(companion_gains_repeated_pole(2, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace afc::design
