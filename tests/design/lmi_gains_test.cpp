// Gains from the LMI synthesis (a design option of every companion-form scheme) and the LMI decay
// certificate (a tuning constraint), checked against eigenvalues computed independently.
#include "afc/design/lmi_gains.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "afc/design/gp_robust_fnn_design.hpp"
#include "afc/design/placement.hpp"
#include "afc/runtime/math/companion.hpp"

namespace {

double spectral_abscissa(const Eigen::MatrixXd& m) {
  return m.eigenvalues().real().maxCoeff();
}

TEST(LmiGains, FirstOrderMinimumGainIsTheRateItself) {
  // n = 1: e' = -kappa e decays like e^{-alpha t} exactly when kappa >= alpha; the smallest is
  // alpha.
  for (double rate : {0.3, 1.0, 7.0})
    EXPECT_NEAR(afc::design::companion_gains_lmi(1, rate)[0], rate, 1e-6 * rate);
}

TEST(LmiGains, ErrorDynamicsDecayAtLeastAtTheRequestedRate) {
  for (int n : {2, 3, 4}) {
    for (double rate : {0.5, 2.0, 10.0}) {
      const Eigen::VectorXd kappa = afc::design::companion_gains_lmi(n, rate);
      const Eigen::MatrixXd lambda = afc::runtime::companion_matrix(kappa);
      EXPECT_LE(spectral_abscissa(lambda), -rate * (1.0 - 1e-6)) << "n = " << n << " rate " << rate;
    }
  }
  EXPECT_THROW(afc::design::companion_gains_lmi(0, 1.0), std::invalid_argument);
  EXPECT_THROW(afc::design::companion_gains_lmi(2, 0.0), std::invalid_argument);
}

TEST(LmiGains, DecayCertificateHoldsExactlyBelowTheSpectralAbscissa) {
  // Poles at -2 and -3: every rate below 2 is certifiable, none above.
  const Eigen::MatrixXd lambda = afc::runtime::companion_matrix(Eigen::Vector2d(6.0, 5.0));
  ASSERT_NEAR(spectral_abscissa(lambda), -2.0, 1e-12);
  const auto below = afc::design::certify_decay_rate(lambda, 1.9);
  EXPECT_TRUE(below.feasible) << below.reason;
  EXPECT_GT(below.margin, 0.0);
  EXPECT_FALSE(afc::design::certify_decay_rate(lambda, 2.1).feasible);
}

TEST(LmiGains, GpRobustFnnDesignWithLmiGainsIsCertified) {
  afc::design::GpRobustFnnSpec spec;
  spec.base.order = 2;
  spec.pole_rate = 3.0;
  spec.gain_design = afc::design::GainDesign::kLmi;
  spec.q = 10.0 * Eigen::Matrix2d::Identity();
  spec.grids = {{-1, 1, 3, 0}, {-1, 1, 3, 0}, {-10, 10, 2, 0}};
  spec.base.radii = Eigen::Vector4d(30, 30, 30, 15);
  const afc::design::GpRobustFnnDesign d = afc::design::design_gp_robust_fnn(spec);
  const Eigen::MatrixXd lambda = afc::runtime::companion_matrix(d.params.kappa);
  EXPECT_LE(spectral_abscissa(lambda), -3.0 * (1.0 - 1e-6));
  const Eigen::MatrixXd residual =
      lambda.transpose() * d.params.lyapunov_p + d.params.lyapunov_p * lambda + spec.q;
  EXPECT_LT(residual.norm() / spec.q.norm(), 1e-13);
  EXPECT_GT(d.certificate.p_min_eigenvalue, 0.0);
}

}  // namespace
