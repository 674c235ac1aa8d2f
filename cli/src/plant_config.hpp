// The `plant` section of afc-tune configs and of frozen files' scenarios (docs/config.md): the
// plant types, their keys and checks, and the normalised JSON that reads back to the same plant.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "afc/design/plants/plant.hpp"
#include "afc/design/sim/scenario.hpp"
#include "afc/io/json_field.hpp"

namespace afc::cli {

/// The plant a `plant` section describes; errors are io::InputError naming the field.
std::shared_ptr<const design::Plant> read_plant(const io::JsonField& plant);
/// The section in normalised form (every key written, defaults filled in): read_plant of it builds
/// a plant identical to read_plant of the section.
nlohmann::json plant_to_json(const io::JsonField& plant);
/// The plant section `base` with a case's `overrides` written over it (tuning.scenarios.cases[i].
/// plant): keys of a built-in type (or its preset) replace the base's, an equations plant's
/// `constants` entries replace the base's constants of the same name. Fails on the override that
/// names the type, a key the type lacks or a constant the base does not define; read the result
/// with read_plant under the overrides' path for the remaining checks.
nlohmann::json plant_with_overrides(const io::JsonField& base, const io::JsonField& overrides);
/// The plant types with their keys, presets and defaults (afc list).
std::string plant_types_text();
/// Checks that need the scenario too (an equations plant's f and g must be finite at the initial
/// state); `plant` is the section `model` was read from, for the error's field.
void check_plant_at_start(const design::Plant& model, const design::Scenario& scenario,
                          const io::JsonField& plant);

}  // namespace afc::cli
