// Seed 004 (Song, Fang, Liu, Lu 2020) as a tuning target: Section 5, the two-link robot tracking
// y_d = sin t on both joints with the regularised inverse, the adaptive delta term and the tanh
// input bound u_M = 150 (Section IV-B, Figs. 4-5). Case 0 is the reproduction
// seed004_two_link_robot's "u_M = 150" run (examples/src/seed004.cpp): seed004_params(150),
// q(0) = (0.5, 0.25), T_s = h = 1e-4 s, 10 s.
//
// Why u_M = 150: bounded inputs are the paper's contribution (its title; (36) is what it adds to
// the unbounded law of its ref. [13]), and an actuator bound makes "the same or lower max |u|" a
// property of every candidate rather than a trade-off the tuner could buy tracking with. Of the
// three bounds 150 is the one with the paper's other parameters unchanged in the least saturated
// loop. u_M itself is not tuned (it is the actuator's).
#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/design/plants/robots.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "targets.hpp"

namespace afc::examples::detail {
namespace {

using tuning::Scale;
using tuning::TunableParameter;

constexpr double kInputBound = 150.0;

// Every candidate is a valid controller with its certificate (lambda_i > 0 and k0_i > 0 make
// s_i = e_i' + lambda_i e_i and s' = -K_0 s stable): all tunables are positive on log scales.
enum Index {
  kLambda,      // lambda_1 = lambda_2 (paper: 25)
  kK0,          // k0_1 = k0_2 (paper: 15)
  kEtaF,        // eta_f (paper: 0.5)
  kEtaG,        // eta_g (paper: 0.5)
  kEta0,        // eta_0 of the delta law (paper: 0.2, specs B.10 item 2)
  kEps0,        // eps_0 of the regularised inverse (paper: 1e-3)
  kEpsBar,      // every entry of epsbar_f and epsbar_g (paper: 0.2)
  kWidthScale,  // multiplies the membership widths (paper: 0.6)
  kCount
};

std::vector<TunableParameter> seed004_parameters() {
  std::vector<TunableParameter> p(kCount);
  p[kLambda] = {"lambda", 2.0, 100.0, Scale::kLog};
  p[kK0] = {"k0", 1.0, 100.0, Scale::kLog};
  p[kEtaF] = {"eta_f", 0.01, 50.0, Scale::kLog};
  p[kEtaG] = {"eta_g", 0.01, 50.0, Scale::kLog};
  p[kEta0] = {"eta_0", 1e-3, 10.0, Scale::kLog};
  p[kEps0] = {"eps_0", 1e-5, 1.0, Scale::kLog};
  p[kEpsBar] = {"epsbar", 0.01, 2.0, Scale::kLog};
  p[kWidthScale] = {"width_scale", 0.3, 3.0, Scale::kLog};
  return p;
}

struct ArmCase {
  std::string name;
  design::PlanarArmParams arm;
  design::Scenario scenario;
};

// The reproduction's paper_scenario().
design::Scenario paper_scenario() {
  design::Scenario s;
  s.duration = 10.0;
  s.plant_step = 1e-4;
  s.sample_time = 1e-4;
  s.initial_state = Eigen::Vector4d(0.5, 0, 0.25, 0);
  const design::Signal sine{design::Signal::Shape::kSine, 1.0, 1.0, 0.0, 0.0};
  s.references = {sine, sine};
  s.transient = 5.0;
  return s;
}

std::vector<ArmCase> arm_cases() {
  const design::PlanarArmParams nominal = design::PlanarArmParams::seed004();
  std::vector<ArmCase> cases;
  cases.push_back(
      {"paper: Sec. IV-B, u_M = 150, y_d = sin t, q(0) = (0.5, 0.25)", nominal, paper_scenario()});
  design::PlanarArmParams heavy = nominal, light = nominal;
  heavy.me *= 1.2;
  light.me *= 0.8;
  cases.push_back({"end-effector mass m_e x1.2", heavy, paper_scenario()});
  cases.push_back({"end-effector mass m_e x0.8", light, paper_scenario()});
  cases.push_back(
      {"l_ce = 0.6 (Slotine and Li's arm)", design::PlanarArmParams::seed001(), paper_scenario()});
  ArmCase start{"q(0) = (-0.5, -0.25)", nominal, paper_scenario()};
  start.scenario.initial_state = Eigen::Vector4d(-0.5, 0, -0.25, 0);
  cases.push_back(start);
  ArmCase shaken{"torque disturbance 2 sin 3t on both joints", nominal, paper_scenario()};
  const design::Signal shake{design::Signal::Shape::kSine, 2.0, 3.0, 0.0, 0.0};
  shaken.scenario.disturbances = {shake, shake};
  cases.push_back(shaken);
  return cases;
}

class ArmTarget final : public tuning::TuningTarget {
 public:
  ArmTarget() : cases_(arm_cases()) {
    for (const ArmCase& c : cases_)
      plants_.emplace_back(c.arm);
  }

