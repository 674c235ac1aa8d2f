#include "scheme_config.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <utility>
#include <vector>

#include "afc/design/lyapunov.hpp"
#include "afc/design/sim/psi_tracking_meter.hpp"
#include "afc/runtime/schemes/hinf_tracking.hpp"
#include "afc/runtime/schemes/hybrid_petri_fnn.hpp"
#include "afc/runtime/schemes/mimo_regularised_fuzzy.hpp"
#include "afc/runtime/schemes/observer_it2_fnn.hpp"

namespace afc::cli {
namespace {

using io::JsonField;

const char* const kMimo = "mimo_regularised_fuzzy";
const char* const kObserver = "observer_it2_fnn";
const char* const kHybrid = "hybrid_petri_fnn";
const char* const kHinf = "hinf_tracking";

std::string plural(long n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

// The relative degrees of a plant in companion form, or empty.
std::vector<int> degrees_of(const design::Plant& plant) {
  if (const auto* c = dynamic_cast<const design::CompanionPlant*>(&plant))
    return c->relative_degrees();
  return {};
}

// The product of the centre counts of a list of partitions ({centres, ...} or pair sets
// {centre_p, ...}), or 0 when the list is not readable yet (the strict reader then says why).
std::size_t rule_count(const nlohmann::json& sets, const char* centres_key) {
  if (!sets.is_array())
    return 0;
  std::size_t rules = 1;
  for (const auto& s : sets) {
    if (!s.is_object() || !s.contains(centres_key) || !s[centres_key].is_array() ||
        s[centres_key].empty())
      return 0;
    rules *= s[centres_key].size();
    if (rules > 10000000)
      return 0;
  }
  return rules;
}

std::size_t grid_rule_count(const nlohmann::json& controller_or_part) {
  if (!controller_or_part.contains("memberships") ||
      !controller_or_part["memberships"].is_object() ||
      !controller_or_part["memberships"].contains("inputs"))
    return 0;
  return rule_count(controller_or_part["memberships"]["inputs"], "centres");
}

std::size_t grid_input_count(const nlohmann::json& c) {
  if (!c.contains("memberships") || !c["memberships"].is_object() ||
      !c["memberships"].contains("inputs") || !c["memberships"]["inputs"].is_array())
    return 0;
  return c["memberships"]["inputs"].size();
}

// An initial weight matrix of `rows` x `cols` given as one number (every entry), one row of `cols`
// numbers (every rule's row) or in full (`rows` rows). Full matrices are left to the strict reader.
void fill_matrix(nlohmann::json& c, const JsonField& field, const char* key, std::size_t rows,
                 std::size_t cols) {
  if (!c.contains(key) || rows == 0)
    return;
  nlohmann::json& value = c[key];
  const JsonField f = field.at(key);
  nlohmann::json row = nlohmann::json::array();
  if (value.is_number() && !value.is_boolean()) {
    const double v = f.number();
    for (std::size_t j = 0; j < cols; ++j)
      row.push_back(v);
  } else if (value.is_array() && !value.empty() && value[0].is_number()) {
    if (value.size() != cols) {
      f.fail("expected one number, one row of " + std::to_string(cols) +
             " numbers (every rule's row) or " + std::to_string(rows) + " rows of " +
             std::to_string(cols));
    }
    row = value;
  } else {
    return;
  }
  value = nlohmann::json::array();
  for (std::size_t i = 0; i < rows; ++i)
    value.push_back(row);
}

// observer_it2_fnn's theta_f0 / theta_g0 given as one number w: [w_r = w (M), w_l = w (M),
// q_r = q_l = 1/2] for a network of M rules (the specs' q = 1/2, A19).
void fill_network_theta(nlohmann::json& channel, const JsonField& field, const char* sets_key,
                        const char* theta_key) {
  if (!channel.contains(theta_key) || !channel[theta_key].is_number() ||
      channel[theta_key].is_boolean())
    return;
  const std::size_t rules =
      channel.contains(sets_key) ? rule_count(channel[sets_key], "centre_p") : 0;
  if (rules == 0) {
    field.at(theta_key).fail("one number needs the rule count of " + std::string(sets_key) +
                             " (non-empty sets with centres)");
  }
  const double w = field.at(theta_key).number();
  nlohmann::json theta = nlohmann::json::array();
  for (std::size_t k = 0; k < 2 * rules; ++k)
    theta.push_back(w);
  theta.push_back(0.5);
  theta.push_back(0.5);
  channel[theta_key] = theta;
}

// A Lyapunov right-hand side: q (q I, q > 0) or an n x n matrix.
Eigen::MatrixXd read_q(const JsonField& f, Eigen::Index n) {
  if (f.json().is_number() && !f.json().is_boolean())
    return f.positive() * Eigen::MatrixXd::Identity(n, n);
  return f.matrix(n, n);
}

void forbid_computed(const JsonField& c, const char* key, const std::string& from) {
  if (c.has(key)) {
    c.at(key).fail("is computed by afc from " + from +
                   " (docs/config.md); remove it from the config");
  }
}

Eigen::MatrixXd lyapunov_solution(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                  const JsonField& gains) {
  const design::LyapunovResult r = design::solve_continuous_lyapunov(a, q);
  if (!r.ok())
    gains.fail("no Lyapunov solution for these gains: " + r.reason);
  return r.x;
}

}  // namespace

bool is_frozen_layout_scheme(const std::string& scheme) {
  return scheme == kMimo || scheme == kObserver || scheme == kHybrid || scheme == kHinf;
}

void check_plant_fits(const std::string& scheme, const design::Plant& plant,
                      const JsonField& plant_field) {
  const std::vector<int> degrees = degrees_of(plant);
  const int inputs = plant.input_dimension();
  if (scheme == kHinf) {
    if (plant.state_dimension() != 3 || inputs != 1) {
      plant_field.fail(std::string(kHinf) +
                       " controls x = [theta, theta', psi] with one input; this plant has " +
                       plural(plant.state_dimension(), "state") + " and " +
                       plural(inputs, "input"));
    }
    if (!degrees.empty() && degrees != std::vector<int>{2, 1}) {
      plant_field.fail(std::string(kHinf) +
                       " needs relative_degrees [2, 1] (x = [theta, theta', psi] with psi' "
                       "free of u) in an equations plant");
    }
    return;
  }
  if (degrees.empty()) {
    plant_field.fail(scheme +
                     " needs a plant in companion form (outputs with relative degrees, e.g. "
                     "type equations)");
  }
  const long outputs = static_cast<long>(degrees.size());
  if (inputs != outputs) {
    plant_field.fail(scheme + " needs as many inputs as outputs; this plant has " +
                     plural(outputs, "output") + " and " + plural(inputs, "input"));
  }
  const int wanted = scheme == kMimo ? 2 : degrees.front();
  for (int r : degrees) {
    if (r != wanted) {
      plant_field.fail(scheme == kMimo ? std::string(kMimo) + " needs every relative degree to be 2"
                                       : scheme + " needs one relative degree n for every output");
    }
  }
}

io::FrozenFile read_scheme_controller(const JsonField& controller, const design::Plant& plant) {
  const JsonField& c = controller;
  if (!c.json().is_object())
    c.fail("expected a mapping");
  const std::string scheme = c.at("scheme").string();
  const double sample_time = c.at("sample_time").positive();
  nlohmann::json object = c.json();
  object.erase("scheme");
  object.erase("sample_time");
  const std::vector<int> degrees = degrees_of(plant);
  const auto outputs = static_cast<std::size_t>(degrees.empty() ? 1 : degrees.size());
  nlohmann::json dimensions;
  io::LyapunovRightHandSides q;

  if (scheme == kMimo || scheme == kHybrid) {
    const std::size_t rules = grid_rule_count(object);
    fill_matrix(object, c, "theta_f0", rules, outputs);
    fill_matrix(object, c, "theta_g0", rules, outputs * outputs);
    if (scheme == kHybrid) {
      fill_matrix(object, c, "theta_d0", rules, outputs);
      dimensions = {{"outputs", outputs},
                    {"order", degrees.front()},
                    {"inputs", grid_input_count(object)},
                    {"rules", rules}};
    } else {
      dimensions = {{"outputs", outputs}, {"inputs", grid_input_count(object)}, {"rules", rules}};
    }
  } else if (scheme == kObserver) {
    const Eigen::Index n = degrees.front();
    forbid_computed(c, "Pc", "kc and lyapunov_q.controller");
    forbid_computed(c, "Po", "ko and lyapunov_q.observer");
    const JsonField lq = c.at("lyapunov_q");
    lq.require_only({"controller", "observer"});
    q.qc = read_q(lq.at("controller"), n);
    q.qo = read_q(lq.at("observer"), n);
    q.qc_field = lq.at("controller").path();
    q.qo_field = lq.at("observer").path();
    object.erase("lyapunov_q");
    // As seed001_lyapunov: A_c = companion(kc) (last row -kc^T), A_o = shift with first column -ko.
    const Eigen::VectorXd kc = c.at("kc").vector(n), ko = c.at("ko").vector(n);
    Eigen::MatrixXd ac = Eigen::MatrixXd::Zero(n, n), ao = Eigen::MatrixXd::Zero(n, n);
    for (Eigen::Index i = 0; i + 1 < n; ++i)
      ac(i, i + 1) = ao(i, i + 1) = 1.0;
    ac.row(n - 1) = -kc.transpose();
    ao.col(0) = -ko;
    object["Pc"] = io::to_json_rows(lyapunov_solution(ac, q.qc, c.at("kc")));
    object["Po"] = io::to_json_rows(lyapunov_solution(ao, q.qo, c.at("ko")));
    if (object.contains("channels") && object["channels"].is_array()) {
      const JsonField channels = c.at("channels");
      for (std::size_t i = 0; i < object["channels"].size(); ++i) {
        nlohmann::json& ch = object["channels"][i];
        if (!ch.is_object())
          continue;
        fill_network_theta(ch, channels.element(i), "f_sets", "theta_f0");
        fill_network_theta(ch, channels.element(i), "g_sets", "theta_g0");
      }
    }
    dimensions = {{"subsystems", outputs}, {"order", n}};
  } else if (scheme == kHinf) {
    forbid_computed(c, "bt_p", "feedback and lyapunov_q");
    // As seed003_params: Lambda^T P + P Lambda = -Q for the error dynamics of
    // e_bar = [e_theta', e_theta, e_psi] under the feedback F, and B^T P with B = [1 0 1]^T.
    const Eigen::Vector3d f = c.at("feedback").vector(3);
    const Eigen::Matrix3d lambda =
        (Eigen::Matrix3d() << -f[0], -f[1], -f[2], 1, 0, 0, 0, 1, 0).finished();
    const Eigen::MatrixXd p =
        lyapunov_solution(lambda, read_q(c.at("lyapunov_q"), 3), c.at("feedback"));
    const Eigen::Vector3d bt_p = (Eigen::RowVector3d(1, 0, 1) * p).transpose();
    object.erase("lyapunov_q");
    object["bt_p"] = io::to_json_array(bt_p);
    std::size_t rules = 0;
    if (object.contains("fuzzy_neural") && object["fuzzy_neural"].is_object() &&
        object["fuzzy_neural"].value("enabled", false))
      rules = grid_rule_count(object["fuzzy_neural"]);
    // At least 1, so that a missing or empty eps is reported as such by the reader.
    const std::size_t delay_terms =
        object.contains("eps") && object["eps"].is_array() && !object["eps"].empty()
            ? object["eps"].size()
            : 1;
    dimensions = {{"states", 3}, {"delay_terms", delay_terms}, {"rules", rules}};
  } else {
    c.at("scheme").fail("not a scheme frozen as given: '" + scheme + "'");
  }
  try {
    return io::read_controller_object(scheme, JsonField(dimensions, c.file(), "dimensions"),
                                      JsonField(object, c.file(), "controller"), sample_time, q);
  } catch (const io::InputError& e) {
    // The dimensions come from the plant: a size the scheme does not take is the plant's.
    if (e.field().rfind("dimensions", 0) != 0)
      throw;
    throw io::InputError(
        e.file(), "plant",
        "its shape does not fit " + scheme + " (" + e.field() + ": " + e.reason() + ")");
  }
}

namespace {

// A trace column of the simulator's layout: `prefix` alone (one channel) or followed by the
// channel's number (design/sim/simulator.hpp: e, e1, e2, ...; u, u1, ...).
bool is_channel_column(const std::string& name, char prefix) {
  return !name.empty() && name[0] == prefix &&
         std::all_of(name.begin() + 1, name.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The errors r_i - y_i (what the simulator's ise integrates) and inputs at the trace's rows.
void fill_series_from_trace(const design::Trace& trace, tuning::ErrorSeries& series) {
  series = {};
  if (trace.rows.size() >= 2)
    series.spacing = trace.rows[1][0] - trace.rows[0][0];
  for (const auto& row : trace.rows) {
    for (std::size_t c = 0; c < trace.columns.size(); ++c) {
      if (is_channel_column(trace.columns[c], 'e'))
        series.errors.push_back(row[c]);
      else if (is_channel_column(trace.columns[c], 'u'))
        series.inputs.push_back(row[c]);
    }
  }
}

// One run of a scheme's controller; with `series` (and the trace) also the samples ceres_lm fits.
template <typename Controller, typename Params>
design::SimulationResult run_controller(const Params& p, const design::Plant& plant,
                                        const design::Scenario& s,
                                        const design::SimulationOptions& o,
                                        tuning::ErrorSeries* series) {
  Controller controller(p);
  design::SimulationResult result = design::simulate(plant, controller, s, o);
  if (series != nullptr && o.record_trace)
    fill_series_from_trace(result.trace, *series);
  return result;
}

design::SimulationResult run(const runtime::MimoRegularisedFuzzyParams& p,
                             const design::Plant& plant, const design::Scenario& s,
                             const design::SimulationOptions& o, tuning::ErrorSeries* series) {
  return run_controller<runtime::MimoRegularisedFuzzyController<double>>(p, plant, s, o, series);
}
design::SimulationResult run(const runtime::ObserverIt2FnnParams& p, const design::Plant& plant,
                             const design::Scenario& s, const design::SimulationOptions& o,
                             tuning::ErrorSeries* series) {
  return run_controller<runtime::ObserverIt2FnnController<double>>(p, plant, s, o, series);
}
design::SimulationResult run(const runtime::HybridPetriFnnParams& p, const design::Plant& plant,
                             const design::Scenario& s, const design::SimulationOptions& o,
                             tuning::ErrorSeries* series) {
  return run_controller<runtime::HybridPetriFnnController<double>>(p, plant, s, o, series);
}
design::SimulationResult run(const runtime::HInfinityTrackingParams& p, const design::Plant& plant,
                             const design::Scenario& s, const design::SimulationOptions& o,
                             tuning::ErrorSeries* series) {
  runtime::HInfinityTrackingController controller(p);
  design::PsiTrackingMeter meter(controller, p.sample_time, s.transient);
  const bool with_series = series != nullptr && o.record_trace;
  if (with_series)
    meter.record_every(o.trace_every);
  design::SimulationResult result = design::simulate(plant, meter, s, o);
  meter.write_to(result.metrics);
  if (with_series) {
    // The cost measures psi - psi_m (the meter's), not the trace's r - theta.
    fill_series_from_trace(result.trace, *series);
    series->errors = meter.recorded_errors();
  }
  return result;
}
design::SimulationResult run(const runtime::GpRobustFnnParams&, const design::Plant&,
                             const design::Scenario&, const design::SimulationOptions&,
                             tuning::ErrorSeries*) {
  throw std::invalid_argument("scheme: gp_robust_fnn is replayed by its own route");
}

design::SimulationResult simulate_case(const io::FrozenFile& file, const design::Plant& plant,
                                       const design::Scenario& scenario, bool record_trace,
                                       tuning::ErrorSeries* series) {
  design::SimulationOptions o;
  o.record_trace = record_trace;
  return std::visit([&](const auto& p) { return run(p, plant, scenario, o, series); },
                    file.controller);
}

// The config's controller with the candidate's values written at the tunables' paths, read
// through the config's checks (a refused value makes std::invalid_argument, an invalid candidate).
class ConfigSchemeTarget final : public tuning::TuningTarget {
 public:
  explicit ConfigSchemeTarget(const TuneConfig& config)
      : name_(config.name),
        scheme_(config.scheme),
        path_(config.path),
        tree_(config.tree),
        parameters_(config.problem.parameters) {
    for (const auto& p : parameters_)
      paths_.push_back(config.tied_paths.at(p.name));
    cases_.push_back({"nominal", config.problem.plant, config.problem.scenario});
    for (const tuning::TuningCase& v : config.problem.variations)
      cases_.push_back({v.name, v.plant, v.scenario});
    for (const auto& fields : paths_)
      initial_.push_back(tree_.at(tunable_path_pointer(fields.front())).get<double>());
  }

  std::string name() const override { return name_; }
  std::string scheme() const override { return scheme_; }
  std::vector<tuning::TunableParameter> parameters() const override { return parameters_; }
  std::vector<double> initial_values() const override { return initial_; }
  std::vector<std::string> case_names() const override {
    std::vector<std::string> names;
    for (const Case& c : cases_)
      names.push_back(c.name);
    return names;
  }
  tuning::CaseRun run_case(const std::vector<double>& values, std::size_t k,
                           bool record_trace) const override {
    if (k >= cases_.size())
      throw std::invalid_argument("case: index out of range");
    const io::FrozenFile file = controller_of(values);
    tuning::CaseRun out;
    design::SimulationResult r =
        simulate_case(file, *cases_[k].plant, cases_[k].scenario, record_trace, &out.series);
    out.metrics = std::move(r.metrics);
    out.trace = std::move(r.trace);
    out.duration = cases_[k].scenario.duration;
    out.sample_time = cases_[k].scenario.sample_time;
    return out;
  }
  io::FrozenFile freeze(const std::vector<double>& values) const override {
    return controller_of(values);
  }

 private:
  struct Case {
    std::string name;
    std::shared_ptr<const design::Plant> plant;
    design::Scenario scenario;
  };

  io::FrozenFile controller_of(const std::vector<double>& values) const {
    if (values.size() != parameters_.size())
      throw std::invalid_argument("values: expected " + std::to_string(parameters_.size()));
    nlohmann::json candidate = tree_;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i]))
        throw std::invalid_argument(parameters_[i].name + ": must be finite");
      for (const std::string& field : paths_[i])
        candidate[tunable_path_pointer(field)] = values[i];
    }
    try {
      return read_scheme_controller(JsonField(candidate.at("controller"), path_, "controller"),
                                    *cases_.front().plant);
    } catch (const io::InputError& e) {
      throw std::invalid_argument(e.field() + ": " + e.reason());
    }
  }

