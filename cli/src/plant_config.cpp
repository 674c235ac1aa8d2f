#include "plant_config.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "afc/design/examples/parameter_drift.hpp"
#include "afc/design/plants/coupled_pendulums.hpp"
#include "afc/design/plants/equation_plant.hpp"
#include "afc/design/plants/flexible_joint.hpp"
#include "afc/design/plants/gyroscope.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/plants/robots.hpp"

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
    spec.relative_degrees.clear();  // the spec's default is {2}: these replace it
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

// The built-in plant types. Every numeric key defaults to the value of the type's preset (the
// paper's), so `{type: planar_arm}` is seed 004's arm and `{type: planar_arm, preset: seed001,
// me: 2.5}` seed 001's with a heavier second link.
enum class Range { kPositive, kAtLeastZero, kAny };

struct KeyInfo {
  const char* name;
  Range range;
  const char* meaning;
};

struct Preset {
  const char* name;
  std::vector<double> values;  ///< in the order of BuiltinType::keys
};

struct BuiltinType {
  const char* name;
  const char* source;  ///< the paper and equation, for afc list
  std::vector<KeyInfo> keys;
  std::vector<Preset> presets;  ///< the first is the default
  std::function<std::shared_ptr<const design::Plant>(const std::vector<double>&)> build;
};

template <class Params>
struct Key {
  const char* name;
  double Params::*member;
  Range range;
  const char* meaning;
};

// A type whose keys are members of Params, built by the design library's own constructor
// Model(Params), so that a config's plant is the C++ plant.
template <class Model, class Params>
BuiltinType builtin(const char* name, const char* source, std::vector<Key<Params>> keys,
                    std::vector<std::pair<const char*, Params>> presets) {
  BuiltinType type{name, source, {}, {}, {}};
  for (const Key<Params>& k : keys)
    type.keys.push_back({k.name, k.range, k.meaning});
  for (const auto& [preset, params] : presets) {
    std::vector<double> values;
    for (const Key<Params>& k : keys)
      values.push_back(params.*k.member);
    type.presets.push_back({preset, std::move(values)});
  }
  type.build = [keys](const std::vector<double>& values) -> std::shared_ptr<const design::Plant> {
    Params params;
    for (std::size_t i = 0; i < keys.size(); ++i)
      params.*keys[i].member = values[i];
    return std::make_shared<Model>(params);
  };
  return type;
}

