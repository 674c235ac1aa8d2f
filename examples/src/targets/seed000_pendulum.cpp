// Seed 000 (Wang, Leu, Hsu 2001) as a tuning target: Example 2, the inverted pendulum tracking
// (pi/30) sin t under 0.3 sin 10t with the robust FNN and the generalized projection. It wraps the
// existing seed-000 tuner (tuning/gp_robust_fnn_tuning.hpp): the controller section, the tunables
// and their boxes are those of examples/seed000_pendulum/tune.yaml, each case is designed by
// design::design_gp_robust_fnn and simulated the way tuning::evaluate simulates it, so the generic
// engine prices a candidate exactly as `afc tune` does (checked by the tests), and freeze() holds
// the design layer's own certificate.
#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/design/gp_robust_fnn_design.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/tuning/gp_robust_fnn_tuning.hpp"
#include "scenario_set_target.hpp"
#include "targets.hpp"

namespace afc::examples::detail {
namespace {

using tuning::Scale;
using tuning::TunableParameter;

// tune.yaml's controller section: gamma = 10, a double pole at -1 (kappa = (1, 2)), Q = 10 I,
// 5 Gaussians per input over [-pi/6, pi/6]^2 x [-50, 50], theta(0) from seed 2001,
// m_theta = (30, 30, 30, 15), zeta = 2, y_f = 20, b_min = 0.05.
design::GpRobustFnnSpec paper_spec() {
  design::GpRobustFnnSpec spec;
  runtime::GpRobustFnnParams& b = spec.base;
  b.order = 2;
  b.sample_time = 1e-4;
  b.membership_form = runtime::GaussianForm::kUnitExponent;
  b.law = runtime::AdaptationLaw::kGeneralizedProjection;
  b.learning_rate = 10.0;
  b.zeta = 2.0;
  b.radii = Eigen::Vector4d(30.0, 30.0, 30.0, 15.0);
  b.clip_to_outer_radius = true;
  b.switching_gain = 20.0;
  b.boundary_layer = 0.0;
  b.b_hat_floor = 0.05;
  b.b_hat_projection = false;
  b.nominal_point = runtime::NominalPoint::kAffine;
  spec.pole_rate = 1.0;
  spec.q = 10.0 * Eigen::Matrix2d::Identity();
  const double mx = M_PI / 6;
  spec.grids = {{-mx, mx, 5, 0.0}, {-mx, mx, 5, 0.0}, {-50.0, 50.0, 5, 0.0}};
  spec.seed = 2001;
  spec.consequent_low = -2.0;
  spec.consequent_high = 2.0;
  spec.gain_low = 0.8;
  spec.gain_high = 1.0;
  return spec;
}

// tune.yaml's scenario section.
design::Scenario paper_scenario() {
  design::Scenario s;
  s.duration = 10.0;
  s.plant_step = 1e-4;
  s.sample_time = 1e-4;
  s.initial_state = Eigen::Vector2d(M_PI / 30, 0.0);
  s.references = {{design::Signal::Shape::kSine, M_PI / 30, 1.0, 0.0, 0.0}};
  s.disturbances = {{design::Signal::Shape::kSine, 0.3, 10.0, 0.0, 0.0}};
  s.transient = 2.0;
  s.divergence_bound = 100.0;
  return s;
}

// tune.yaml's tunables, in its order (names of tuning::tunable_names()). The pole rate sets kappa
// and, with Q11, P by the Lyapunov equation: every candidate is Hurwitz with P > 0 by
// construction; the rates and gains are positive on log scales.
std::vector<TunableParameter> seed000_parameters() {
  return {{"pole_rate", 0.5, 10.0, Scale::kLog},
          {"switching_gain", 0.5, 40.0, Scale::kLog},
          {"learning_rate", 1.0, 200.0, Scale::kLog},
          {"boundary_layer", 0.0, 0.5, Scale::kLinear},
          {"lyapunov_q11", 1.0, 1000.0, Scale::kLog}};
}

std::shared_ptr<const design::Plant> pendulum(double mass_scale, double length_scale) {
  design::InvertedPendulumParams p{1.0, 0.1, 0.5, 9.8};
  p.cart_mass *= mass_scale;
  p.pole_mass *= mass_scale;
  p.half_length *= length_scale;
  return std::make_shared<design::InvertedPendulum>(p);
}

// Case 0 is tune.yaml's problem; the variations follow (mass_scales as in tune_robust.yaml, the
// pole length, another start and another disturbance). Every case keeps the paper controller's
// max |u| below its case-0 value, so the constraint the benchmark sets is met by the paper itself.
tuning::TuningProblem seed000_problem() {
  tuning::TuningProblem problem;
  problem.plant = pendulum(1.0, 1.0);
  problem.scenario = paper_scenario();
  problem.spec = paper_spec();
  problem.parameters = seed000_parameters();
  auto add = [&](const std::string& name, std::shared_ptr<const design::Plant> plant,
                 design::Scenario s) {
    problem.variations.push_back({name, std::move(plant), std::move(s)});
  };
  add("cart and pole masses x0.8", pendulum(0.8, 1.0), paper_scenario());
  add("cart and pole masses x1.2", pendulum(1.2, 1.0), paper_scenario());
  add("pole half-length x1.2", pendulum(1.0, 1.2), paper_scenario());
  design::Scenario start = paper_scenario();
  start.initial_state = Eigen::Vector2d(-M_PI / 30, 0.0);
  add("x(0) = (-pi/30, 0)", pendulum(1.0, 1.0), start);
  design::Scenario noisy = paper_scenario();
  design::Signal uniform;
  uniform.shape = design::Signal::Shape::kUniform;
  uniform.amplitude = 0.3;
  uniform.seed = 1;
  uniform.hold = 0.01;
  noisy.disturbances = {uniform};
  add("uniform disturbance 0.3 (10 ms hold, seed 1)", pendulum(1.0, 1.0), noisy);
  return problem;
}

std::vector<double> seed000_paper_values(const tuning::TuningProblem& problem) {
  std::vector<double> v;
  for (const TunableParameter& p : problem.parameters)
    v.push_back(tuning::tunable_value(problem.spec, p.name));
  return v;
}

std::vector<TargetCase> seed000_cases(const tuning::TuningProblem& problem) {
  std::vector<TargetCase> cases = {
      {"paper: Ex. 2, r = (pi/30) sin t, d = 0.3 sin 10t, x(0) = (pi/30, 0)", problem.plant,
       problem.scenario}};
  for (const tuning::TuningCase& c : problem.variations)
    cases.push_back({c.name, c.plant, c.scenario});
  return cases;
}

class PendulumTarget final : public ScenarioSetTarget {
 public:
  PendulumTarget() : PendulumTarget(seed000_problem()) {}

