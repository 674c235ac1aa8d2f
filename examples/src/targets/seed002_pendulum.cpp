// Seed 002 (Chien et al. 2012) as a tuning target: Example 1 case 1, the inverted pendulum with the
// hybrid direct/indirect Petri FNN output-feedback controller at the paper's showcase alpha = 0.3
// (Figs. 5-7). Case 0 is the reproduction seed002_pendulum_alpha_sweep's alpha = 0.3 run
// (examples/src/seed002.cpp): seed002_case1_params(0.3), x(0) = (0.2, 0),
// y_m = 0.1 sin(0.5 t) + 0.1 cos t, uniform disturbance in [-0.03, 0.03] (seed 1), 1 ms, 20 s.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/design/placement.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "scenario_set_target.hpp"
#include "targets.hpp"

namespace afc::examples::detail {
namespace {

using tuning::Scale;
using tuning::TunableParameter;

// Every candidate is a valid controller: K_c and K_o come from double real poles (both error
// dynamics Hurwitz, the certificate the frozen file carries), rates, gains and widths are positive
// on log scales, alpha stays in [0, 1] (the scheme's range).
enum Index {
  kControllerPole,  // K_c = [a^2, 2a] (paper: a = 12)
  kObserverPole,    // K_o = [2b, b^2] (paper: b = 30)
  kAlpha,           // weight of the indirect law (paper: 0.3)
  kGammaIndirect,   // gamma_f = gamma_g (paper: 5)
  kGammaDirect,     // gamma_D (paper: 5)
  kRho,             // robust gain rho of u_s = rho sat(e_o / varpi) (paper: 20)
  kVarpi,           // its boundary layer (specs section 10: 0.05)
  kWidthScale,      // multiplies every membership width (specs section 10: 0.2 and 0.5)
  kCount
};

std::vector<TunableParameter> seed002_parameters() {
  std::vector<TunableParameter> p(kCount);
  p[kControllerPole] = {"controller_pole", 3.0, 60.0, Scale::kLog};
  p[kObserverPole] = {"observer_pole", 8.0, 200.0, Scale::kLog};
  p[kAlpha] = {"alpha", 0.0, 1.0, Scale::kLinear};
  p[kGammaIndirect] = {"gamma_indirect", 5e-4, 500.0, Scale::kLog};
  p[kGammaDirect] = {"gamma_direct", 0.05, 5000.0, Scale::kLog};
  p[kRho] = {"rho", 0.5, 100.0, Scale::kLog};
  p[kVarpi] = {"varpi", 1e-3, 0.5, Scale::kLog};
  p[kWidthScale] = {"width_scale", 0.3, 3.0, Scale::kLog};
  return p;
}

design::Signal uniform_disturbance(std::uint64_t seed) {
  design::Signal noise;
  noise.shape = design::Signal::Shape::kUniform;
  noise.amplitude = 0.03;
  noise.seed = seed;
  noise.hold = 1e-3;
  return noise;
}

design::Scenario paper_scenario() {
  design::Scenario s;
  s.duration = 20.0;
  s.plant_step = 1e-3;
  s.sample_time = 1e-3;
  s.initial_state = Eigen::Vector2d(0.2, 0.0);
  s.references = {design::Signal::sum({{design::Signal::Shape::kSine, 0.1, 0.5, 0.0, 0.0},
                                       {design::Signal::Shape::kSine, 0.1, 1.0, M_PI / 2, 0.0}})};
  s.disturbances = {uniform_disturbance(1)};
  s.transient = 1.0;
  return s;
}

std::vector<TargetCase> pendulum_cases() {
  using design::InvertedPendulum;
  const design::InvertedPendulumParams nominal{};
  std::vector<TargetCase> cases;
  cases.push_back(make_case<InvertedPendulum>(
      "paper: Ex. 1 case 1, alpha = 0.3, x(0) = (0.2, 0), seed 1", nominal, paper_scenario()));
  design::InvertedPendulumParams heavy = nominal, light = nominal, cart = nominal;
  heavy.pole_mass *= 1.2;
  heavy.half_length *= 1.2;
  light.pole_mass *= 0.8;
  light.half_length *= 0.8;
  cart.cart_mass *= 1.2;
  cases.push_back(
      make_case<InvertedPendulum>("pole mass and length +20 %", heavy, paper_scenario()));
  cases.push_back(
      make_case<InvertedPendulum>("pole mass and length -20 %", light, paper_scenario()));
  cases.push_back(make_case<InvertedPendulum>("cart mass +20 %", cart, paper_scenario()));
  design::Scenario other = paper_scenario();
  other.initial_state = Eigen::Vector2d(-0.2, 0.3);
  cases.push_back(make_case<InvertedPendulum>("x(0) = (-0.2, 0.3)", nominal, other));
  for (std::uint64_t seed : {2u, 3u}) {
    design::Scenario noisy = paper_scenario();
    noisy.disturbances = {uniform_disturbance(seed)};
    cases.push_back(
        make_case<InvertedPendulum>("disturbance seed " + std::to_string(seed), nominal, noisy));
  }
  return cases;
}

std::vector<double> seed002_paper_values() {
  std::vector<double> v(kCount);
  v[kControllerPole] = 12.0;
  v[kObserverPole] = 30.0;
  v[kAlpha] = 0.3;
  v[kGammaIndirect] = 5.0;
  v[kGammaDirect] = 5.0;
  v[kRho] = 20.0;
  v[kVarpi] = 0.05;
  v[kWidthScale] = 1.0;
  return v;
}

/// The paper's controller (seed002_case1_params) with the tunables of `v` in place.
runtime::HybridPetriFnnParams seed002_controller(const std::vector<double>& v) {
  if (!(v[kControllerPole] > 0.0) || !(v[kObserverPole] > 0.0))
    throw std::invalid_argument("controller_pole: pole rates must be > 0");
  if (!(v[kWidthScale] > 0.0))
    throw std::invalid_argument("width_scale: must be > 0");
  runtime::HybridPetriFnnParams p = seed002_case1_params(v[kAlpha]);
  p.kc = design::companion_gains_repeated_pole(2, v[kControllerPole]);
  p.ko = design::companion_gains_repeated_pole(2, v[kObserverPole]).reverse();
  p.gamma_f = p.gamma_g = v[kGammaIndirect];
  p.gamma_d = v[kGammaDirect];
  p.rho.setConstant(v[kRho]);
  p.varpi.setConstant(v[kVarpi]);
  for (runtime::InputPartition& part : p.partitions) {
    for (double& w : part.widths)
      w *= v[kWidthScale];
  }
  return p;
}

}  // namespace

TuningExample seed002_pendulum_tuning() {
  return {"seed002_pendulum", "Chien et al. 2012 (seed 002), Example 1 case 1, alpha = 0.3",
          "inverted pendulum, hybrid direct/indirect Petri FNN with a state observer; tunes the "
          "controller and observer pole rates, alpha, the learning rates, rho, varpi and the "
          "membership widths",
          [] {
            return std::unique_ptr<tuning::TuningTarget>(
                new SchemeTarget<runtime::HybridPetriFnnController<double>,
                                 runtime::HybridPetriFnnParams>(
                    "seed002_pendulum", "hybrid_petri_fnn", seed002_parameters(),
                    seed002_paper_values(), pendulum_cases(), seed002_controller,
                    /*trace_every=*/10));
          },
          [] {
            return example_tuning(1.0, 0.0, {global_stage(300), local_stage(120, 0.05)});
          }};
}

}  // namespace afc::examples::detail
