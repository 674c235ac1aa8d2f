#include "config.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/io/atomic_file.hpp"
#include "afc/io/sha256.hpp"
#include "afc/tuning/algorithms.hpp"
#include "scenario_cases.hpp"
#include "scheme_config.hpp"
#include "yaml_json.hpp"

namespace afc::cli {
namespace {

using io::JsonField;

design::Signal read_signal(const JsonField& f) {
  f.require_only({"shape", "amplitude", "angular_frequency", "phase", "offset", "seed", "hold",
                  "terms", "rate", "order", "steps"});
  design::Signal s;
  static const design::Signal::Shape kShapes[] = {
      design::Signal::Shape::kConstant,    design::Signal::Shape::kSine,
      design::Signal::Shape::kSquare,      design::Signal::Shape::kUniform,
      design::Signal::Shape::kGaussian,    design::Signal::Shape::kSum,
      design::Signal::Shape::kExponential, design::Signal::Shape::kReferenceModel};
  s.shape = kShapes[f.at("shape").choice({"constant", "sine", "square", "uniform", "gaussian",
                                          "sum", "exponential", "reference_model"})];
  // reference_model: a staircase command [[time, value], ...] through (w / (s + w))^order.
  if (s.shape == design::Signal::Shape::kReferenceModel) {
    if (auto v = f.find("order")) {
      const long order = v->integer();
      if (order < 1 || order > 8)
        v->fail("must lie in [1, 8]");
      s.model_order = static_cast<int>(order);
    }
    const JsonField steps = f.at("steps");
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const JsonField step = steps.element(i);
      if (step.size() != 2)
        step.fail("a step is [time, value]");
      s.steps.emplace_back(step.element(0).number(), step.element(1).number());
      if (i > 0 && s.steps[i].first < s.steps[i - 1].first)
        step.element(0).fail("step times must be non-decreasing");
    }
  } else if (f.has("order") || f.has("steps")) {
    f.at(f.has("order") ? "order" : "steps").fail("only a signal of shape reference_model has it");
  }
  if (auto v = f.find("rate")) {
    if (s.shape != design::Signal::Shape::kExponential)
      v->fail("only a signal of shape exponential has a rate");
    s.rate = v->number();
  }
  if (s.shape == design::Signal::Shape::kSum) {
    const JsonField terms = f.at("terms");
    if (terms.size() == 0)
      terms.fail("a sum needs at least one term");
    for (std::size_t i = 0; i < terms.size(); ++i)
      s.terms.push_back(read_signal(terms.element(i)));
  } else if (f.has("terms")) {
    f.at("terms").fail("only a signal of shape sum has terms");
  }
  if (auto v = f.find("amplitude"))
    s.amplitude = v->number();
  if (auto v = f.find("angular_frequency"))
    s.angular_frequency = v->positive();
  if (auto v = f.find("phase"))
    s.phase = v->number();
  if (auto v = f.find("offset"))
    s.offset = v->number();
  if (auto v = f.find("seed")) {
    const long seed = v->integer();
    if (seed < 0)
      v->fail("must be >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
  }
  if (auto v = f.find("hold"))
    s.hold = v->positive();
  return s;
}

nlohmann::json signal_to_json(const design::Signal& s) {
  static const char* kNames[] = {"constant", "sine", "square",      "uniform",
                                 "gaussian", "sum",  "exponential", "reference_model"};
  nlohmann::json j = {{"shape", kNames[static_cast<int>(s.shape)]},
                      {"amplitude", s.amplitude},
                      {"angular_frequency", s.angular_frequency},
                      {"phase", s.phase},
                      {"offset", s.offset}};
  if (s.shape == design::Signal::Shape::kUniform || s.shape == design::Signal::Shape::kGaussian) {
    j["seed"] = s.seed;
    j["hold"] = s.hold;
  }
  if (s.shape == design::Signal::Shape::kExponential)
    j["rate"] = s.rate;
  if (s.shape == design::Signal::Shape::kReferenceModel) {
    j["order"] = s.model_order;
    j["steps"] = nlohmann::json::array();
    for (const auto& [time, value] : s.steps)
      j["steps"].push_back({time, value});
  }
  if (s.shape == design::Signal::Shape::kSum) {
    j["terms"] = nlohmann::json::array();
    for (const auto& term : s.terms)
      j["terms"].push_back(signal_to_json(term));
  }
  return j;
}

// A single signal under `single`, or a list under `list` (not both); empty when neither is given.
std::vector<design::Signal> read_signals(const JsonField& f, const char* single, const char* list) {
  std::vector<design::Signal> out;
  if (f.has(single) && f.has(list))
    f.at(list).fail(std::string("give either ") + single + " or " + list);
  if (auto one = f.find(single))
    out.push_back(read_signal(*one));
  if (auto many = f.find(list)) {
    for (std::size_t i = 0; i < many->size(); ++i)
      out.push_back(read_signal(many->element(i)));
  }
  return out;
}

design::MembershipGrid read_grid(const JsonField& f) {
  f.require_only({"min", "max", "sets", "width"});
  design::MembershipGrid g;
  g.lower = f.at("min").number();
  g.upper = f.at("max").number();
  const long sets = f.at("sets").integer();
  if (sets < 1 || sets > 64)
    f.at("sets").fail("must lie in [1, 64]");
  g.sets = static_cast<int>(sets);
  if (g.sets > 1 && !(g.upper > g.lower))
    f.at("max").fail("must exceed min");
  if (auto w = f.find("width"))
    g.width = w->positive();
  return g;
}

// The controller section: the design choices of seed 000's Design Algorithm (specs A.8).
design::GpRobustFnnSpec read_controller(const JsonField& c, int order) {
  c.require_only({"scheme", "sample_time", "error_dynamics", "lyapunov_q", "memberships",
                  "initial_consequents", "adaptation", "robust", "b_hat", "nominal_point",
                  "output_limit"});
  if (c.at("scheme").string() != "gp_robust_fnn") {
    std::string known;
    for (const char* name : io::kSchemeNames)
      known += (known.empty() ? "" : ", ") + std::string(name);
    c.at("scheme").fail("unknown scheme '" + c.at("scheme").string() + "' (known: " + known + ")");
  }
  design::GpRobustFnnSpec spec;
  runtime::GpRobustFnnParams& b = spec.base;
  b.order = order;
  b.sample_time = c.at("sample_time").positive();

  const JsonField dyn = c.at("error_dynamics");
  dyn.require_only({"pole_rate", "gain_design"});
  spec.pole_rate = dyn.at("pole_rate").positive();
  if (auto gd = dyn.find("gain_design")) {
    spec.gain_design = gd->choice({"repeated_pole", "lmi"}) == 0 ? design::GainDesign::kRepeatedPole
                                                                 : design::GainDesign::kLmi;
  }
  spec.q = c.at("lyapunov_q").matrix(order, order);

  const JsonField m = c.at("memberships");
  m.require_only({"form", "inputs"});
  b.membership_form = m.at("form").choice({"unit_exponent", "half_exponent"}) == 0
                          ? runtime::GaussianForm::kUnitExponent
                          : runtime::GaussianForm::kHalfExponent;
  const JsonField inputs = m.at("inputs");
  if (inputs.size() != static_cast<std::size_t>(order + 1)) {
    inputs.fail("expected n + 1 = " + std::to_string(order + 1) + " inputs (x_0 then u_0)");
  }
  double rules = 1.0;
  for (std::size_t j = 0; j < inputs.size(); ++j) {
    spec.grids.push_back(read_grid(inputs.element(j)));
    rules *= spec.grids.back().sets;
  }
  if (rules > 1e6)
    inputs.fail("the full grid would have more than 1e6 rules");

  const JsonField init = c.at("initial_consequents");
  init.require_only({"seed", "range", "gain_range"});
  const long seed = init.at("seed").integer();
  if (seed < 0)
    init.at("seed").fail("must be >= 0");
  spec.seed = static_cast<std::uint64_t>(seed);
  const Eigen::VectorXd range = init.at("range").vector(2);
  const Eigen::VectorXd gain = init.at("gain_range").vector(2);
  if (!(range[1] >= range[0]))
    init.at("range").fail("needs [low, high] with low <= high");
  if (!(gain[1] >= gain[0]))
    init.at("gain_range").fail("needs [low, high] with low <= high");
  spec.consequent_low = range[0];
  spec.consequent_high = range[1];
  spec.gain_low = gain[0];
  spec.gain_high = gain[1];

  const JsonField a = c.at("adaptation");
  a.require_only({"law", "learning_rate", "zeta", "radii", "clip_to_outer_radius"});
  b.law = a.at("law").choice({"gradient", "generalized_projection"}) == 0
              ? runtime::AdaptationLaw::kGradient
              : runtime::AdaptationLaw::kGeneralizedProjection;
  b.learning_rate = a.at("learning_rate").positive();
  b.zeta = a.at("zeta").number();
  if (!(b.zeta >= 1.0 && b.zeta <= 2.0))
    a.at("zeta").fail("must lie in [1, 2]");
  b.radii = a.at("radii").vector(order + 2);
  for (Eigen::Index k = 0; k < b.radii.size(); ++k) {
    if (!(b.radii[k] > 0.0))
      a.at("radii").element(static_cast<std::size_t>(k)).fail("must be > 0");
  }
  if (auto clip = a.find("clip_to_outer_radius"))
    b.clip_to_outer_radius = clip->boolean();

  const JsonField r = c.at("robust");
  r.require_only({"switching_gain", "boundary_layer"});
  b.switching_gain = r.at("switching_gain").number_at_least(0.0);
  if (auto bl = r.find("boundary_layer"))
    b.boundary_layer = bl->number_at_least(0.0);

  const JsonField bh = c.at("b_hat");
  bh.require_only({"floor", "projection"});
  b.b_hat_floor = bh.at("floor").positive();
  if (auto proj = bh.find("projection"))
    b.b_hat_projection = proj->boolean();

  const JsonField np = c.at("nominal_point");
  np.require_only({"policy", "x0", "u0"});
  static const runtime::NominalPoint kPolicies[] = {
      runtime::NominalPoint::kAffine, runtime::NominalPoint::kPreviousSample,
      runtime::NominalPoint::kPreviousInput, runtime::NominalPoint::kFixed};
  b.nominal_point =
      kPolicies[np.at("policy").choice({"affine", "previous_sample", "previous_input", "fixed"})];
  if (b.nominal_point == runtime::NominalPoint::kFixed) {
    b.fixed_x0 = np.at("x0").vector(order);
    b.fixed_u0 = np.at("u0").number();
  }
  if (auto limit = c.find("output_limit"))
    b.output_limit = limit->positive();
  return spec;
}

tuning::TunableParameter read_tunable(const JsonField& f) {
  f.require_only({"name", "min", "max", "scale", "paths"});
  tuning::TunableParameter p;
  p.name = f.at("name").string();
  // With `paths` the name is a label and the paths say what moves (checked by the caller).
  bool known = tuning::is_path_tunable(p.name) || f.has("paths");
  for (const auto& n : tuning::tunable_names())
    known = known || n == p.name;
  if (!known) {
    std::string list;
    for (const auto& n : tuning::tunable_names())
      list += (list.empty() ? "" : ", ") + n;
    f.at("name").fail("unknown tunable '" + p.name + "' (known: " + list +
                      ", or the path of a numeric field of the controller section, e.g. "
                      "controller.memberships.inputs[0].width)");
  }
  p.lower = f.at("min").number();
  p.upper = f.at("max").number();
  if (auto s = f.find("scale")) {
    p.scale = s->choice({"linear", "log"}) == 0 ? tuning::Scale::kLinear : tuning::Scale::kLog;
  }
  const std::string why = p.validate();
  if (!why.empty())
    f.fail(why);
  return p;
}

// "controller.memberships.inputs[0].width" -> /controller/memberships/inputs/0/width. Throws
// std::invalid_argument with the reason for a malformed path.
nlohmann::json::json_pointer path_pointer(const std::string& path) {
  std::string pointer;
  std::size_t k = 0;
  while (k < path.size()) {
    const std::size_t end = path.find_first_of(".[", k);
    const std::string key = path.substr(k, end == std::string::npos ? end : end - k);
    if (key.empty())
      throw std::invalid_argument("'" + path + "' is not a field path (empty key)");
    pointer += "/" + key;
    k = end;
    while (k != std::string::npos && k < path.size() && path[k] == '[') {
      const std::size_t close = path.find(']', k);
      const std::string index = close == std::string::npos ? "" : path.substr(k + 1, close - k - 1);
      if (index.empty() || index.find_first_not_of("0123456789") != std::string::npos)
        throw std::invalid_argument("'" + path + "' is not a field path (bad index)");
      pointer += "/" + index;
      k = close + 1;
    }
    if (k != std::string::npos && k < path.size()) {
      if (path[k] != '.')
        throw std::invalid_argument("'" + path + "' is not a field path");
      ++k;
    }
  }
  return nlohmann::json::json_pointer(pointer);
}

// The config's numeric value at `path` (a path tunable); fails on `item` when there is none.
double configured_number(const nlohmann::json& tree, const std::string& path,
                         const JsonField& item) {
  nlohmann::json::json_pointer pointer;
  try {
    pointer = path_pointer(path);
  } catch (const std::invalid_argument& e) {
    item.at("name").fail(e.what());
  }
  if (!tree.contains(pointer)) {
    item.at("name").fail("the config has no field " + path +
                         " (write it with its starting value to tune it)");
  }
  const nlohmann::json& value = tree.at(pointer);
  if (!value.is_number() || value.is_boolean())
    item.at("name").fail(path + " is not a number in the config");
  return value.get<double>();
}

}  // namespace

design::Scenario read_scenario(const JsonField& f) {
  f.require_only({"duration", "plant_step", "initial_state", "reference", "references",
                  "disturbance", "disturbances", "measurement_noise", "transient",
                  "divergence_bound"});
  design::Scenario s;
  s.duration = f.at("duration").positive();
  s.plant_step = f.at("plant_step").positive();
  s.initial_state = f.at("initial_state").vector();
  s.references = read_signals(f, "reference", "references");
  if (s.references.empty())
    f.at("reference").fail("missing");
  for (std::size_t i = 0; i < s.references.size(); ++i) {
    if (!s.references[i].differentiable()) {
      (f.has("reference") ? f.at("reference") : f.at("references").element(i))
          .fail(
              "a reference must be differentiable (constant, sine, exponential or a sum of "
              "these)");
    }
  }
  s.disturbances = read_signals(f, "disturbance", "disturbances");
  if (auto noise = f.find("measurement_noise")) {
    for (std::size_t i = 0; i < noise->size(); ++i)
      s.measurement_noise.push_back(read_signal(noise->element(i)));
    if (s.measurement_noise.size() != static_cast<std::size_t>(s.initial_state.size()))
      noise->fail("needs one signal per state (" + std::to_string(s.initial_state.size()) + ")");
  }
  if (auto t = f.find("transient"))
    s.transient = t->number_at_least(0.0);
  if (auto b = f.find("divergence_bound"))
    s.divergence_bound = b->positive();
  return s;
}

nlohmann::json scenario_to_json(const design::Scenario& s) {
  nlohmann::json references = nlohmann::json::array(), disturbances = nlohmann::json::array();
  for (const auto& r : s.references)
    references.push_back(signal_to_json(r));
  for (const auto& d : s.disturbances)
    disturbances.push_back(signal_to_json(d));
  nlohmann::json out = {{"duration", s.duration},
                        {"plant_step", s.plant_step},
                        {"initial_state", io::to_json_array(s.initial_state)},
                        {"references", references},
                        {"disturbances", disturbances},
                        {"transient", s.transient},
                        {"divergence_bound", s.divergence_bound}};
  // Written only when present, so that files frozen before measurement noise existed replay
  // with an identical scenario object.
  if (!s.measurement_noise.empty()) {
    out["measurement_noise"] = nlohmann::json::array();
    for (const auto& n : s.measurement_noise)
      out["measurement_noise"].push_back(signal_to_json(n));
  }
  return out;
}

tuning::CostWeights read_cost(const JsonField& f) {
  f.require_only({"ise_weight", "effort_weight", "divergence_penalty", "max_abs_u",
                  "max_gain_floor_fraction", "min_p_eigenvalue", "min_lmi_decay_rate"});
  tuning::CostWeights w;
  w.ise = f.at("ise_weight").number_at_least(0.0);
  if (auto e = f.find("effort_weight"))
    w.effort = e->number_at_least(0.0);
  if (auto p = f.find("divergence_penalty"))
    w.divergence_penalty = p->positive();
  if (auto u = f.find("max_abs_u"))
    w.max_abs_u = u->positive();
  if (auto m = f.find("min_p_eigenvalue"))
    w.min_p_eigenvalue = m->number_at_least(0.0);
  if (auto r = f.find("min_lmi_decay_rate"))
    w.min_lmi_decay_rate = r->number_at_least(0.0);
  if (auto g = f.find("max_gain_floor_fraction")) {
    w.max_gain_floor_fraction = g->number_at_least(0.0);
    if (w.max_gain_floor_fraction > 1.0)
      g->fail("must lie in [0, 1]");
  }
  return w;
}

nlohmann::json cost_to_json(const tuning::CostWeights& w) {
  nlohmann::json j = {{"ise_weight", w.ise},
                      {"effort_weight", w.effort},
                      {"divergence_penalty", w.divergence_penalty},
                      {"max_gain_floor_fraction", w.max_gain_floor_fraction},
                      {"min_p_eigenvalue", w.min_p_eigenvalue},
                      {"min_lmi_decay_rate", w.min_lmi_decay_rate}};
  if (std::isfinite(w.max_abs_u))
    j["max_abs_u"] = w.max_abs_u;
  return j;
}

TuneConfig load_tune_config(const std::string& path) {
  return parse_tune_config(io::read_file(path), path);
}

namespace {

// An error of the controller's design, "FIELD: reason" with FIELD relative to the controller
// section, as the config's "controller.FIELD: reason".
io::InputError controller_error(const std::string& path, const std::string& what) {
  const auto colon = what.find(": ");
  const std::string field = colon == std::string::npos ? std::string() : what.substr(0, colon);
  if (field.empty() || field.find(' ') != std::string::npos)
    return io::InputError(path, "controller", what);
  return io::InputError(path, "controller." + field, what.substr(colon + 2));
}

TuneConfig read_tune_config(const nlohmann::json& tree, const std::string& path) {
  TuneConfig config;
  config.path = path;
  const JsonField root(tree, path);
  if (!tree.is_object())
    root.fail("expected a mapping at the top level");
  root.require_only({"format", "version", "name", "plant", "scenario", "controller", "tuning"});
  if (root.at("format").string() != "afc-tune")
    root.at("format").fail("expected \"afc-tune\"");
  if (root.at("version").integer() != 1)
    root.at("version").fail("only version 1 is supported");
  config.name = root.at("name").string();

  tuning::TuningProblem& problem = config.problem;
  config.tree = tree;
  problem.plant = read_plant(root.at("plant"));
  config.plant_json = plant_to_json(root.at("plant"));
  // The four schemes frozen as given read their controller section as a frozen file's
  // controller object (scheme_config.hpp); gp_robust_fnn's is a design.
  if (const JsonField c = root.at("controller"); c.json().is_object() && c.has("scheme") &&
                                                 c.at("scheme").json().is_string() &&
                                                 is_frozen_layout_scheme(c.at("scheme").string()))
    config.scheme = c.at("scheme").string();
  const bool designed = config.scheme == "gp_robust_fnn";
  if (const auto* c = dynamic_cast<const design::CompanionPlant*>(problem.plant.get());
      designed && (!c || c->output_count() != 1 || c->input_dimension() != 1)) {
    root.at("plant").fail(
        "gp_robust_fnn controls a companion-form plant with one input and one output "
        "(inverted_pendulum, flexible_joint_companion, equations with one output)");
  }
  const int order = problem.plant->state_dimension();
  problem.scenario = read_scenario(root.at("scenario"));
  if (designed) {
    problem.spec = read_controller(root.at("controller"), order);
    problem.scenario.sample_time = problem.spec.base.sample_time;
  } else {
    check_plant_fits(config.scheme, *problem.plant, root.at("plant"));
    config.scheme_start = read_scheme_controller(root.at("controller"), *problem.plant);
    problem.scenario.sample_time = root.at("controller").at("sample_time").positive();
  }
  const std::string why = problem.scenario.validate(*problem.plant);
  if (!why.empty()) {
    const auto colon = why.find(':');
    const std::string field = why.substr(0, colon);
    const std::string section = field == "sample_time" ? "controller." : "scenario.";
    throw io::InputError(path, section + field, why.substr(colon + 2));
  }
  check_plant_at_start(*problem.plant, problem.scenario, root.at("plant"));
  config.scenario_json = scenario_to_json(problem.scenario);

  const JsonField t = root.at("tuning");
  t.require_only({"algorithm", "max_evaluations", "max_seconds", "seed", "initial_step", "cost",
                  "parameters", "scenarios", "warm_start"});
  if (auto warm = t.find("warm_start")) {
    static const tuning::WarmStart kWarmStarts[] = {tuning::WarmStart::kNone,
                                                    tuning::WarmStart::kIdentification};
    problem.warm_start = kWarmStarts[warm->choice({"none", "identification"})];
    if (!designed && problem.warm_start != tuning::WarmStart::kNone)
      warm->fail("identification warm-starts gp_robust_fnn's consequents only");
  }
  if (auto sc = t.find("scenarios")) {
    sc->require_only({"mass_scales", "cases", "aggregate", "cvar_alpha", "threads"});
    problem.variations =
        read_variations(*sc, root.at("plant"), root.at("scenario"),
                        {"nominal", problem.plant, problem.scenario}, config.cases_json);
    if (auto agg = sc->find("aggregate")) {
      static const tuning::Aggregation kKinds[] = {
          tuning::Aggregation::kMean, tuning::Aggregation::kWorst, tuning::Aggregation::kCvar};
      problem.aggregation = kKinds[agg->choice({"mean", "worst", "cvar"})];
    }
    if (auto alpha = sc->find("cvar_alpha")) {
      problem.cvar_alpha = alpha->positive();
      if (problem.cvar_alpha > 1.0)
        alpha->fail("must lie in (0, 1]");
    }
    if (auto threads = sc->find("threads")) {
      const long n = threads->integer();
      if (n < 1 || n > 256)
        threads->fail("must lie in [1, 256]");
      problem.threads = static_cast<int>(n);
    }
  }
  // Every case's plant must fit the scheme (the controller is read once, for case 0's plant).
  for (const tuning::TuningCase& v : problem.variations) {
    if (designed)
      break;
    try {
      check_plant_fits(config.scheme, *v.plant, root.at("plant"));
    } catch (const io::InputError& e) {
      t.at("scenarios").fail("case '" + v.name + "': " + e.reason());
    }
    if (v.plant->state_dimension() != problem.plant->state_dimension() ||
        v.plant->input_dimension() != problem.plant->input_dimension())
      t.at("scenarios").fail("case '" + v.name + "': its plant has another shape than plant's");
  }
  problem.search.algorithm = t.at("algorithm").string();
  if (!tuning::is_tuning_algorithm(problem.search.algorithm)) {
    t.at("algorithm").fail(tuning::unknown_algorithm_reason(problem.search.algorithm, false));
  }
  if (!designed && problem.search.algorithm == "ipopt") {
    t.at("algorithm")
        .fail("ipopt needs the exact gradient of the simulated cost, which afc computes for "
              "gp_robust_fnn only (forward-mode AD through its design and the plant); scheme " +
              config.scheme +
              " is tuned by ipopt_fd (Ipopt with central-difference gradients), ceres_lm or a "
              "derivative-free NLopt algorithm");
  }
  if (!designed && problem.search.algorithm == "ceres_lm" && !problem.variations.empty()) {
    t.at("algorithm")
        .fail("ceres_lm fits the nominal case's error series; it does not price "
              "tuning.scenarios (use ipopt_fd or an NLopt algorithm)");
  }
  if (problem.search.algorithm == "ipopt" &&
      !dynamic_cast<const design::InvertedPendulum*>(problem.plant.get())) {
    t.at("algorithm")
        .fail(
            "ipopt differentiates through the plant, which only plant type inverted_pendulum "
            "supports; use ipopt_fd, ceres_lm or an NLopt algorithm");
  }
  const long evals = t.at("max_evaluations").integer();
  if (evals < 1 || evals > 1000000)
    t.at("max_evaluations").fail("must lie in [1, 1000000]");
  problem.search.max_evaluations = static_cast<int>(evals);
  if (auto s = t.find("max_seconds"))
    problem.search.max_seconds = s->positive();
  if (auto s = t.find("seed")) {
    const long seed = s->integer();
    if (seed < 0)
      s->fail("must be >= 0");
    problem.search.seed = static_cast<unsigned>(seed);
  }
  if (auto s = t.find("initial_step"))
    problem.search.initial_step = s->positive();
  problem.weights = read_cost(t.at("cost"));
  const JsonField params = t.at("parameters");
  if (params.size() == 0)
    params.fail("name at least one parameter to tune");
  for (std::size_t i = 0; i < params.size(); ++i) {
    const JsonField item = params.element(i);
    tuning::TunableParameter p = read_tunable(item);
    if (auto paths = item.find("paths")) {
      // One tunable written into several fields (e.g. lambda[0] and lambda[1] kept equal).
      if (designed)
        paths->fail("tied paths are for the schemes frozen as given, not gp_robust_fnn");
      if (paths->size() == 0)
        paths->fail("name at least one field");
      std::vector<std::string> fields;
      double start = 0.0;
      for (std::size_t k = 0; k < paths->size(); ++k) {
        const JsonField path_item = paths->element(k);
        const std::string field = path_item.string();
        if (!tuning::is_path_tunable(field))
          path_item.fail("'" + field + "' is not a path into the controller section");
        const nlohmann::json one = {{"name", field}};
        double value = 0.0;
        try {
          value = configured_number(tree, field, JsonField(one, path, path_item.path()));
        } catch (const io::InputError& e) {
          path_item.fail(e.reason());  // the path's own place, not a made-up ".name"
        }
        if (k > 0 && value != start)
          path_item.fail("tied fields must start at one value (" + fields.front() + " holds " +
                         std::to_string(start) + ")");
        start = value;
        fields.push_back(field);
      }
      config.tied_paths[p.name] = fields;
    } else if (!designed) {
      config.tied_paths[p.name] = {p.name};
    }
    if (!designed && !item.has("paths") && !tuning::is_path_tunable(p.name)) {
      item.at("name").fail("scheme " + config.scheme +
                           " tunes fields of the controller section by their path (e.g. "
                           "controller.eta_f, controller.lambda[0]), not '" +
                           p.name + "'");
    }
    for (const auto& other : problem.parameters) {
      if (other.name == p.name)
        item.at("name").fail("'" + p.name + "' is listed twice");
    }
    const double start =
        !designed ? configured_number(tree, config.tied_paths.at(p.name).front(), item)
        : tuning::is_path_tunable(p.name) ? configured_number(tree, p.name, item)
                                          : tuning::tunable_value(problem.spec, p.name);
    if (!(start >= p.lower && start <= p.upper)) {
      item.fail("the controller's value of " + p.name + " lies outside [min, max]");
    }
    if (p.name == "zeta" && (p.lower < 1.0 || p.upper > 2.0))
      item.fail("zeta must stay in [1, 2]");
    problem.parameters.push_back(p);
  }
  // Path tunables: each candidate's spec is read again from the controller section with its
  // values written in, so every check of the config applies to it (a value the reader refuses
  // makes an invalid candidate, priced as such, never a crash).
  if (!designed) {
    // Checked once more as a whole through the target that will tune it.
    return config;
  }
  bool any_path = false;
  for (const auto& p : problem.parameters)
    any_path = any_path || tuning::is_path_tunable(p.name);
  if (any_path) {
    if (problem.search.algorithm == "ipopt") {
      t.at("algorithm")
          .fail(
              "ipopt differentiates through the named tunables only; use ipopt_fd, ceres_lm or an "
              "NLopt algorithm with path tunables");
    }
    const nlohmann::json configured = tree;
    problem.configured_path_value = [configured](const std::string& name) {
      return configured.at(path_pointer(name)).get<double>();
    };
    problem.spec_with_paths = [configured, path, order](const tuning::PathValues& values) {
      nlohmann::json candidate = configured;
      for (const auto& [name, value] : values)
        candidate[path_pointer(name)] = value;
      try {
        return read_controller(JsonField(candidate.at("controller"), path, "controller"), order);
      } catch (const io::InputError& e) {
        throw std::invalid_argument(e.field() + ": " + e.reason());
      }
    };
  }
  // The starting design must be sound before anything runs (no output is written otherwise).
  try {
    design::design_gp_robust_fnn(problem.spec);
  } catch (const std::exception& e) {
    // The design names fields of the controller section ("lyapunov_q: reason").
    throw controller_error(path, e.what());
  }
  return config;
}

}  // namespace

nlohmann::json::json_pointer tunable_path_pointer(const std::string& path) {
  return path_pointer(path);
}

TuneConfig parse_tune_config(const std::string& text, const std::string& path) {
  const YamlDocument document = parse_yaml_document(text, path);
  TuneConfig config = document.read_located([&] { return read_tune_config(document.tree, path); });
  config.sha256 = io::sha256_hex(text);
  config.locations = document.locations;
  return config;
}

}  // namespace afc::cli
