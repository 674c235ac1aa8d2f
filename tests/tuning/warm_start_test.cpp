// The identification warm start of the seed-000 tuner (warm_start.hpp): the identified consequents
// solve the ridge normal equations of the logged data, they are a valid theta(0) of the
// controller, and a problem given the design's own theta(0) prices candidates exactly as without.
#include "afc/tuning/warm_start.hpp"

#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/plants/robots.hpp"

namespace afc::tuning {
namespace {

// examples/seed000_pendulum/tune.yaml's controller on a 3 s version of its scenario.
TuningProblem pendulum_problem() {
  TuningProblem p;
  p.plant = std::make_shared<design::InvertedPendulum>(
      design::InvertedPendulumParams{1.0, 0.1, 0.5, 9.8});
  p.scenario.duration = 3.0;
  p.scenario.plant_step = 1e-4;
  p.scenario.sample_time = 1e-4;
  p.scenario.initial_state = Eigen::Vector2d(M_PI / 30, 0.0);
  p.scenario.references = {{design::Signal::Shape::kSine, M_PI / 30, 1.0, 0.0, 0.0}};
  p.scenario.disturbances = {{design::Signal::Shape::kSine, 0.3, 10.0, 0.0, 0.0}};
  p.scenario.transient = 1.0;
  p.scenario.divergence_bound = 100.0;
  design::GpRobustFnnSpec& spec = p.spec;
  spec.base.order = 2;
  spec.base.sample_time = 1e-4;
  spec.base.learning_rate = 10.0;
  spec.base.zeta = 2.0;
  spec.base.radii = Eigen::Vector4d(30, 30, 30, 15);
  spec.base.switching_gain = 20.0;
  spec.base.b_hat_floor = 0.05;
  spec.pole_rate = 1.0;
  spec.q = 10.0 * Eigen::Matrix2d::Identity();
  const double mx = M_PI / 6;
  spec.grids = {{-mx, mx, 5, 0.0}, {-mx, mx, 5, 0.0}, {-50, 50, 5, 0.0}};
  spec.seed = 2001;
  p.parameters = {{"pole_rate", 0.5, 10.0, Scale::kLog}};
  p.weights.ise = 1.0e4;
  p.weights.effort = 1.0e-3;
  return p;
}

// || (Phi^T Phi + lambda I) theta - Phi^T y || / || Phi^T y ||.
double normal_equation_residual(const Eigen::SparseMatrix<double>& phi, const Eigen::VectorXd& y,
                                const Eigen::VectorXd& theta, double lambda) {
  const Eigen::VectorXd rhs = phi.transpose() * y;
  const Eigen::VectorXd lhs = phi.transpose() * (phi * theta) + lambda * theta;
  return (lhs - rhs).norm() / rhs.norm();
}

TEST(WarmStart, IdentifiedConsequentsSolveTheNormalEquationsOfTheLoggedData) {
  const TuningProblem problem = pendulum_problem();
  const ConsequentWarmStart w = identify_consequent_warm_start(problem, 1e-6, 10);
  // 3 s at 1e-4 s, every 10th sample logged (and the last).
  EXPECT_GE(w.firing.rows(), 3000);
  EXPECT_EQ(w.firing.cols(), 125);
  EXPECT_EQ(w.f_fit.consequents.rows(), 125);
  EXPECT_EQ(w.f_fit.consequents.cols(), 1);
  EXPECT_LT(normal_equation_residual(w.firing, w.f_targets, w.f_fit.consequents.col(0), 1e-6),
            1e-10);
  EXPECT_LT(normal_equation_residual(w.firing, w.g_targets, w.g_fit.consequents.col(0), 1e-6),
            1e-10);
  // The fitted model reproduces f and g along the run (the trajectory stays near the origin,
  // where both are smooth): the relative misfit is small.
  EXPECT_LT(w.f_fit.residual_norm, 0.05 * w.f_targets.norm());
  EXPECT_LT(w.g_fit.residual_norm, 0.05 * w.g_targets.norm());
  // A valid theta(0): the blocks lie in their balls, the rest is the design's.
  const design::GpRobustFnnDesign d = design::design_gp_robust_fnn(problem.spec);
  ASSERT_EQ(w.consequents.rows(), d.params.initial_consequents.rows());
  ASSERT_EQ(w.consequents.cols(), 4);
  EXPECT_EQ(w.consequents.col(1), d.params.initial_consequents.col(1));
  EXPECT_EQ(w.consequents.col(2), d.params.initial_consequents.col(2));
  for (int k = 0; k < 4; ++k)
    EXPECT_LE(w.consequents.col(k).norm(), d.params.radii[k] * (1.0 + 1e-12)) << "block " << k;
  if (!w.f_scaled) {
    EXPECT_EQ(w.consequents.col(0), w.f_fit.consequents.col(0));
  }
  if (!w.g_scaled) {
    EXPECT_EQ(w.consequents.col(3), w.g_fit.consequents.col(0));
  }
  TuningProblem warmed = problem;
  warmed.initial_consequents = w.consequents;
  const Evaluation e = evaluate(warmed, {1.0});
  ASSERT_TRUE(e.valid) << e.failure;
  EXPECT_EQ(e.design.params.initial_consequents, w.consequents);
}

TEST(WarmStart, TheDesignsOwnConsequentsPriceCandidatesAsWithout) {
  const TuningProblem problem = pendulum_problem();
  TuningProblem same = problem;
  same.initial_consequents = design::design_gp_robust_fnn(problem.spec).params.initial_consequents;
  EXPECT_EQ(evaluate(same, {2.0}).cost, evaluate(problem, {2.0}).cost);
  // Consequents of the wrong shape make every candidate invalid (a priced refusal).
  same.initial_consequents = Eigen::MatrixXd::Zero(3, 4);
  EXPECT_FALSE(evaluate(same, {2.0}).valid);
}

TEST(WarmStart, NeedsASisoCompanionPlantWithTheAffineNominalPoint) {
  TuningProblem problem = pendulum_problem();
  problem.spec.base.nominal_point = runtime::NominalPoint::kPreviousSample;
  EXPECT_THROW(identify_consequent_warm_start(problem), std::invalid_argument);
  problem = pendulum_problem();
  problem.plant = std::make_shared<design::PlanarArm>(design::PlanarArmParams::seed001());
  EXPECT_THROW(identify_consequent_warm_start(problem), std::invalid_argument);
}

}  // namespace
}  // namespace afc::tuning
