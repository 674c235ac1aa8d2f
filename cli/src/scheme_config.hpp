// The afc-tune config of the four schemes that are frozen as given (mimo_regularised_fuzzy,
// observer_it2_fnn, hybrid_petri_fnn, hinf_tracking; docs/config.md): the controller section is
// the frozen file's "controller" object plus the conveniences that spare the user derived
// quantities (Lyapunov solutions, initial weight matrices of the size the partitions imply), and
// a tuning target that re-reads every candidate through the same checks.
#pragma once

#include <memory>
#include <string>

#include "afc/design/plants/plant.hpp"
#include "afc/design/sim/simulator.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/io/json_field.hpp"
#include "afc/tuning/target.hpp"
#include "config.hpp"
#include "example_tune_command.hpp"

namespace afc::cli {

/// True for the schemes whose controller section reads as a frozen file's controller object (every
/// registered scheme but gp_robust_fnn, whose section is a design).
bool is_frozen_layout_scheme(const std::string& scheme);

/// Fails on `plant_field` (naming the plant's fields) unless `plant` has the shape `scheme` needs:
/// mimo_regularised_fuzzy p outputs of relative degree 2 and p inputs; observer_it2_fnn and
/// hybrid_petri_fnn p outputs of one relative degree n and p inputs; hinf_tracking 3 states
/// [theta, theta', psi] and 1 input (in companion form: relative degrees [2, 1]).
void check_plant_fits(const std::string& scheme, const design::Plant& plant,
                      const io::JsonField& plant_field);

/// Reads the controller section `controller` of such a config for `plant` (already checked by
/// check_plant_fits): computes what is derived (observer_it2_fnn: Pc, Po from kc, ko and
/// lyapunov_q; hinf_tracking: bt_p from feedback and lyapunov_q; initial weight matrices given as
/// one number or one row), then reads it with io::read_controller_object's checks. The frozen file
/// has its certificate and no provenance or scenario yet.
io::FrozenFile read_scheme_controller(const io::JsonField& controller, const design::Plant& plant);

/// Simulates the controller of `file` (one of the four schemes) on `plant` and `scenario` with the
/// runtime code a replay uses. hinf_tracking's tracking figures (ise, iae, itae, rms_error,
/// max_error_after_transient) are those of psi - psi_m, x_3 against the controller's own reference
/// model, as the seed example measures them.
design::SimulationResult simulate_frozen(const io::FrozenFile& file, const design::Plant& plant,
                                         const design::Scenario& scenario, bool record_trace);

/// The tuning target of a config of such a scheme: case 0 the config's plant and scenario, then
/// problem.variations; the parameters are the config's path tunables.
std::unique_ptr<tuning::TuningTarget> make_config_target(const TuneConfig& config);

/// How such a config is tuned: the tuning section's cost, aggregation, threads and search.
tuning::TargetTuning config_target_tuning(const TuneConfig& config);

/// afc design --print-defaults --scheme SCHEME: a complete commented config of such a scheme whose
/// controller holds the seed example's parameters (scheme_defaults.cpp). Throws
/// std::invalid_argument for another scheme.
std::string default_scheme_config(const std::string& scheme);

/// afc tune CONFIG --out DIR for a config of such a scheme (`config` read by load_tune_config):
/// tunes the target and writes what a seed example's run writes (tune_target_to_directory), the
/// frozen file carrying {plant, simulation, cost} so that afc simulate replays case 0.
ExampleTuneRun tune_scheme_config_to_directory(const TuneConfig& config, const std::string& out_dir,
                                               std::ostream& log,
                                               const ExampleTuneOptions& options);

/// afc simulate for such a file: the controller of `file` on its scenario's plant and simulation,
/// priced with its scenario's cost. Throws io::InputError naming the field at fault.
struct SchemeReplay {
  design::SimulationResult result;
  double cost = 0.0;
};
SchemeReplay replay_scheme_file(const io::FrozenFile& file, const std::string& source,
                                bool record_trace);

}  // namespace afc::cli
