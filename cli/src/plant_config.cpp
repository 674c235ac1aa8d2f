#include "plant_config.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "afc/design/plants/equation_plant.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"

namespace afc::cli {

using io::JsonField;

namespace {

// plant: {type: equations} (docs/config.md). One output: order, f and g as strings; several:
// relative_degrees, inputs, f as a list and g as a list of rows.
std::shared_ptr<const design::Plant> read_equation_plant(const JsonField& plant) {
  plant.require_only(
      {"type", "order", "relative_degrees", "inputs", "states", "constants", "f", "g"});
  design::EquationPlantSpec spec;
  if (!plant.has("relative_degrees")) {
    if (plant.has("inputs"))
      plant.at("inputs").fail("only with relative_degrees (a plant with several outputs)");
    const long order = plant.at("order").integer();
    if (order < 1 || order > 64)
      plant.at("order").fail("must lie in [1, 64]");
    spec.relative_degrees = {static_cast<int>(order)};
    spec.drift = {plant.at("f").string()};
    spec.input_gain = {plant.at("g").string()};
  } else {
    if (plant.has("order"))
      plant.at("order").fail("give either order (one output) or relative_degrees");
    const JsonField degrees = plant.at("relative_degrees");
    for (std::size_t i = 0; i < degrees.size(); ++i) {
      const long r = degrees.element(i).integer();
      if (r < 1 || r > 64)
        degrees.element(i).fail("must lie in [1, 64]");
      spec.relative_degrees.push_back(static_cast<int>(r));
    }
    const long inputs = plant.at("inputs").integer();
    if (inputs < 1 || inputs > 64)
      plant.at("inputs").fail("must lie in [1, 64]");
    spec.inputs = static_cast<int>(inputs);
    const JsonField f = plant.at("f"), g = plant.at("g");
    if (f.size() != degrees.size())
      f.fail("expected " + std::to_string(degrees.size()) + " expressions (one per output)");
    if (g.size() != degrees.size())
      g.fail("expected " + std::to_string(degrees.size()) + " rows (one per output)");
    for (std::size_t i = 0; i < f.size(); ++i) {
      spec.drift.push_back(f.element(i).string());
      if (g.element(i).size() != static_cast<std::size_t>(inputs))
        g.element(i).fail("expected " + std::to_string(inputs) + " expressions (one per input)");
      for (long j = 0; j < inputs; ++j)
        spec.input_gain.push_back(g.element(i).element(static_cast<std::size_t>(j)).string());
    }
  }
  if (auto states = plant.find("states")) {
    for (std::size_t k = 0; k < states->size(); ++k)
      spec.state_names.push_back(states->element(k).string());
  }
  if (auto constants = plant.find("constants")) {
    if (!constants->json().is_object())
      constants->fail("expected a mapping of names to numbers");
    for (auto it = constants->json().begin(); it != constants->json().end(); ++it)
      spec.constants.emplace_back(it.key(), constants->at(it.key()).number());
  }
  try {
    return std::make_shared<design::EquationPlant>(std::move(spec));
  } catch (const std::invalid_argument& e) {
    // The plant names the field below plant (e.g. "f", "g[0][1]", "constants.m").
    const std::string what = e.what();
    const auto colon = what.find(": ");
    throw io::InputError(plant.file(), plant.path() + "." + what.substr(0, colon),
                         colon == std::string::npos ? what : what.substr(colon + 2));
  }
}

// An expression that is NaN or infinite where the run starts would make every run diverge at once;
// say which one instead.
void check_equations_at_start(const design::EquationPlant& plant, const design::Scenario& s,
                              const JsonField& field) {
  std::vector<double> f(static_cast<std::size_t>(plant.output_count())),
      g(f.size() * static_cast<std::size_t>(plant.input_dimension()));
  plant.drift(0.0, s.initial_state.data(), f.data());
  plant.input_gain(0.0, s.initial_state.data(), g.data());
  const int m = plant.input_dimension();
  for (int i = 0; i < plant.output_count(); ++i) {
    for (int j = -1; j < m; ++j) {
      const double v =
          j < 0 ? f[static_cast<std::size_t>(i)] : g[static_cast<std::size_t>(i * m + j)];
      if (std::isfinite(v))
        continue;
      char value[32];
      std::snprintf(value, sizeof value, "%g", v);
      throw io::InputError(
          field.file(),
          field.path() + "." + (j < 0 ? plant.drift_field(i) : plant.input_gain_field(i, j)),
          std::string("evaluates to ") + value +
              " at the initial state (t = 0, x = scenario.initial_state)");
    }
  }
}

nlohmann::json equation_plant_to_json(const design::EquationPlant& plant) {
  const design::EquationPlantSpec& spec = plant.spec();
  nlohmann::json j = {{"type", "equations"}, {"states", spec.state_names}};
  if (plant.output_count() == 1 && plant.input_dimension() == 1) {
    j["order"] = plant.state_dimension();
    j["f"] = spec.drift[0];
    j["g"] = spec.input_gain[0];
  } else {
    const auto m = static_cast<std::size_t>(plant.input_dimension());
    j["relative_degrees"] = spec.relative_degrees;
    j["inputs"] = m;
    j["f"] = spec.drift;
    j["g"] = nlohmann::json::array();
    for (std::size_t i = 0; i < spec.drift.size(); ++i) {
      j["g"].push_back(std::vector<std::string>(spec.input_gain.begin() + i * m,
                                                spec.input_gain.begin() + (i + 1) * m));
    }
  }
  j["constants"] = nlohmann::json::object();
  for (const auto& [name, value] : spec.constants)
    j["constants"][name] = value;
  return j;
}

}  // namespace

std::shared_ptr<const design::Plant> read_plant(const JsonField& plant) {
  if (plant.at("type").choice({"inverted_pendulum", "equations"}) == 1)
    return read_equation_plant(plant);
  plant.require_only({"type", "cart_mass", "pole_mass", "half_length", "gravity"});
  design::InvertedPendulumParams p;
  p.cart_mass = plant.at("cart_mass").positive();
  p.pole_mass = plant.at("pole_mass").positive();
  p.half_length = plant.at("half_length").positive();
  if (auto g = plant.find("gravity"))
    p.gravity = g->positive();
  return std::make_shared<design::InvertedPendulum>(p);
}

nlohmann::json plant_to_json(const JsonField& plant) {
  const auto read = read_plant(plant);
  if (const auto* equations = dynamic_cast<const design::EquationPlant*>(read.get()))
    return equation_plant_to_json(*equations);
  const auto model = std::static_pointer_cast<const design::InvertedPendulum>(read);
  const auto& p = model->params();
  return {{"type", "inverted_pendulum"},
          {"cart_mass", p.cart_mass},
          {"pole_mass", p.pole_mass},
          {"half_length", p.half_length},
          {"gravity", p.gravity}};
}

void check_plant_at_start(const design::Plant& model, const design::Scenario& scenario,
                          const JsonField& plant) {
  if (const auto* equations = dynamic_cast<const design::EquationPlant*>(&model))
    check_equations_at_start(*equations, scenario, plant);
}

}  // namespace afc::cli
