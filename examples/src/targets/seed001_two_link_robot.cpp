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
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/design/lyapunov.hpp"
#include "afc/design/placement.hpp"
#include "afc/design/plants/robots.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "scenario_set_target.hpp"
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

std::vector<TargetCase> arm_cases() {
  using design::PlanarArm;
  const design::PlanarArmParams nominal = design::PlanarArmParams::seed001();
  std::vector<TargetCase> cases;
  cases.push_back(
      make_case<PlanarArm>("paper: Ex. 2, r = sin t, x(0) = 0", nominal, paper_scenario()));
  design::PlanarArmParams heavy = nominal, light = nominal, longer = nominal;
  heavy.me *= 1.2;
  heavy.m1 *= 1.2;
  light.me *= 0.8;
  light.m1 *= 0.8;
  longer.l1 *= 1.2;
  longer.lce *= 1.2;
  cases.push_back(make_case<PlanarArm>("masses +20 %", heavy, paper_scenario()));
  cases.push_back(make_case<PlanarArm>("masses -20 %", light, paper_scenario()));
  cases.push_back(make_case<PlanarArm>("lengths l1, lce +20 %", longer, paper_scenario()));
  design::Scenario offset = paper_scenario();
  offset.initial_state = Eigen::Vector4d(0.3, 0.0, -0.3, 0.0);
  cases.push_back(make_case<PlanarArm>("x(0) = (0.3, 0, -0.3, 0)", nominal, offset));
  for (std::uint64_t seed : {11u, 21u}) {
    design::Scenario noisy = paper_scenario();
    noisy.disturbances = disturbances(seed, 0.5);
    cases.push_back(make_case<PlanarArm>("uniform disturbance +-0.5, seed " + std::to_string(seed),
                                         nominal, noisy));
  }
  return cases;
}

std::vector<double> seed001_paper_values() {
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

// P_c, P_o for Q_c = Q_o = I, as seed001_lyapunov does for the paper's gains.
void solve_certificate(runtime::ObserverIt2FnnParams& p) {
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

/// The paper's controller (seed001_example2_params) with the tunables of `v` in place.
runtime::ObserverIt2FnnParams seed001_controller(const std::vector<double>& v) {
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

}  // namespace

TuningExample seed001_two_link_robot_tuning() {
  return {"seed001_two_link_robot", "Mohammadzadeh & Hashemzadeh 2015 (seed 001), Example 2",
          "two-link arm, observer + ST2FNN estimates of f and g + robust compensator; tunes the "
          "controller and observer pole rates, the learning rates, the interval-set widths and the "
          "compensator's boundary layer",
          [] {
            return std::unique_ptr<tuning::TuningTarget>(
                new SchemeTarget<runtime::ObserverIt2FnnController<double>,
                                 runtime::ObserverIt2FnnParams>(
                    "seed001_two_link_robot", "observer_it2_fnn", seed001_parameters(),
                    seed001_paper_values(), arm_cases(), seed001_controller, /*trace_every=*/10,
                    [](const runtime::ObserverIt2FnnParams& p) {
                      return io::freeze(p, identity2(), identity2());
                    }));
          },
          [] {
            return example_tuning(1.0, 0.0, {global_stage(300), local_stage(120, 0.05)});
          }};
}

}  // namespace afc::examples::detail
