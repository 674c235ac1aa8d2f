// Seed 001 (Mohammadzadeh & Hashemzadeh 2015) as a tuning target. The main example is Example 2,
// the two-link arm tracking sin t: it is the paper's MIMO showcase (Figs. 7-9), the one that
// exercises every block of the scheme (both f and g estimated by ST2FNNs, the observer, the
// adaptive compensator with its E_g |u| term) and the one Table 1 compares type-1 against type-2
// on. Example 1 knows g and Example 3 is a variation of the same structure.
//
// Case 0 is the reproduction seed001_two_link_robot's first run (examples/src/seed001.cpp):
// seed001_example2_params() with the robust compensator, x(0) = 0, r = sin t on both links,
// T = 1 ms, 10 s.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/design/lyapunov.hpp"
#include "afc/design/placement.hpp"
#include "afc/design/plants/robots.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "targets.hpp"

namespace afc::examples::detail {
namespace {

using tuning::Scale;
using tuning::TunableParameter;

// Every candidate is a valid controller: the gains come from double real poles, so A_c and A_o are
// Hurwitz for every point of the box, and P_c, P_o are the Lyapunov solutions for Q_c = Q_o = I
// (the certificate the paper prints, eq. (57)). Rates and widths are positive on log scales and
// the wide width is the narrow one times a ratio >= 1, so the interval sets stay ordered.
enum Index {
  kControllerPole,  // K_c = [a^2, 2a]: s^2 + 2a s + a^2 (paper: a = 13)
  kObserverPole,    // K_o = [2b, b^2] (paper: b = 40)
  kGammaF,          // gamma_f (paper 10)
  kGammaG,          // gamma_g (paper 10)
  kGammaBounds,     // gamma_Ef = gamma_Eg = gamma_d of the compensator (34), (45) (paper 0.1)
  kNarrowWidth,     // narrow width of the 2-D interval sets (paper 0.4)
  kWidthRatio,      // wide / narrow (paper 0.8 / 0.4 = 2)
  // Boundary layer of the compensator's switching term: sgn(s) -> tanh(s / layer). The paper's
  // Ex. 2 uses sgn (layer 0); its chattering makes max |u| a matter of rounding (a 1e-7 change of
  // a width moves it by 30 %), a layer of ~1e-3 (s is of order 1e-3 here) removes that.
  kSmoothing,
  kCount
};

std::vector<TunableParameter> seed001_parameters() {
  std::vector<TunableParameter> p(kCount);
  p[kControllerPole] = {"controller_pole", 4.0, 60.0, Scale::kLog};
  p[kObserverPole] = {"observer_pole", 10.0, 300.0, Scale::kLog};
  p[kGammaF] = {"gamma_f", 0.1, 1000.0, Scale::kLog};
  p[kGammaG] = {"gamma_g", 0.1, 1e4, Scale::kLog};
  p[kGammaBounds] = {"gamma_bounds", 1e-4, 10.0, Scale::kLog};
  p[kNarrowWidth] = {"narrow_width", 0.1, 2.0, Scale::kLog};
  p[kWidthRatio] = {"width_ratio", 1.0, 4.0, Scale::kLinear};
  p[kSmoothing] = {"compensator_layer", 0.0, 0.05, Scale::kLinear};
  return p;
}

Eigen::MatrixXd identity2() {
  return Eigen::MatrixXd::Identity(2, 2);
}

struct ArmCase {
  std::string name;
  design::PlanarArmParams arm;
  design::Scenario scenario;
};

design::Scenario paper_scenario() {
  design::Scenario s;
  s.duration = 10.0;
  s.plant_step = 1e-3;
  s.sample_time = 1e-3;
  s.initial_state = Eigen::Vector4d::Zero();
  const design::Signal sine{design::Signal::Shape::kSine, 1.0, 1.0, 0.0, 0.0};
  s.references = {sine, sine};
  s.transient = 5.0;
  return s;
}

// Uniform disturbances on both links' accelerations (the paper's Ex. 2 has none; the set asks for
// robustness to them), a fresh draw every 10 ms.
std::vector<design::Signal> disturbances(std::uint64_t seed, double amplitude) {
  std::vector<design::Signal> d(2);
  for (std::size_t i = 0; i < 2; ++i) {
    d[i].shape = design::Signal::Shape::kUniform;
    d[i].amplitude = amplitude;
    d[i].seed = seed + i;
    d[i].hold = 1e-2;
  }
  return d;
}

std::vector<ArmCase> arm_cases() {
  const design::PlanarArmParams nominal = design::PlanarArmParams::seed001();
  std::vector<ArmCase> cases;
  cases.push_back({"paper: Ex. 2, r = sin t, x(0) = 0", nominal, paper_scenario()});
  design::PlanarArmParams heavy = nominal, light = nominal, longer = nominal;
  heavy.me *= 1.2;
  heavy.m1 *= 1.2;
  light.me *= 0.8;
  light.m1 *= 0.8;
  longer.l1 *= 1.2;
  longer.lce *= 1.2;
  cases.push_back({"masses +20 %", heavy, paper_scenario()});
  cases.push_back({"masses -20 %", light, paper_scenario()});
  cases.push_back({"lengths l1, lce +20 %", longer, paper_scenario()});
  ArmCase offset{"x(0) = (0.3, 0, -0.3, 0)", nominal, paper_scenario()};
  offset.scenario.initial_state = Eigen::Vector4d(0.3, 0.0, -0.3, 0.0);
  cases.push_back(offset);
  for (std::uint64_t seed : {11u, 21u}) {
    ArmCase noisy{"uniform disturbance +-0.5, seed " + std::to_string(seed), nominal,
                  paper_scenario()};
    noisy.scenario.disturbances = disturbances(seed, 0.5);
    cases.push_back(noisy);
  }
  return cases;
}

class TwoLinkRobotTarget final : public tuning::TuningTarget {
 public:
  TwoLinkRobotTarget() : cases_(arm_cases()) {
    for (const ArmCase& c : cases_)
      plants_.emplace_back(c.arm);
  }

