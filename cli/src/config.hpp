// The `afc tune` configuration (YAML, format "afc-tune" version 1; docs/config.md) and the
// scenario description that frozen files carry for replay.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "afc/design/plants/plant.hpp"
#include "afc/design/sim/scenario.hpp"
#include "afc/io/json_field.hpp"
#include "afc/tuning/gp_robust_fnn_tuning.hpp"
#include "plant_config.hpp"
#include "yaml_json.hpp"

namespace afc::cli {

struct TuneConfig {
  std::string path;
  std::string name;    ///< the example's name
  std::string sha256;  ///< of the config file's bytes (provenance)
  tuning::TuningProblem problem;
  nlohmann::json plant_json;     ///< normalised plant section (for the frozen file)
  nlohmann::json scenario_json;  ///< normalised scenario section (for the frozen file)
  /// problem.variations as [{name, plant, simulation}], normalised (for the frozen file)
  nlohmann::json cases_json = nlohmann::json::array();
  YamlLocations locations;  ///< where each field is written (for later errors about it)
};

/// Reads and validates the whole config; every error is io::InputError(path, field, reason) with
/// the line and column of the field (or of the mapping a missing field belongs to).
TuneConfig load_tune_config(const std::string& path);
/// The same from the config's text (`path` names it in messages); the fuzz target's entry.
TuneConfig parse_tune_config(const std::string& text, const std::string& path);

/// Plant (plant_config.hpp) and scenario sections, shared by configs and frozen files.
design::Scenario read_scenario(const io::JsonField& scenario);
nlohmann::json scenario_to_json(const design::Scenario& scenario);
tuning::CostWeights read_cost(const io::JsonField& cost);
nlohmann::json cost_to_json(const tuning::CostWeights& cost);

}  // namespace afc::cli