const std::vector<BuiltinType>& builtin_types() {
  using design::FixedSpringPendulumsParams;
  using design::FlexibleJointParams;
  using design::GyroscopeParams;
  using design::InvertedPendulumParams;
  using design::MovingSpringPendulumsParams;
  using design::ParameterDriftPlantParams;
  using design::PlanarArmParams;
  using design::UniformRodArmParams;
  constexpr Range kPos = Range::kPositive;
  const std::vector<Key<FlexibleJointParams>> flexible_joint_keys = {
      {"link_inertia", &FlexibleJointParams::link_inertia, kPos, "I [kg m^2]"},
      {"motor_inertia", &FlexibleJointParams::motor_inertia, kPos, "J [kg m^2]"},
      {"mass", &FlexibleJointParams::mass, kPos, "M [kg]"},
      {"length", &FlexibleJointParams::length, kPos, "L [m]"},
      {"stiffness", &FlexibleJointParams::stiffness, kPos, "K [N m/rad]"},
      {"gravity", &FlexibleJointParams::gravity, kPos, "g [m/s^2]"}};
  const std::vector<Key<GyroscopeParams>> gyroscope_keys = {
      {"j", &GyroscopeParams::j, kPos, "J"},
      {"i", &GyroscopeParams::i, kPos, "I"},
      {"e1", &GyroscopeParams::e1, kPos, "E1"},
      {"e2", &GyroscopeParams::e2, kPos, "E2"},
      {"delay", &GyroscopeParams::delay, kPos, "h [s] of the delayed-state term"}};
  static const std::vector<BuiltinType> types = {
      builtin<design::InvertedPendulum, InvertedPendulumParams>(
          "inverted_pendulum", "seed 000 eq. (51), seed 002 eq. (39): cart-pole, x = [angle, rate]",
          {{"cart_mass", &InvertedPendulumParams::cart_mass, kPos, "M [kg]"},
           {"pole_mass", &InvertedPendulumParams::pole_mass, kPos, "m [kg]"},
           {"half_length", &InvertedPendulumParams::half_length, kPos, "l [m]"},
           {"gravity", &InvertedPendulumParams::gravity, kPos, "g [m/s^2]"}},
          {{"seed000", InvertedPendulumParams{}}}),
      builtin<design::PlanarArm, PlanarArmParams>(
          "planar_arm",
          "seed 004 (B.8), seed 001 Ex. 2: two-link arm in a horizontal plane, x = [q1, q1', q2, "
          "q2'], 2 inputs",
          {{"m1", &PlanarArmParams::m1, kPos, "link 1 mass [kg]"},
           {"me", &PlanarArmParams::me, kPos, "link 2 (with end effector) mass [kg]"},
           {"l1", &PlanarArmParams::l1, kPos, "link 1 length [m]"},
           {"lc1", &PlanarArmParams::lc1, kPos, "link 1 centre of mass [m]"},
           {"lce", &PlanarArmParams::lce, kPos, "link 2 centre of mass [m]"},
           {"i1", &PlanarArmParams::i1, kPos, "link 1 inertia [kg m^2]"},
           {"ie", &PlanarArmParams::ie, kPos, "link 2 inertia [kg m^2]"},
           {"delta_e", &PlanarArmParams::delta_e, Range::kAny, "link 2 mass angle [rad]"}},
          {{"seed004", PlanarArmParams::seed004()}, {"seed001", PlanarArmParams::seed001()}}),
      builtin<design::UniformRodArm, UniformRodArmParams>(
          "uniform_rod_arm",
          "seed 002 Ex. 2: two uniform rods with gravity, x = [th1, th1', th2, th2'], 2 inputs",
          {{"m1", &UniformRodArmParams::m1, kPos, "rod 1 mass [kg]"},
           {"m2", &UniformRodArmParams::m2, kPos, "rod 2 mass [kg]"},
           {"l1", &UniformRodArmParams::l1, kPos, "rod 1 length [m]"},
           {"l2", &UniformRodArmParams::l2, kPos, "rod 2 length [m]"},
           {"gravity", &UniformRodArmParams::gravity, kPos, "g [m/s^2]"}},
          {{"seed002", UniformRodArmParams{}}}),
      builtin<design::FixedSpringPendulums, FixedSpringPendulumsParams>(
          "fixed_spring_pendulums",
          "seed 002 eq. (40): two pendulums on carts, spring at a fixed height, x = [x11, x12, "
          "x21, x22], 2 inputs",
          {{"m", &FixedSpringPendulumsParams::m, kPos, "pendulum mass [kg]"},
           {"cart_mass", &FixedSpringPendulumsParams::cart_mass, kPos, "M [kg]"},
           {"a", &FixedSpringPendulumsParams::a, kPos, "spring attachment height [m]"},
           {"l", &FixedSpringPendulumsParams::l, kPos, "pendulum length [m]"},
           {"k", &FixedSpringPendulumsParams::k, kPos, "spring constant"},
           {"gravity", &FixedSpringPendulumsParams::gravity, kPos, "g [m/s^2]"}},
          {{"seed002", FixedSpringPendulumsParams{}}}),
      builtin<design::MovingSpringPendulums, MovingSpringPendulumsParams>(
          "moving_spring_pendulums",
          "seed 001 eqs. (58)-(59): two pendulums, moving spring and carts, x = [x11, x12, x21, "
          "x22], 2 inputs",
          {{"m", &MovingSpringPendulumsParams::m, kPos, "pendulum mass [kg]"},
           {"cart_mass", &MovingSpringPendulumsParams::cart_mass, kPos, "M [kg]"},
           {"l", &MovingSpringPendulumsParams::l, kPos, "pendulum length [m]"},
           {"c", &MovingSpringPendulumsParams::c, kPos, "c of the paper"},
           {"w", &MovingSpringPendulumsParams::w, Range::kAny, "spring a(t) = sin(w t) [rad/s]"},
           {"w1", &MovingSpringPendulumsParams::w1, Range::kAny, "cart 1 sin(w1 t) [rad/s]"},
           {"w2", &MovingSpringPendulumsParams::w2, Range::kAny, "cart 2 sin(w2 t) + L [rad/s]"},
           {"spacing", &MovingSpringPendulumsParams::spacing, Range::kAny, "L [m]"},
           {"k", &MovingSpringPendulumsParams::k, Range::kAtLeastZero, "spring constant"},
           {"gravity", &MovingSpringPendulumsParams::gravity, kPos, "g [m/s^2]"}},
          {{"seed001", MovingSpringPendulumsParams{}}}),
      builtin<design::FlexibleJointRobot, FlexibleJointParams>(
          "flexible_joint",
          "seed 001 Ex. 1 eq. (47): single-link flexible-joint robot, x = [q1, q1', q2, q2']",
          flexible_joint_keys, {{"seed001", FlexibleJointParams{}}}),
      builtin<design::FlexibleJointCompanion, FlexibleJointParams>(
          "flexible_joint_companion",
          "seed 001 Ex. 1 eq. (48): the same robot in companion coordinates z = [q1, q1', q1'', "
          "q1''']",
          flexible_joint_keys, {{"seed001", FlexibleJointParams{}}}),
      builtin<design::Gyroscope, GyroscopeParams>(
          "gyroscope",
          "seed 003 eqs. (35)-(39): gyroscope with a delayed-state term, x = [theta, theta', psi, "
          "beta]",
          gyroscope_keys, {{"seed003", GyroscopeParams{}}}),
      builtin<design::GyroscopeSurrogate, GyroscopeParams>(
          "gyroscope_surrogate",
          "seed 003 (specs A2): the tracking surrogate, x = [theta, theta', psi], psi' = theta",
          gyroscope_keys, {{"seed003", GyroscopeParams{}}}),
      builtin<design::ParameterDriftPlant, ParameterDriftPlantParams>(
          "parameter_drift",
          "seed 000 Ex. 1 eq. (30): x1' = a1 x2 + u1 + d1, x2' = a2 x1 + u2 + d2, 2 inputs",
          {{"a1", &ParameterDriftPlantParams::a1, Range::kAny, "a_1"},
           {"a2", &ParameterDriftPlantParams::a2, Range::kAny, "a_2"}},
          {{"seed000", ParameterDriftPlantParams{}}}),
  };
  return types;
}