 protected:
  tuning::CaseRun simulate_case(const std::vector<double>& values, const TargetCase& c,
                                bool record_trace) const override {
    const design::GpRobustFnnDesign d = design_for(values);
    // As tuning::evaluate: the scenario runs at the design's sample time, the nominal trace is
    // recorded with the simulator's default spacing.
    design::Scenario scenario = c.scenario;
    scenario.sample_time = d.params.sample_time;
    runtime::GpRobustFnnController<double> controller(d.params);
    design::SimulationOptions options;
    options.record_trace = record_trace;
    return case_run(design::simulate(*c.plant, controller, scenario, options), scenario);
  }

  io::FrozenFile freeze_controller(const std::vector<double>& values) const override {
    const design::GpRobustFnnDesign d = design_for(values);
    io::FrozenFile f;
    f.scheme = "gp_robust_fnn";
    f.controller = d.params;
    f.certificate = d.certificate;
    return f;
  }

 private:
  explicit PendulumTarget(const tuning::TuningProblem& problem)
      : ScenarioSetTarget("seed000_pendulum", "gp_robust_fnn", problem.parameters,
                          seed000_paper_values(problem), seed000_cases(problem)),
        spec_(problem.spec),
        parameters_(problem.parameters) {}

  // The spec with `values` in place, designed. A failed design (e.g. a Lyapunov solve that does
  // not certify) is an invalid candidate: std::invalid_argument, as the engine expects.
  design::GpRobustFnnDesign design_for(const std::vector<double>& values) const {
    design::GpRobustFnnSpec spec = spec_;
    for (std::size_t i = 0; i < values.size(); ++i)
      tuning::set_tunable(spec, parameters_[i].name, values[i]);
    try {
      return design::design_gp_robust_fnn(spec);
    } catch (const std::invalid_argument&) {
      throw;
    } catch (const std::exception& e) {
      throw std::invalid_argument(e.what());
    }
  }

  design::GpRobustFnnSpec spec_;
  std::vector<TunableParameter> parameters_;
};

// The cost of tune.yaml (10^4 ISE + 10^-3 mean u^2) without its b_hat-floor constraint: the
// paper's values leave b_hat at its floor in most samples, and a comparison with the paper needs
// the paper's cost to be a price, not a penalty. The same weights price paper and tuned.
tuning::TargetTuning seed000_settings() {
  return example_tuning(1.0e4, 1.0e-3, {global_stage(200), local_stage(80, 0.05)});
}

}  // namespace

TuningExample seed000_pendulum_tuning() {
  return {"seed000_pendulum", "Wang, Leu, Hsu 2001 (seed 000), Example 2",
          "inverted pendulum, robust FNN with the generalized projection (125 rules); tunes the "
          "pole rate, y_f, gamma, the boundary layer and Q11 (tune.yaml's tunables)",
          [] { return std::unique_ptr<tuning::TuningTarget>(new PendulumTarget()); },
          seed000_settings};
}

}  // namespace afc::examples::detail
