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
#include "scenario_set_target.hpp"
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

std::vector<TargetCase> arm_cases() {
  using design::PlanarArm;
  const design::PlanarArmParams nominal = design::PlanarArmParams::seed004();
  std::vector<TargetCase> cases;
  cases.push_back(make_case<PlanarArm>(
      "paper: Sec. IV-B, u_M = 150, y_d = sin t, q(0) = (0.5, 0.25)", nominal, paper_scenario()));
  design::PlanarArmParams heavy = nominal, light = nominal;
  heavy.me *= 1.2;
  light.me *= 0.8;
  cases.push_back(make_case<PlanarArm>("end-effector mass m_e x1.2", heavy, paper_scenario()));
  cases.push_back(make_case<PlanarArm>("end-effector mass m_e x0.8", light, paper_scenario()));
  cases.push_back(make_case<PlanarArm>("l_ce = 0.6 (Slotine and Li's arm)",
                                       design::PlanarArmParams::seed001(), paper_scenario()));
  design::Scenario start = paper_scenario();
  start.initial_state = Eigen::Vector4d(-0.5, 0, -0.25, 0);
  cases.push_back(make_case<PlanarArm>("q(0) = (-0.5, -0.25)", nominal, start));
  design::Scenario shaken = paper_scenario();
  const design::Signal shake{design::Signal::Shape::kSine, 2.0, 3.0, 0.0, 0.0};
  shaken.disturbances = {shake, shake};
  cases.push_back(
      make_case<PlanarArm>("torque disturbance 2 sin 3t on both joints", nominal, shaken));
  return cases;
}

std::vector<double> seed004_paper_values() {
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

/// The paper's controller (seed004_params(150)) with `v` in place.
runtime::MimoRegularisedFuzzyParams seed004_controller(const std::vector<double>& v) {
  const std::vector<TunableParameter> names = seed004_parameters();
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!(v[i] > 0.0))
      throw std::invalid_argument(names[i].name + ": must be > 0");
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

// ISE of both joints plus a small effort weight (10^-3 mean |u|^2, about 7 % of the paper's cost):
// with u_M = 150 every candidate's peak |u| is at the bound, so the effort term is what prices the
// paper's near bang-bang input (rms u = 146). A global stage (CRS2) over the box, then a BOBYQA
// polish from its best point.
tuning::TargetTuning seed004_settings() {
  return example_tuning(1.0e4, 1.0e-3, {global_stage(250), local_stage(80, 0.05)});
}

}  // namespace

TuningExample seed004_two_link_robot_tuning() {
  return {"seed004_two_link_robot", "Song, Fang, Liu, Lu 2020 (seed 004), Section IV-B, u_M = 150",
          "two-link robot, regularised-inverse adaptive fuzzy control with the tanh input bound "
          "u_M = 150 (81 rules); tunes lambda, K_0, eta_f, eta_g, eta_0, eps_0, epsbar and the "
          "membership widths",
          [] {
            return std::unique_ptr<tuning::TuningTarget>(
                new SchemeTarget<runtime::MimoRegularisedFuzzyController<double>,
                                 runtime::MimoRegularisedFuzzyParams>(
                    "seed004_two_link_robot", "mimo_regularised_fuzzy", seed004_parameters(),
                    seed004_paper_values(), arm_cases(), seed004_controller,
                    /*trace_every=*/20));  // the reproduction's 2 ms rows
          },
          seed004_settings};
}

}  // namespace afc::examples::detail
