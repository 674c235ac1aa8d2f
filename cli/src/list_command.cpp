#include "list_command.hpp"

#include <cstdio>
#include <memory>
#include <sstream>

#include "afc/examples/tuning_targets.hpp"
#include "afc/tuning/algorithms.hpp"
#include "afc/tuning/gp_robust_fnn_tuning.hpp"
#include "plant_config.hpp"
#include "reproduce_command.hpp"

namespace afc::cli {

std::string list_everything() {
  std::ostringstream s;
  s << "schemes (frozen files, afc verify/export; the runtime headers in "
       "runtime/include/afc/runtime/schemes/):\n"
    << "  gp_robust_fnn           seed 000: robust FNN, generalized projection, VSC term "
       "(GpRobustFnnParams; afc tune)\n"
    << "  observer_it2_fnn        seed 001: observer + interval type-2 FNN + adaptive "
       "compensator (ObserverIt2FnnParams; afc tune)\n"
    << "  hybrid_petri_fnn        seed 002: hybrid direct/indirect Petri FNN output feedback "
       "(HybridPetriFnnParams; afc tune)\n"
    << "  hinf_tracking           seed 003: H-infinity tracking, delay gain, optional FN part "
       "(HInfinityTrackingParams; afc tune)\n"
    << "  mimo_regularised_fuzzy  seed 004: MIMO regularised inverse, delta term, tanh bound "
       "(MimoRegularisedFuzzyParams; afc tune)\n"
    << "  baselines (C++ only): FeedbackLinearisation (known model), PdController (PD / "
       "computed torque)\n"
    << "  afc-tune configs (controller.scheme) take all five; afc design --print-defaults "
       "--scheme NAME\n"
    << "    prints one with the seed example's values. The four schemes other than "
       "gp_robust_fnn take the\n"
    << "    keys of their frozen file's controller object (Pc, Po, bt_p computed) and tune "
       "fields by path\n"
    << "    (e.g. controller.lambda[0]) with the NLopt derivative-free algorithms\n"
    << "  parameters: afc-tune configs tune gp_robust_fnn (tuning.parameters[].name):\n   ";
  for (const std::string& name : tuning::tunable_names())
    s << " " << name;
  s << "\n  the seed examples' parameters are listed with each example below\n\n"
    << "plants (plant.type of afc-tune configs, with their keys, defaults and presets; "
       "docs/config.md):\n"
    << plant_types_text()
    << "  in the design library and the reproductions: InvertedPendulum, PlanarArm (seeds 001, "
       "004), UniformRodArm (002),\n"
    << "    FixedSpringPendulums (002), MovingSpringPendulums (001), FlexibleJointRobot / "
       "FlexibleJointCompanion (001),\n"
    << "    Gyroscope / GyroscopeSurrogate (003), ParameterDriftLoop (000)\n";
  s << "\noptimisers (tuning.algorithm; the stages of afc-tune-example files take the NLopt "
       "ones):\n"
    << "  parameters: max_evaluations (required), max_seconds, seed, initial_step (NLopt);\n"
    << "  stages of afc-tune-example files also relative_tolerance\n"
    << "  NLopt, derivative-free (checkpointed, --resume):\n";
  for (const tuning::TuningAlgorithm& a : tuning::derivative_free_algorithms()) {
    char row[200];
    std::snprintf(row, sizeof row, "    %-24s %s\n", a.name.c_str(), a.description.c_str());
    s << row;
  }
  s << "  gradient-based (afc-tune configs only):\n";
  for (const tuning::TuningAlgorithm& a : tuning::gradient_tuning_algorithms()) {
    char row[200];
    std::snprintf(row, sizeof row, "    %-24s %s\n", a.name.c_str(), a.description.c_str());
    s << row;
  }
  s << "\nseed tuning examples (afc tune / afc design examples/*/tune.yaml, format "
       "afc-tune-example):\n";
  for (const examples::TuningExample& example : examples::tuning_examples()) {
    const std::unique_ptr<tuning::TuningTarget> target = example.make_target();
    s << "  " << example.name << "  (scheme " << target->scheme() << ")\n      " << example.paper
      << ": " << example.summary << "\n      parameters (paper's value in [min, max]):";
    const std::vector<tuning::TunableParameter> parameters = target->parameters();
    const std::vector<double> start = target->initial_values();
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      char item[160];
      std::snprintf(item, sizeof item, "%s %g in [%g, %g]%s", parameters[i].name.c_str(), start[i],
                    parameters[i].lower, parameters[i].upper, i + 1 < parameters.size() ? "," : "");
      s << (i % 3 == 0 ? "\n       " : "") << " " << item;
    }
    s << "\n";
  }
  s << "\nreproductions (afc reproduce CONFIG; examples/*/reproduce.yaml):\n"
    << list_reproductions();
  return s.str();
}

}  // namespace afc::cli