  std::string name_, scheme_, path_;
  nlohmann::json tree_;
  std::vector<tuning::TunableParameter> parameters_;
  std::vector<std::vector<std::string>> paths_;  ///< the fields each parameter writes
  std::vector<double> initial_;
  std::vector<Case> cases_;
};

}  // namespace

design::SimulationResult simulate_frozen(const io::FrozenFile& file, const design::Plant& plant,
                                         const design::Scenario& scenario, bool record_trace) {
  return simulate_case(file, plant, scenario, record_trace, nullptr);
}

std::unique_ptr<tuning::TuningTarget> make_config_target(const TuneConfig& config) {
  return std::make_unique<ConfigSchemeTarget>(config);
}

tuning::TargetTuning config_target_tuning(const TuneConfig& config) {
  const tuning::TuningProblem& p = config.problem;
  tuning::TargetTuning t;
  t.weights = p.weights;
  t.aggregation = p.aggregation;
  t.cvar_alpha = p.cvar_alpha;
  t.threads = p.threads;
  t.stages = {p.search};
  return t;
}

ExampleTuneRun tune_scheme_config_to_directory(const TuneConfig& config, const std::string& out_dir,
                                               std::ostream& log,
                                               const ExampleTuneOptions& options) {
  namespace fs = std::filesystem;
  if (fs::exists(out_dir) && !fs::is_directory(out_dir))
    throw io::InputError(out_dir, "--out", "exists and is not a directory");
  const std::unique_ptr<tuning::TuningTarget> target = make_config_target(config);
  const tuning::TargetTuning settings = config_target_tuning(config);
  TargetTuneJob job;
  job.title = config.name;
  job.subtitle =
      "scheme " + config.scheme + ", " + std::to_string(target->case_names().size()) + " case(s)";
  job.config_path = config.path;
  job.config_sha256 = config.sha256;
  job.locations = &config.locations;
  job.start_label = "start";
  // The variations' normalised plants and scenarios (the nominal one is the file's scenario).
  job.provenance = {
      {"config", config.path}, {"name", config.name}, {"scenario_cases", config.cases_json}};
  job.scenario = {{"plant", config.plant_json},
                  {"simulation", config.scenario_json},
                  {"cost", cost_to_json(settings.weights)}};
  return tune_target_to_directory(*target, settings, job, out_dir, log, options);
}

SchemeReplay replay_scheme_file(const io::FrozenFile& file, const std::string& source,
                                bool record_trace) {
  const JsonField scenario(file.scenario, source, "scenario");
  if (!file.scenario.is_object() || !file.scenario.contains("plant")) {
    throw io::InputError(source, "scenario",
                         "this " + file.scheme +
                             " file names no seed example (scenario.example) and carries no plant "
                             "and simulation to replay on (afc tune and afc design write them "
                             "from an afc-tune config)");
  }
  scenario.require_only({"plant", "simulation", "cost"});
  const auto plant = read_plant(scenario.at("plant"));
  check_plant_fits(file.scheme, *plant, scenario.at("plant"));
  design::Scenario s = read_scenario(scenario.at("simulation"));
  s.sample_time = std::visit([](const auto& p) { return p.sample_time; }, file.controller);
  const std::string why = s.validate(*plant);
  if (!why.empty())
    scenario.at("simulation").fail(why);
  const tuning::CostWeights weights = read_cost(scenario.at("cost"));
  SchemeReplay replay;
  replay.result = simulate_frozen(file, *plant, s, record_trace);
  replay.cost = tuning::price(replay.result.metrics, s, weights);
  return replay;
}

}  // namespace afc::cli