const BuiltinType* find_builtin(const std::string& name) {
  for (const BuiltinType& type : builtin_types()) {
    if (name == type.name)
      return &type;
  }
  return nullptr;
}

std::string type_names() {
  std::string list;
  for (const BuiltinType& type : builtin_types())
    list += std::string(list.empty() ? "" : ", ") + type.name;
  return list + ", equations";
}

std::string key_names(const BuiltinType& type) {
  std::string list;
  for (const KeyInfo& k : type.keys)
    list += std::string(list.empty() ? "" : ", ") + k.name;
  return list;
}

// The built-in type the section names, or nullptr for equations.
const BuiltinType* read_type(const JsonField& plant) {
  if (!plant.json().is_object())
    plant.fail("expected a mapping, got " + std::string(plant.json().type_name()));
  const std::string name = plant.at("type").string();
  const BuiltinType* type = find_builtin(name);
  if (!type && name != "equations")
    plant.at("type").fail("unknown plant type '" + name + "' (known: " + type_names() + ")");
  return type;
}

// The values of a built-in type's keys: the preset's, each key written replacing its value.
std::vector<double> read_values(const BuiltinType& type, const JsonField& plant) {
  for (auto it = plant.json().begin(); it != plant.json().end(); ++it) {
    bool known = it.key() == "type" || it.key() == "preset";
    for (const KeyInfo& k : type.keys)
      known = known || it.key() == k.name;
    if (!known) {
      JsonField(it.value(), plant.file(), plant.path() + "." + it.key())
          .fail("unknown key for plant type " + std::string(type.name) +
                " (expected one of: type, preset, " + key_names(type) + ")");
    }
  }
  const Preset* preset = &type.presets.front();
  if (auto named = plant.find("preset")) {
    const std::string wanted = named->string();
    preset = nullptr;
    std::string list;
    for (const Preset& p : type.presets) {
      list += std::string(list.empty() ? "" : ", ") + p.name;
      if (wanted == p.name)
        preset = &p;
    }
    if (!preset) {
      named->fail("unknown preset '" + wanted + "' of plant type " + type.name +
                  " (known: " + list + ")");
    }
  }
  std::vector<double> values = preset->values;
  for (std::size_t i = 0; i < type.keys.size(); ++i) {
    const KeyInfo& key = type.keys[i];
    if (auto v = plant.find(key.name)) {
      values[i] = key.range == Range::kPositive      ? v->positive()
                  : key.range == Range::kAtLeastZero ? v->number_at_least(0.0)
                                                     : v->number();
    }
  }
  return values;
}

