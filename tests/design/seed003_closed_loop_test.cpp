// Seed 003 on the gyroscope surrogate with the delayed-state torque: the H-infinity loop's
// spectrum, and the paper's claim that a smaller rho gives a smaller steady-state error.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "afc/design/lyapunov.hpp"
#include "afc/design/plants/gyroscope.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "afc/runtime/schemes/hinf_tracking.hpp"

namespace afc::design {
namespace {

Eigen::Matrix3d lambda_c5() {
  return (Eigen::Matrix3d() << -15, -75, -125, 1, 0, 0, 0, 1, 0).finished();
}

// specs seed-003 3.5: with vartheta_hat = 0 the error matrix is Lambda_c5 - K e_1 (B^T P_c5).
TEST(Seed003HInfinity, ClosedLoopSpectrum) {
  const LyapunovResult pc5 = solve_continuous_lyapunov(lambda_c5(), Eigen::Matrix3d::Identity());
  ASSERT_TRUE(pc5.ok());
  const Eigen::RowVector3d bt_p = Eigen::RowVector3d(1, 0, 1) * pc5.x;
  EXPECT_LT((bt_p - Eigen::RowVector3d(0.04206, 4.8884, 9.1665)).cwiseAbs().maxCoeff(), 5e-5);
  for (auto [rho, re0, re1, im1] :
       {std::tuple{0.5, -2.622, -6.273, 4.723}, std::tuple{0.1, -1.966, -8.620, 21.346}}) {
    const Eigen::Matrix3d closed =
        lambda_c5() - (1.0 / (rho * rho)) * Eigen::Vector3d(1, 0, 0) * bt_p;
    const Eigen::Vector3cd eig = Eigen::EigenSolver<Eigen::Matrix3d>(closed).eigenvalues();
    double real_root = 0, pair_re = 0, pair_im = 0;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(eig[i].imag()) < 1e-9) {
        real_root = eig[i].real();
      } else {
        pair_re = eig[i].real(), pair_im = std::abs(eig[i].imag());
      }
    }
    EXPECT_NEAR(real_root, re0, 5e-3) << rho;
    EXPECT_NEAR(pair_re, re1, 5e-3) << rho;
    EXPECT_NEAR(pair_im, im1, 5e-3) << rho;
  }
}

double steady_psi_error(double rho, runtime::FuzzyNeuralPart fuzzy_neural = {},
                        double sample_time = 1e-4) {
  const GyroscopeSurrogate plant({});
  runtime::HInfinityTrackingParams p;
  p.rho = rho;
  p.fuzzy_neural = fuzzy_neural;
  p.sample_time = sample_time;
  const LyapunovResult pc5 = solve_continuous_lyapunov(lambda_c5(), Eigen::Matrix3d::Identity());
  p.bt_p = (Eigen::RowVector3d(1, 0, 1) * pc5.x).transpose();
  runtime::HInfinityTrackingController controller(p);
  Scenario s;
  s.duration = 5.0;
  s.plant_step = 1e-4;
  s.sample_time = sample_time;
  s.initial_state = Eigen::Vector3d::Zero();
  s.references = {Signal{Signal::Shape::kConstant, 0.0, 1.0, 0.0, 125.0}};  // r_m = 125
  s.disturbances = {Signal{Signal::Shape::kSine, 2.0, 1.0, 0.0, 0.0}};      // w = 2 sin t
  EXPECT_EQ(s.validate(plant), "");
  SimulationOptions o;
  o.record_trace = true;
  o.trace_every = 100;
  const SimulationResult r = simulate(plant, controller, s, o);
  EXPECT_FALSE(r.metrics.diverged);
  double worst = 0.0;
  for (const auto& row : r.trace.rows) {
    const double t = row[0];
    if (t < 3.0)
      continue;
    const double psi_m = 1.0 - std::exp(-5 * t) * (1 + 5 * t + 12.5 * t * t);  // specs 1.4
    worst = std::max(worst, std::abs(row[3] - psi_m));
  }
  return worst;
}

TEST(Seed003HInfinity, SmallerRhoGivesSmallerSteadyStateError) {
  const double coarse = steady_psi_error(0.5), tight = steady_psi_error(0.1);
  std::printf("max |psi - psi_m| on [3, 5] s: rho = 0.5: %.3e, rho = 0.1: %.3e\n", coarse, tight);
  EXPECT_LT(tight, coarse);
  EXPECT_LT(coarse, 0.05);
}

// The paper: with the FN part the maximum steady-state error falls from 4.1 % to 1.8 % (rho = 0.5)
// and from 2.15 % to 0.86 % (rho = 0.1). On the surrogate with the example's values (c_hat(0) = 10,
// so W c_hat starts as 10 (theta' + theta + psi)) afc measures the opposite: about 5x larger
// errors with the FN part for both laws within the 5 s horizon (docs/reproductions.md). The test
// asserts what holds: the loop stays bounded and the error stays within 10 %. T_s = 1 ms keeps the
// 375 x 375 P1 update affordable (the exact rank-one update has no step-size limit).
TEST(Seed003HInfinity, FuzzyNeuralPartStaysBoundedForBothLaws) {
  for (auto law : {runtime::FuzzyNeuralLaw::kComposite, runtime::FuzzyNeuralLaw::kGradient}) {
    for (double rho : {0.5, 0.1}) {
      const double with_fn = steady_psi_error(rho, examples::seed003_fuzzy_neural(law), 1e-3);
      const double without = steady_psi_error(rho, {}, 1e-3);
      std::printf(
          "law %d, rho %.1f, T_s = 1 ms: max |psi - psi_m| on [3, 5] s with FN = %.3e, "
          "without = %.3e\n",
          static_cast<int>(law), rho, with_fn, without);
      EXPECT_LT(with_fn, 0.1);
    }
  }
}

}  // namespace
}  // namespace afc::design