  std::string name() const override { return "seed001_two_link_robot"; }
  std::string scheme() const override { return "observer_it2_fnn"; }
  std::vector<TunableParameter> parameters() const override { return seed001_parameters(); }
  std::vector<double> initial_values() const override {
    std::vector<double> v(kCount);
    v[kControllerPole] = 13.0;
    v[kObserverPole] = 40.0;
    v[kGammaF] = 10.0;
    v[kGammaG] = 10.0;
    v[kGammaBounds] = 0.1;
    v[kNarrowWidth] = 0.4;
    v[kWidthRatio] = 2.0;
    v[kSmoothing] = 0.0;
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
    runtime::ObserverIt2FnnController<double> controller(controller_params(values));
    design::SimulationOptions o;
    o.record_trace = record_trace;
    o.trace_every = 10;
    design::SimulationResult r = design::simulate(plants_[k], controller, cases_[k].scenario, o);
    tuning::CaseRun run;
    run.metrics = std::move(r.metrics);
    run.trace = std::move(r.trace);
    run.duration = cases_[k].scenario.duration;
    run.sample_time = cases_[k].scenario.sample_time;
    return run;
  }

  io::FrozenFile freeze(const std::vector<double>& values) const override {
    io::FrozenFile f = io::freeze(controller_params(values), identity2(), identity2());
    f.provenance["tuning_target"] = name();
    return f;
  }

  /// The paper's controller (seed001_example2_params) with the tunables of `values` in place.
  static runtime::ObserverIt2FnnParams controller_params(const std::vector<double>& v) {
    if (v.size() != kCount)
      throw std::invalid_argument("values: expected " + std::to_string(kCount) + " entries");
    for (double x : v) {
      if (!std::isfinite(x))
        throw std::invalid_argument("values: must be finite");
    }
    const double narrow = v[kNarrowWidth], wide = v[kNarrowWidth] * v[kWidthRatio];
    if (!(narrow > 0.0) || !(v[kWidthRatio] >= 1.0))
      throw std::invalid_argument("narrow_width: needs narrow > 0 and width_ratio >= 1");
    if (!(v[kControllerPole] > 0.0) || !(v[kObserverPole] > 0.0))
      throw std::invalid_argument("controller_pole: pole rates must be > 0");
    runtime::ObserverIt2FnnParams p = seed001_example2_params(3, narrow, wide);
    p.kc = design::companion_gains_repeated_pole(2, v[kControllerPole]);
    p.ko = design::companion_gains_repeated_pole(2, v[kObserverPole]).reverse();
    p.gamma_f = v[kGammaF];
    p.gamma_g = v[kGammaG];
    p.gamma_ef = p.gamma_eg = p.gamma_d = v[kGammaBounds];
    if (!(v[kSmoothing] >= 0.0))
      throw std::invalid_argument("compensator_layer: must be >= 0");
    p.smoothing = v[kSmoothing];
    solve_certificate(p);
    return p;
  }

 private:
  // P_c, P_o for Q_c = Q_o = I, as seed001_lyapunov does for the paper's gains.
  static void solve_certificate(runtime::ObserverIt2FnnParams& p) {
    Eigen::MatrixXd ac = Eigen::MatrixXd::Zero(2, 2), ao = Eigen::MatrixXd::Zero(2, 2);
    ac(0, 1) = ao(0, 1) = 1.0;
    ac.row(1) = -p.kc.transpose();
    ao.col(0) = -p.ko;
    const design::LyapunovResult pc = design::solve_continuous_lyapunov(ac, identity2());
    const design::LyapunovResult po = design::solve_continuous_lyapunov(ao, identity2());
    if (!pc.ok() || !po.ok())
      throw std::invalid_argument("controller: Lyapunov solve failed: " + pc.reason + po.reason);
    p.pc = pc.x;
    p.po = po.x;
  }

  std::vector<ArmCase> cases_;
  std::vector<design::PlanarArm> plants_;
};

tuning::TargetTuning seed001_settings() {
  tuning::TargetTuning t;
  t.weights.ise = 1.0;
  t.weights.effort = 0.0;
  t.aggregation = tuning::Aggregation::kMean;
  t.threads = 2;
  tuning::SearchOptions global;
  global.algorithm = "GN_CRS2_LM";
  global.max_evaluations = 300;
  global.seed = 1;
  tuning::SearchOptions polish;
  polish.algorithm = "LN_BOBYQA";
  polish.max_evaluations = 120;
  polish.initial_step = 0.05;
  t.stages = {global, polish};
  return t;
}

}  // namespace

TuningExample seed001_two_link_robot_tuning() {
  return {"seed001_two_link_robot", "Mohammadzadeh & Hashemzadeh 2015 (seed 001), Example 2",
          "two-link arm, observer + ST2FNN estimates of f and g + robust compensator; tunes the "
          "controller and observer pole rates, the learning rates, the interval-set widths and the "
          "compensator's boundary layer",
          [] { return std::unique_ptr<tuning::TuningTarget>(new TwoLinkRobotTarget()); },
          seed001_settings};
}

}  // namespace afc::examples::detail
