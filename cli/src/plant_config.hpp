// The `plant` section of afc-tune configs and of frozen files' scenarios (docs/config.md): the
// plant types, their keys and checks, and the normalised JSON that reads back to the same plant.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>

#include "afc/design/plants/plant.hpp"
#include "afc/design/sim/scenario.hpp"
#include "afc/io/json_field.hpp"

namespace afc::cli {

/// The plant a `plant` section describes; errors are io::InputError naming the field.
std::shared_ptr<const design::Plant> read_plant(const io::JsonField& plant);
/// The section in normalised form (every key written, defaults filled in): read_plant of it builds
/// a plant identical to read_plant of the section.
nlohmann::json plant_to_json(const io::JsonField& plant);
/// Checks that need the scenario too (an equations plant's f and g must be finite at the initial
/// state); `plant` is the section `model` was read from, for the error's field.
void check_plant_at_start(const design::Plant& model, const design::Scenario& scenario,
                          const io::JsonField& plant);

}  // namespace afc::cli
