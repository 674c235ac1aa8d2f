// Tunes afc's seed-000 controller (gp_robust_fnn) for a plant of the user's own (crank_arm.hpp)
// through the C++ tuning API, freezes the result to a *.afc.json file, reloads it (the loader
// checks the checksum, the schema and the recomputed certificate) and replays the reloaded
// controller on the plant: the replay must cost exactly what the tuner priced.
//
//   custom_plant_tune [OUT.afc.json]      (default crank_arm.afc.json)
// Exit status 0 when every check passes.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "afc/design/sim/simulator.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/runtime/schemes/gp_robust_fnn.hpp"
#include "afc/tuning/gp_robust_fnn_tuning.hpp"
#include "crank_arm.hpp"

namespace {

using afc::design::Signal;

// The closed-loop task: follow 0.5 sin(t) rad from q(0) = 0.2 rad under a 2 sin(5 t) rad/s^2
// disturbance; the error is measured from t = 2 s on.
afc::design::Scenario tracking_scenario(double sample_time) {
  afc::design::Scenario s;
  s.duration = 4.0;
  s.plant_step = 2e-4;
  s.sample_time = sample_time;
  s.initial_state = Eigen::Vector2d(0.2, 0.0);
  s.references = {Signal{Signal::Shape::kSine, 0.5, 1.0, 0.0, 0.0}};
  s.disturbances = {Signal{Signal::Shape::kSine, 2.0, 5.0, 0.0, 0.0}};
  s.transient = 2.0;
  s.divergence_bound = 50.0;
  return s;
}

// A hand-made starting design (seed 000's Design Algorithm with loose first guesses): an n-fold
// pole at -1, Q = 10 I, five Gaussians per input, the generalised projection law.
afc::design::GpRobustFnnSpec starting_design() {
  afc::design::GpRobustFnnSpec spec;
  spec.base.order = 2;
  spec.base.sample_time = 1e-3;
  spec.base.learning_rate = 10.0;
  spec.base.zeta = 2.0;
  spec.base.radii = Eigen::Vector4d(30.0, 30.0, 30.0, 15.0);
  spec.base.switching_gain = 5.0;
  spec.base.boundary_layer = 0.05;
  spec.base.b_hat_floor = 0.05;
  spec.pole_rate = 1.0;
  spec.q = 10.0 * Eigen::Matrix2d::Identity();
  // Inputs of the rule base: q on [-1, 1] rad, q' on [-2, 2] rad/s, the nominal force on +-60 N.
  spec.grids = {{-1.0, 1.0, 5, 0.0}, {-2.0, 2.0, 5, 0.0}, {-60.0, 60.0, 5, 0.0}};
  spec.seed = 7;
  return spec;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "crank_arm.afc.json";
  namespace tuning = afc::tuning;

  const custom::CrankArmParams arm;
  tuning::TuningProblem problem;
  problem.plant = std::make_shared<custom::CrankArm>(arm);
  problem.spec = starting_design();
  problem.scenario = tracking_scenario(problem.spec.base.sample_time);
  // A second case with a 30 % heavier arm: the tuned controller must work on both (mean cost).
  custom::CrankArmParams heavy = arm;
  heavy.inertia *= 1.3;
  heavy.gravity_torque *= 1.3;
  problem.variations.push_back(
      {"inertia_x1.3", std::make_shared<custom::CrankArm>(heavy), problem.scenario});
  problem.weights.ise = 1e4;
  problem.weights.effort = 1e-3;
  problem.weights.max_abs_u = 200.0;  // the actuator's force limit [N], a hard constraint
  // What moves, and within which bounds (physical values; rates and gains on a log scale).
  problem.parameters = {{"pole_rate", 0.5, 20.0, tuning::Scale::kLog},
                        {"switching_gain", 0.5, 40.0, tuning::Scale::kLog},
                        {"learning_rate", 1.0, 200.0, tuning::Scale::kLog},
                        {"boundary_layer", 0.0, 0.5, tuning::Scale::kLinear},
                        {"lyapunov_q11", 1.0, 1000.0, tuning::Scale::kLog}};
  problem.search.algorithm = "LN_BOBYQA";
  problem.search.max_evaluations = 80;
  problem.search.max_seconds = 20.0;

  const tuning::TuningOutcome o = tuning::tune(problem);
  if (!o.best.valid) {
    std::fprintf(stderr, "error: no valid controller: %s\n", o.best.failure.c_str());
    return 1;
  }
  std::printf("tuned %zu parameters in %d evaluations (%s, %.1f s)\n", problem.parameters.size(),
              o.search.evaluations, o.search.stop_reason.c_str(), o.seconds);
  std::printf("%-16s %12s %12s\n", "parameter", "start", "tuned");
  nlohmann::json tuned = nlohmann::json::object();
  for (std::size_t i = 0; i < problem.parameters.size(); ++i) {
    std::printf("%-16s %12.6g %12.6g\n", problem.parameters[i].name.c_str(), o.initial_values[i],
                o.best_values[i]);
    tuned[problem.parameters[i].name] = o.best_values[i];
  }
  for (const auto* e : {&o.initial, &o.best}) {
    std::printf("%s (nominal arm): max |e| after 2 s %.3g rad, ISE %.3g rad^2 s, max |u| %.3g N\n",
                e == &o.initial ? "start" : "tuned", e->metrics.max_error_after_transient,
                e->metrics.ise, e->metrics.max_abs_u);
  }
  std::printf("starting cost: %.17g\n", o.initial.cost);
  std::printf("tuned cost: %.17g\n", o.best.cost);

  // Freeze: the designed parameters, the design's certificate, and where they came from. The
  // runtime does not interpret provenance or scenario; this plant is not one `afc simulate`
  // knows, so the scenario only describes it.
  afc::io::FrozenFile frozen;
  frozen.controller = o.best.design.params;
  frozen.certificate = o.best.design.certificate;
  frozen.provenance = {
      {"tool", "examples/custom_plant"},     {"optimiser", problem.search.algorithm},
      {"evaluations", o.search.evaluations}, {"tuned_values", tuned},
      {"scenario_costs", o.best.case_costs}, {"aggregate_cost", o.best.cost},
      {"starting_cost", o.initial.cost}};
  frozen.scenario = {{"plant",
                      {{"type", "user: crank-driven arm (examples/custom_plant/crank_arm.hpp)"},
                       {"inertia", arm.inertia},
                       {"gravity_torque", arm.gravity_torque},
                       {"viscous", arm.viscous},
                       {"coulomb", arm.coulomb},
                       {"stiction_speed", arm.stiction_speed},
                       {"spring_linear", arm.spring_linear},
                       {"spring_cubic", arm.spring_cubic},
                       {"crank_radius", arm.crank_radius}}}};
  afc::io::save_frozen_file(out, frozen);

  // Reload (this is the verification: checksum, keys, ranges, certificate recomputed from P, Q
  // and kappa), then run the reloaded controller on the plant as the target would.
  const afc::io::FrozenFile reloaded = afc::io::load_frozen_file(out);
  const auto& params = afc::io::parameters<afc::runtime::GpRobustFnnParams>(reloaded, out);
  afc::runtime::GpRobustFnnController<double> controller(params);
  const afc::design::SimulationResult replay =
      afc::design::simulate(*problem.plant, controller, problem.scenario);
  const double replay_cost = tuning::price(replay.metrics, problem.scenario, problem.weights);
  std::printf("wrote %s (checksum %s)\n", out.c_str(),
              afc::io::to_json(reloaded)["checksum"].get<std::string>().c_str());
  std::printf("replayed nominal cost: %.17g (tuner: %.17g)\n", replay_cost, o.best.nominal_cost);

  if (afc::io::to_json(reloaded) != afc::io::to_json(frozen)) {
    std::fprintf(stderr, "FAIL: the reloaded file differs from what was frozen\n");
    return 1;
  }
  if (replay_cost != o.best.nominal_cost) {
    std::fprintf(stderr, "FAIL: the replay of the frozen file does not reproduce the tuned run\n");
    return 1;
  }
  if (!(o.best.cost <= o.initial.cost)) {
    std::fprintf(stderr, "FAIL: the tuned cost exceeds the starting cost\n");
    return 1;
  }
  std::printf("ok: tuned, frozen, reloaded and replayed bit for bit\n");
  return 0;
}
