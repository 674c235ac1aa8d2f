// The gradient-based back ends of the seed-000 tuner (ipopt with AD gradients, ipopt with finite
// differences, Levenberg-Marquardt on the error series) run end to end on a smooth configuration
// and never end worse than where they started (tune() keeps the start when nothing beats it;
// here each must strictly improve on the quick configuration's start).
#include <gtest/gtest.h>

#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/tuning/gp_robust_fnn_tuning.hpp"

namespace {

afc::tuning::TuningProblem smooth_problem(const std::string& algorithm) {
  using namespace afc;
  tuning::TuningProblem p;
  p.plant = std::make_shared<design::InvertedPendulum>(design::InvertedPendulumParams{});
  p.scenario.duration = 1.0;
  p.scenario.plant_step = 1e-4;
  p.scenario.initial_state = Eigen::Vector2d(0.1, 0.0);
  p.scenario.references = {design::Signal{design::Signal::Shape::kSine, 0.1, 1.0, 0.0, 0.0}};
  design::GpRobustFnnSpec& s = p.spec;
  s.base.order = 2;
  s.base.sample_time = 1e-3;
  s.base.radii = Eigen::Vector4d(30, 30, 30, 15);
  s.base.boundary_layer = 2.0;  // smooth switching term: the pathwise gradient exists
  s.base.switching_gain = 5.0;
  s.base.learning_rate = 5.0;
  s.pole_rate = 2.0;
  s.q = 10.0 * Eigen::Matrix2d::Identity();
  s.grids = {{-0.5, 0.5, 3, 0}, {-1, 1, 3, 0}, {-10, 10, 2, 0}};
  p.parameters = {{"pole_rate", 0.5, 20.0, tuning::Scale::kLog},
                  {"learning_rate", 0.5, 50.0, tuning::Scale::kLog}};
  p.weights.ise = 1e3;
  p.search.algorithm = algorithm;
  p.search.max_evaluations = 40;
  return p;
}

TEST(GradientBackends, EachImprovesOnTheStart) {
  for (const char* algorithm : {"ipopt", "ipopt_fd", "ceres_lm"}) {
    const afc::tuning::TuningProblem problem = smooth_problem(algorithm);
    ASSERT_TRUE(afc::tuning::is_tuning_algorithm(algorithm));
    const afc::tuning::TuningOutcome o = afc::tuning::tune(problem);
    EXPECT_LT(o.best.cost, o.initial.cost) << algorithm << ": " << o.search.stop_reason;
    EXPECT_GT(o.search.evaluations, 0) << algorithm;
  }
  EXPECT_FALSE(afc::tuning::is_tuning_algorithm("LD_LBFGS"));
}

}  // namespace
