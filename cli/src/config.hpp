// The `afc tune` configuration (YAML, format "afc-tune" version 1; docs/config.md) and the
// scenario description that frozen files carry for replay.
#pragma once

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "afc/design/plants/plant.hpp"
#include "afc/design/sim/scenario.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/io/json_field.hpp"
#include "afc/tuning/gp_robust_fnn_tuning.hpp"
#include "plant_config.hpp"
#include "yaml_json.hpp"

namespace afc::cli {

struct TuneConfig {
  std::string path;
  std::string name;    ///< the example's name
  std::string sha256;  ///< of the config file's bytes (provenance)
  /// controller.scheme. gp_robust_fnn: `problem` holds the design and its tuning; any other
  /// scheme (scheme_config.hpp): `problem` holds the plant, scenario, variations, path tunables,
  /// search and cost, and `scheme_start` the configured controller, frozen.
  std::string scheme = "gp_robust_fnn";
  tuning::TuningProblem problem;
  io::FrozenFile scheme_start;
  nlohmann::json tree;  ///< the whole config as read (path tunables write into its controller)
  /// Schemes frozen as given: the fields each tunable writes (its name, or its `paths`).
  std::map<std::string, std::vector<std::string>> tied_paths;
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
/// "controller.memberships.inputs[0].width" -> /controller/memberships/inputs/0/width. Throws
/// std::invalid_argument with the reason for a malformed path.
nlohmann::json::json_pointer tunable_path_pointer(const std::string& path);
tuning::CostWeights read_cost(const io::JsonField& cost);
nlohmann::json cost_to_json(const tuning::CostWeights& cost);

}  // namespace afc::cli
