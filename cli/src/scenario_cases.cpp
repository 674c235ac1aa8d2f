#include "scenario_cases.hpp"

#include <cstdio>
#include <string>

#include "afc/design/plants/inverted_pendulum.hpp"
#include "config.hpp"
#include "plant_config.hpp"

namespace afc::cli {
namespace {

using io::JsonField;

// The scenario section with a case's keys written over it; a case's reference (or references)
// replaces both forms of the base's, and likewise for disturbances. A key given as ~ (null)
// removes the base's: `disturbance: ~` is the case without the disturbance.
nlohmann::json scenario_with_overrides(const JsonField& base, const JsonField& item) {
  nlohmann::json merged = base.json();
  const nlohmann::json& given = item.json();
  for (const char* pair : {"reference", "disturbance"}) {
    const std::string single = pair, list = single + "s";
    if (given.contains(single) || given.contains(list)) {
      merged.erase(single);
      merged.erase(list);
    }
  }
  for (const char* key : {"initial_state", "reference", "references", "disturbance", "disturbances",
                          "measurement_noise"}) {
    if (given.contains(key))
      merged[key] = given.at(key);
  }
  return merged;
}

// Names appear in field paths of messages and in the frozen file: a plain word.
void check_name(const JsonField& field, const std::string& name,
                const std::vector<tuning::TuningCase>& earlier) {
  if (name.empty() || name.size() > 64)
    field.fail("a case name has 1 to 64 characters");
  for (char ch : name) {
    const bool plain = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                       (ch >= '0' && ch <= '9') || ch == '_' || ch == '-' || ch == '.' || ch == '+';
    if (!plain)
      field.fail("a case name is made of letters, digits and _ - . + ('" + name + "')");
  }
  if (name == "nominal")
    field.fail("'nominal' names the base plant and scenario");
  for (const tuning::TuningCase& c : earlier) {
    if (c.name == name)
      field.fail("the case name '" + name + "' is given twice");
  }
}

// A case's scenario must suit its plant, as the base's must suit the base plant.
void check_case(const tuning::TuningCase& c, const JsonField& item, const JsonField& plant) {
  const std::string why = c.scenario.validate(*c.plant);
  if (!why.empty()) {
    const auto colon = why.find(':');
    const std::string field = why.substr(0, colon);
    if (field == "sample_time")
      throw io::InputError(item.file(), "controller.sample_time", why.substr(colon + 2));
    throw io::InputError(item.file(), item.path() + "." + field, why.substr(colon + 2));
  }
  check_plant_at_start(*c.plant, c.scenario, plant);
}

}  // namespace

std::vector<tuning::TuningCase> read_variations(const JsonField& scenarios, const JsonField& plant,
                                                const JsonField& scenario,
                                                const tuning::TuningCase& nominal,
                                                nlohmann::json& recorded) {
  std::vector<tuning::TuningCase> cases;
  recorded = nlohmann::json::array();
  const nlohmann::json base_plant = plant_to_json(plant);
  auto record = [&recorded](const tuning::TuningCase& c, const nlohmann::json& plant_json) {
    recorded.push_back(
        {{"name", c.name}, {"plant", plant_json}, {"simulation", scenario_to_json(c.scenario)}});
  };
  if (auto scales = scenarios.find("mass_scales")) {
    const auto pendulum = std::dynamic_pointer_cast<const design::InvertedPendulum>(nominal.plant);
    if (!pendulum)
      scales->fail("only for plant type inverted_pendulum (it scales the cart and pole masses)");
    for (std::size_t i = 0; i < scales->size(); ++i) {
      const double scale = scales->element(i).positive();
      design::InvertedPendulumParams p = pendulum->params();
      p.cart_mass *= scale;
      p.pole_mass *= scale;
      tuning::TuningCase c;
      char name[32];
      std::snprintf(name, sizeof name, "masses_x%g", scale);
      c.name = name;
      c.plant = std::make_shared<design::InvertedPendulum>(p);
      c.scenario = nominal.scenario;
      nlohmann::json plant_json = base_plant;
      plant_json["cart_mass"] = p.cart_mass;
      plant_json["pole_mass"] = p.pole_mass;
      record(c, plant_json);
      cases.push_back(std::move(c));
    }
  }
  if (auto list = scenarios.find("cases")) {
    if (list->size() == 0)
      list->fail("give at least one case (or leave cases out)");
    for (std::size_t i = 0; i < list->size(); ++i) {
      const JsonField item = list->element(i);
      item.require_only({"name", "plant", "initial_state", "reference", "references", "disturbance",
                         "disturbances", "measurement_noise"});
      tuning::TuningCase c;
      c.name = item.at("name").string();
      check_name(item.at("name"), c.name, cases);
      // Read through the sections' own readers, under the case's path, so that every check of
      // the base applies and an error names the case's field.
      nlohmann::json plant_json = base_plant;
      const nlohmann::json merged_plant =
          item.has("plant") ? plant_with_overrides(plant, item.at("plant")) : plant.json();
      const JsonField case_plant(merged_plant, item.file(), item.path() + ".plant");
      if (item.has("plant")) {
        c.plant = read_plant(case_plant);
        plant_json = plant_to_json(case_plant);
      } else {
        c.plant = nominal.plant;
      }
      const nlohmann::json merged_scenario = scenario_with_overrides(scenario, item);
      c.scenario = read_scenario(JsonField(merged_scenario, item.file(), item.path()));
      c.scenario.sample_time = nominal.scenario.sample_time;
      check_case(c, item, case_plant);
      record(c, plant_json);
      cases.push_back(std::move(c));
    }
  }
  return cases;
}

}  // namespace afc::cli
