// Seed 003 (Yu 2004) as a tuning target: Section 4, the unit step of the gyroscope's psi under the
// delayed-state disturbance (h = 0.02 s) and w = 2 sin t, on the specs' surrogate plant
// (specs seed-003 A2, 7.9), with the paper's AFNC (55): the H-infinity term plus the fuzzy-neural
// part (125 rules, composite law B, specs 5.7) at rho = 0.1 (Fig. 4). Case 0 is the reproduction
// seed003_gyroscope's "rho = 0.1, with FN (55)" run (examples/src/seed003.cpp): seed003_params(0.1,
// 1 ms) with seed003_fuzzy_neural(composite), r_m = 125, 5 s, plant step 1e-4 s.
//
// Why this case: (55) is the paper's contribution (the AFNC of Theorem 1; (54) is Lemma 1's
// controller without the FN part), the specs recommend law B as its implementable form, and
// rho = 0.1 is the paper's better-tracking setting (Remark 2(a): decrease rho for performance), so
// it is the harder of the two published baselines. rho itself is tunable.
//
// The tracked quantity is psi against the controller's own reference model psi_m
// (125 / (s + 5)^3 of r_m / 125), not the simulator's e = r - x_1 (x_1 = theta, r = r_m = 125 is
// the model's input, not a target): the cases' ise, iae, itae, rms_error and
// max_error_after_transient (t >= 3 s, the reproduction's window) are those of e = psi - psi_m at
// the controller samples.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/design/lyapunov.hpp"
#include "afc/design/plants/gyroscope.hpp"
#include "afc/design/sim/psi_tracking_meter.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "scenario_set_target.hpp"
#include "targets.hpp"

namespace afc::examples::detail {
namespace {

using tuning::Scale;
using tuning::TunableParameter;

constexpr double kPaperRho = 0.1;
constexpr double kSampleTime = 1e-3;      // the reproduction's (the P1 update is 375 x 375)
constexpr double kSteadyStateFrom = 3.0;  // max |psi - psi_m| on [3, 5] s (specs A20)

// Every candidate is a valid controller: the error polynomial (s + a)^2 (s + b) is Hurwitz for
// a, b > 0 (the paper's 15, 75, 125 is a = b = 5), B^T P follows from the Lyapunov equation of its
// companion matrix with Q = I (specs 3.5), and rho and P1(0) are positive on log scales.
// One evaluation simulates six 5 s runs of a 375-weight composite law (~1 s each), so only the five
// parameters with the largest effect on case 0 move (one-at-a-time probes over the box: the error
// poles, rho and c_hat(0) change the ISE by 10-1000x, P1(0) by 2x); eps = 0.8, Gamma = 2 (under 15
// % over their boxes [0.05, 10] and [0.01, 100]) and lambda_f = 10 (under 20 %) keep the paper's
// (or afc's default) values.
enum Index {
  kDoublePole,     // a of (s + a)^2 (s + b) (paper: 5)
  kRealPole,       // b (paper: 5)
  kRho,            // rho of the H-infinity term 1/rho^2 (paper: 0.1)
  kInitialWeight,  // c_hat(0), every entry (paper: 10)
  kInitialGain,    // P1(0) = p I (paper: 1)
  kCount
};

std::vector<TunableParameter> seed003_parameters() {
  std::vector<TunableParameter> p(kCount);
  p[kDoublePole] = {"double_pole", 1.0, 30.0, Scale::kLog};
  p[kRealPole] = {"real_pole", 1.0, 30.0, Scale::kLog};
  p[kRho] = {"rho", 0.02, 1.0, Scale::kLog};
  p[kInitialWeight] = {"initial_weight", -5.0, 15.0, Scale::kLinear};
  p[kInitialGain] = {"initial_gain", 0.01, 10.0, Scale::kLog};
  return p;
}

// The reproduction's scenario: zero state and history, r_m = 125 (psi_m -> 1), w = 2 sin t.
design::Scenario paper_scenario() {
  design::Scenario s;
  s.duration = 5.0;
  s.plant_step = 1e-4;
  s.sample_time = kSampleTime;
  s.initial_state = Eigen::Vector3d::Zero();
  s.references = {design::Signal{design::Signal::Shape::kConstant, 0.0, 1.0, 0.0, 125.0}};
  s.disturbances = {design::Signal{design::Signal::Shape::kSine, 2.0, 1.0, 0.0, 0.0}};
  s.transient = kSteadyStateFrom;
  return s;
}

std::vector<TargetCase> gyroscope_cases() {
  using design::GyroscopeSurrogate;
  const design::GyroscopeParams nominal{};
  std::vector<TargetCase> cases;
  cases.push_back(make_case<GyroscopeSurrogate>(
      "paper: Fig. 4, rho = 0.1 with FN (55), unit step, h = 0.02 s, w = 2 sin t", nominal,
      paper_scenario()));
  design::GyroscopeParams heavy = nominal, light = nominal, late = nominal;
  heavy.j *= 1.2;  // B_hat = 1 stays the controller's nominal input gain
  light.j *= 0.8;
  late.delay *= 2.0;
  cases.push_back(make_case<GyroscopeSurrogate>("inertia J x1.2", heavy, paper_scenario()));
  cases.push_back(make_case<GyroscopeSurrogate>("inertia J x0.8", light, paper_scenario()));
  cases.push_back(make_case<GyroscopeSurrogate>("delay h = 0.04 s", late, paper_scenario()));
  design::Scenario half = paper_scenario();
  half.references[0].offset = 62.5;
  cases.push_back(make_case<GyroscopeSurrogate>("step of 0.5 (r_m = 62.5)", nominal, half));
  design::Scenario shaken = paper_scenario();
  shaken.disturbances = {design::Signal{design::Signal::Shape::kSine, 3.0, 2.0, 0.0, 0.0}};
  cases.push_back(make_case<GyroscopeSurrogate>("w = 3 sin 2t", nominal, shaken));
  return cases;
}

std::vector<double> seed003_paper_values() {
  std::vector<double> v(kCount);
  v[kDoublePole] = 5.0;
  v[kRealPole] = 5.0;
  v[kRho] = kPaperRho;
  v[kInitialWeight] = 10.0;
  v[kInitialGain] = 1.0;
  return v;
}

/// The paper's controller (seed003_params, seed003_fuzzy_neural) with `v` in place.
runtime::HInfinityTrackingParams seed003_controller(const std::vector<double>& v) {
  if (!(v[kDoublePole] > 0.0) || !(v[kRealPole] > 0.0))
    throw std::invalid_argument("double_pole: pole rates must be > 0");
  runtime::HInfinityTrackingParams p = seed003_params(v[kRho], kSampleTime);
  p.fuzzy_neural = seed003_fuzzy_neural(runtime::FuzzyNeuralLaw::kComposite);
  // (s + a)^2 (s + b) = s^3 + (2a + b) s^2 + (a^2 + 2ab) s + a^2 b on [e_theta', e_theta, e_psi].
  const double a = v[kDoublePole], b = v[kRealPole];
  p.feedback = Eigen::Vector3d(2.0 * a + b, a * a + 2.0 * a * b, a * a * b);
  const Eigen::Matrix3d lambda =
      (Eigen::Matrix3d() << -p.feedback[0], -p.feedback[1], -p.feedback[2], 1, 0, 0, 0, 1, 0)
          .finished();
  const design::LyapunovResult lyap =
      design::solve_continuous_lyapunov(lambda, Eigen::Matrix3d::Identity());
  if (!lyap.ok())
    throw std::invalid_argument("double_pole: " + lyap.reason);
  p.bt_p = (Eigen::RowVector3d(1, 0, 1) * lyap.x).transpose();  // B = [1 0 1]^T
  p.fuzzy_neural.initial_weight = v[kInitialWeight];
  p.fuzzy_neural.initial_gain = v[kInitialGain];
  runtime::HInfinityTrackingController::validate(p);
  return p;
}

// The scheme target with the tracking figures of psi - psi_m (design::PsiTrackingMeter) in place of
// the simulator's.
class GyroscopeTarget final : public ScenarioSetTarget {
 public:
  GyroscopeTarget()
      : ScenarioSetTarget("seed003_gyroscope", "hinf_tracking", seed003_parameters(),
                          seed003_paper_values(), gyroscope_cases()) {}

