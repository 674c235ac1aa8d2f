// The variations of `tuning.scenarios` (docs/config.md): `mass_scales` (the inverted pendulum's
// masses scaled) and `cases` (the base plant and scenario with some keys replaced), each read
// through the checks of the plant and scenario sections.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "afc/io/json_field.hpp"
#include "afc/tuning/gp_robust_fnn_tuning.hpp"

namespace afc::cli {

/// The cases of `scenarios` (the tuning.scenarios section), mass_scales' first, then cases' in
/// order. `plant` and `scenario` are the config's sections, `nominal` what they were read into
/// (its scenario's sample_time set). Each case's normalised plant and scenario are appended to
/// `recorded` as {name, plant, simulation}, for the frozen file's provenance.
std::vector<tuning::TuningCase> read_variations(const io::JsonField& scenarios,
                                                const io::JsonField& plant,
                                                const io::JsonField& scenario,
                                                const tuning::TuningCase& nominal,
                                                nlohmann::json& recorded);

}  // namespace afc::cli