  std::string name() const override { return "seed004_two_link_robot"; }
  std::string scheme() const override { return "mimo_regularised_fuzzy"; }
  std::vector<TunableParameter> parameters() const override { return seed004_parameters(); }
  std::vector<double> initial_values() const override {
    std::vector<double> v(kCount);
    v[kLambda] = 25.0;
    v[kK0] = 15.0;
    v[kEtaF] = 0.5;
    v[kEtaG] = 0.5;
    v[kEta0] = 0.2;
    v[kEps0] = 1e-3;
    v[kEpsBar] = 0.2;
    v[kWidthScale] = 1.0;
    return v;
  }
  std::vector<std::string> case_names() const override {
    std::vector<std::string> names;
    for (const ArmCase& c : cases_)
      names.push_back(c.name);
    return names;
  }

  tuning::CaseRun run_case(const std::vector<double>& values, std::size_t k,
                           bool record_trace) const override {
    if (k >= cases_.size())
      throw std::invalid_argument("case: index out of range");
    runtime::MimoRegularisedFuzzyController<double> controller(controller_params(values));
    design::SimulationOptions o;
    o.record_trace = record_trace;
    o.trace_every = 20;  // the reproduction's 2 ms rows
    design::SimulationResult r = design::simulate(plants_[k], controller, cases_[k].scenario, o);
    tuning::CaseRun run;
    run.metrics = std::move(r.metrics);
    run.trace = std::move(r.trace);
    run.duration = cases_[k].scenario.duration;
    run.sample_time = cases_[k].scenario.sample_time;
    return run;
  }

  io::FrozenFile freeze(const std::vector<double>& values) const override {
    io::FrozenFile f = io::freeze(controller_params(values));
    f.provenance["tuning_target"] = name();
    return f;
  }

  /// The paper's controller (seed004_params(150)) with `values` in place.
  static runtime::MimoRegularisedFuzzyParams controller_params(const std::vector<double>& v) {
    if (v.size() != kCount)
      throw std::invalid_argument("values: expected " + std::to_string(kCount) + " entries");
    const std::vector<TunableParameter> names = seed004_parameters();
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i]) || !(v[i] > 0.0))
        throw std::invalid_argument(names[i].name + ": must be finite and > 0");
    }
    runtime::MimoRegularisedFuzzyParams p = seed004_params(kInputBound);
    p.lambda.setConstant(v[kLambda]);
    p.k0.setConstant(v[kK0]);
    p.eta_f = v[kEtaF];
    p.eta_g = v[kEtaG];
    p.eta_0 = v[kEta0];
    p.eps0 = v[kEps0];
    p.epsbar_f.setConstant(v[kEpsBar]);
    p.epsbar_g.setConstant(v[kEpsBar]);
    for (runtime::InputPartition& part : p.partitions) {
      for (double& w : part.widths)
        w *= v[kWidthScale];
    }
    runtime::MimoRegularisedFuzzyController<double>::validate(p);
    return p;
  }

 private:
  std::vector<ArmCase> cases_;
  std::vector<design::PlanarArm> plants_;
};

// ISE of both joints plus a small effort weight (10^-3 mean |u|^2, about 7 % of the paper's cost):
// with u_M = 150 every candidate's peak |u| is at the bound, so the effort term is what prices the
// paper's near bang-bang input (rms u = 146). A global stage (CRS2) over the box, then a BOBYQA
// polish from its best point.
tuning::TargetTuning seed004_settings() {
  tuning::TargetTuning t;
  t.weights.ise = 1.0e4;
  t.weights.effort = 1.0e-3;
  t.aggregation = tuning::Aggregation::kMean;
  t.threads = 2;
  tuning::SearchOptions global;
  global.algorithm = "GN_CRS2_LM";
  global.max_evaluations = 250;
  global.seed = 1;
  tuning::SearchOptions polish;
  polish.algorithm = "LN_BOBYQA";
  polish.max_evaluations = 80;
  polish.initial_step = 0.05;
  t.stages = {global, polish};
  return t;
}

}  // namespace

TuningExample seed004_two_link_robot_tuning() {
  return {"seed004_two_link_robot", "Song, Fang, Liu, Lu 2020 (seed 004), Section IV-B, u_M = 150",
          "two-link robot, regularised-inverse adaptive fuzzy control with the tanh input bound "
          "u_M = 150 (81 rules); tunes lambda, K_0, eta_f, eta_g, eta_0, eps_0, epsbar and the "
          "membership widths",
          [] { return std::unique_ptr<tuning::TuningTarget>(new ArmTarget()); }, seed004_settings};
}

}  // namespace afc::examples::detail
