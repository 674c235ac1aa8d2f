#include "list_command.hpp"

#include <nlopt.h>

#include <sstream>

#include "afc/tuning/bounded_search.hpp"
#include "reproduce_command.hpp"

namespace afc::cli {

std::string list_everything() {
  std::ostringstream s;
  s << "schemes (frozen files, afc verify/export; the runtime headers in "
       "runtime/include/afc/runtime/schemes/):\n"
    << "  gp_robust_fnn           seed 000: robust FNN, generalized projection, VSC term "
       "(GpRobustFnnParams; afc tune)\n"
    << "  observer_it2_fnn        seed 001: observer + interval type-2 FNN + adaptive "
       "compensator (ObserverIt2FnnParams)\n"
    << "  hybrid_petri_fnn        seed 002: hybrid direct/indirect Petri FNN output feedback "
       "(HybridPetriFnnParams)\n"
    << "  hinf_tracking           seed 003: H-infinity tracking, delay gain, optional FN part "
       "(HInfinityTrackingParams)\n"
    << "  mimo_regularised_fuzzy  seed 004: MIMO regularised inverse, delta term, tanh bound "
       "(MimoRegularisedFuzzyParams)\n"
    << "  baselines (C++ only): FeedbackLinearisation (known model), PdController (PD / "
       "computed torque)\n\n"
    << "plants:\n"
    << "  in afc tune configs: inverted_pendulum (cart_mass, pole_mass, half_length, gravity)\n"
    << "  in the design library and the reproductions: InvertedPendulum, PlanarArm (seeds 001, "
       "004), UniformRodArm (002),\n"
    << "    FixedSpringPendulums (002), MovingSpringPendulums (001), FlexibleJointRobot / "
       "FlexibleJointCompanion (001),\n"
    << "    Gyroscope / GyroscopeSurrogate (003), ParameterDriftLoop (000)\n\n"
    << "optimisers (tuning.algorithm, NLopt, derivative-free):\n ";
  int column = 1;
  for (int i = 0; i < NLOPT_NUM_ALGORITHMS; ++i) {
    const char* name = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(i));
    if (name == nullptr || !tuning::is_derivative_free_algorithm(name))
      continue;
    const std::string item = std::string(" ") + name;
    if (column + item.size() > 96) {
      s << "\n ";
      column = 1;
    }
    s << item;
    column += static_cast<int>(item.size());
  }
  s << "\n\nreproductions (afc reproduce CONFIG; examples/*/reproduce.yaml):\n"
    << list_reproductions();
  return s.str();
}

}  // namespace afc::cli