 protected:
  tuning::CaseRun simulate_case(const std::vector<double>& values, const TargetCase& c,
                                bool record_trace) const override {
    runtime::HInfinityTrackingController controller(seed003_controller(values));
    design::PsiTrackingMeter meter(controller, kSampleTime, kSteadyStateFrom);
    design::SimulationOptions o;
    o.record_trace = record_trace;
    tuning::CaseRun run = case_run(design::simulate(*c.plant, meter, c.scenario, o), c.scenario);
    meter.write_to(run.metrics);
    return run;
  }
  io::FrozenFile freeze_controller(const std::vector<double>& values) const override {
    return io::freeze(seed003_controller(values));
  }
};

// ISE of psi - psi_m plus a small effort weight: the paper's peak |tau| is theta_m''(0) = 125 at
// t = 0, where every candidate applies the same torque, so the max |u| constraint alone would let
// the search buy tracking with ever larger gains; 10^-3 mean tau^2 prices that (about 5 % of the
// paper's cost). One local search: at ~3 s an evaluation a global stage's population (10 (n + 1)
// points for CRS2) would use the whole budget before it started to converge.
tuning::TargetTuning seed003_settings() {
  return example_tuning(1.0e4, 1.0e-3, {local_stage(45, 0.2)});
}

}  // namespace

TuningExample seed003_gyroscope_tuning() {
  return {"seed003_gyroscope", "Yu 2004 (seed 003), Section 4, Fig. 4 (rho = 0.1, AFNC (55))",
          "gyroscope surrogate with a delayed-state disturbance, H-infinity tracking with the "
          "fuzzy-neural part (125 rules); tunes the error poles (B^T P from the Lyapunov "
          "equation), rho, c_hat(0) and P1(0)",
          [] { return std::unique_ptr<tuning::TuningTarget>(new GyroscopeTarget()); },
          seed003_settings};
}

}  // namespace afc::examples::detail