std::shared_ptr<const design::Plant> build(const BuiltinType& type,
                                           const std::vector<double>& values,
                                           const JsonField& plant) {
  try {
    return type.build(values);
  } catch (const std::invalid_argument& e) {
    plant.fail(e.what());
  }
}

}  // namespace

std::shared_ptr<const design::Plant> read_plant(const JsonField& plant) {
  const BuiltinType* type = read_type(plant);
  if (!type)
    return read_equation_plant(plant);
  return build(*type, read_values(*type, plant), plant);
}

nlohmann::json plant_to_json(const JsonField& plant) {
  const BuiltinType* type = read_type(plant);
  if (!type) {
    const auto read = read_equation_plant(plant);
    return equation_plant_to_json(static_cast<const design::EquationPlant&>(*read));
  }
  const std::vector<double> values = read_values(*type, plant);
  build(*type, values, plant);  // the checks of read_plant
  nlohmann::json j = {{"type", type->name}};
  for (std::size_t i = 0; i < type->keys.size(); ++i)
    j[type->keys[i].name] = values[i];
  return j;
}

nlohmann::json plant_with_overrides(const JsonField& base, const JsonField& overrides) {
  if (!overrides.json().is_object())
    overrides.fail("expected a mapping of the base plant's keys to new values");
  nlohmann::json merged = base.json();
  const BuiltinType* type = read_type(base);
  for (auto it = overrides.json().begin(); it != overrides.json().end(); ++it) {
    const JsonField key(it.value(), overrides.file(), overrides.path() + "." + it.key());
    if (it.key() == "type")
      key.fail("a case keeps the base plant's type (" + base.at("type").string() + ")");
    if (type) {
      bool known = it.key() == "preset";
      for (const KeyInfo& k : type->keys)
        known = known || it.key() == k.name;
      if (!known) {
        key.fail("plant type " + std::string(type->name) + " has no key '" + it.key() +
                 "' (its keys: preset, " + key_names(*type) + ")");
      }
      merged[it.key()] = it.value();
      continue;
    }
    // An equations plant: a case gives new values to constants the base plant defines.
    if (it.key() != "constants")
      key.fail("a case of an equations plant overrides constants only");
    if (!it.value().is_object())
      key.fail("expected a mapping of the base plant's constants to new values");
    const nlohmann::json& base_json = base.json();
    const bool has_constants =
        base_json.contains("constants") && base_json["constants"].is_object();
    for (auto c = it.value().begin(); c != it.value().end(); ++c) {
      if (!has_constants || !base_json["constants"].contains(c.key())) {
        JsonField(c.value(), overrides.file(), key.path() + "." + c.key())
            .fail("the base plant has no constant '" + c.key() + "'");
      }
      merged["constants"][c.key()] = c.value();
    }
  }
  return merged;
}

std::string plant_types_text() {
  std::string out;
  for (const BuiltinType& type : builtin_types()) {
    out += std::string("  ") + type.name + ": " + type.source +
           "\n    presets: " + type.presets.front().name + " (the default, values below)";
    for (std::size_t k = 1; k < type.presets.size(); ++k) {
      const Preset& other = type.presets[k];
      out += std::string(", ") + other.name + " (";
      const char* separator = "";
      for (std::size_t i = 0; i < type.keys.size(); ++i) {
        if (other.values[i] == type.presets.front().values[i])
          continue;
        char item[64];
        std::snprintf(item, sizeof item, "%s%s %.10g", separator, type.keys[i].name,
                      other.values[i]);
        out += item;
        separator = ", ";
      }
      out += ")";
    }
    out += "\n";
    for (std::size_t i = 0; i < type.keys.size(); ++i) {
      const KeyInfo& key = type.keys[i];
      char line[160];
      std::snprintf(line, sizeof line, "      %-14s %-13.10g %s%s\n", key.name,
                    type.presets.front().values[i], key.meaning,
                    key.range == Range::kPositive      ? ", > 0"
                    : key.range == Range::kAtLeastZero ? ", >= 0"
                                                       : "");
      out += line;
    }
  }
  out +=
      "  equations: y^(n) = f(t, x) + g(t, x) u + d written as muparser expressions\n"
      "      keys: order (or relative_degrees and inputs), states, constants, f, g\n";
  return out;
}

void check_plant_at_start(const design::Plant& model, const design::Scenario& scenario,
                          const JsonField& plant) {
  if (const auto* equations = dynamic_cast<const design::EquationPlant*>(&model))
    check_equations_at_start(*equations, scenario, plant);
}

}  // namespace afc::cli
