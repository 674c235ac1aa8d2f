#include "commands.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <optional>
#include <sstream>

#include "afc/design/sim/simulator.hpp"
#include "afc/examples/tuning_targets.hpp"
#include "afc/io/atomic_file.hpp"
#include "afc/io/input_error.hpp"
#include "afc/io/json_field.hpp"
#include "afc/tuning/progress_line.hpp"
#include "config.hpp"
#include "number_text.hpp"
#include "plots.hpp"
#include "report_figures.hpp"
#include "scheme_config.hpp"

#ifndef AFC_VERSION
#define AFC_VERSION "unknown"
#endif

namespace afc::cli {
namespace {

using number_text::exact;

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

nlohmann::json metrics_to_json(const design::Metrics& m, double cost) {
  return {{"cost", cost},
          {"ise", m.ise},
          {"iae", m.iae},
          {"max_error_after_transient", m.max_error_after_transient},
          {"max_abs_u", m.max_abs_u},
          {"control_energy", m.control_energy},
          {"simulated_time", m.simulated_time},
          {"diverged", m.diverged},
          {"fault_samples", m.fault_samples},
          {"gain_floor_samples", m.gain_floor_samples},
          {"saturated_samples", m.saturated_samples},
          {"max_parameter_norms", m.max_parameter_norms}};
}

std::string convergence_csv(const tuning::TuningProblem& problem, const tuning::SearchResult& s) {
  std::ostringstream out;
  out << "evaluation,cost,best_cost";
  for (const auto& p : problem.parameters)
    out << "," << p.name;
  out << "\n";
  for (const auto& r : s.history) {
    out << r.evaluation << "," << exact(r.cost) << "," << exact(r.best_cost);
    for (double v : r.values)
      out << "," << exact(v);
    out << "\n";
  }
  return out.str();
}

std::string summary_text(const TuneConfig& config, const tuning::TuningOutcome& o) {
  std::ostringstream out;
  out << "afc tune: " << config.name << " (" << config.path << ")\n";
  out << "optimiser: " << config.problem.search.algorithm << ", " << o.search.evaluations
      << " evaluations, " << o.search.stop_reason << ", " << exact(o.seconds) << " s\n";
  if (o.search.replayed_evaluations > 0) {
    out << "resumed: " << o.search.replayed_evaluations << " evaluations replayed from "
        << kCheckpointFileName << "\n";
  }
  out << "\n";
  out << "parameter            start                  tuned\n";
  for (std::size_t i = 0; i < config.problem.parameters.size(); ++i) {
    char line[160];
    std::snprintf(line, sizeof line, "%-20s %-22.15g %.15g\n",
                  config.problem.parameters[i].name.c_str(), o.initial_values[i], o.best_values[i]);
    out << line;
  }
  if (!config.problem.variations.empty()) {
    out << "\ncost over " << o.best.case_costs.size() << " cases (nominal first):\n";
    out << "  cases: nominal";
    for (const tuning::TuningCase& c : config.problem.variations)
      out << " " << c.name;
    out << "\n";
    out << "  start: " << exact(o.initial.cost) << " from";
    for (double c : o.initial.case_costs)
      out << " " << exact(c);
    out << "\n  tuned: " << exact(o.best.cost) << " from";
    for (double c : o.best.case_costs)
      out << " " << exact(c);
    out << "\n";
  }
  out << "\nstarting configuration (nominal case):\n"
      << format_metrics(o.initial.metrics, o.initial.nominal_cost);
  out << "\ntuned configuration (nominal case):\n"
      << format_metrics(o.best.metrics, o.best.nominal_cost);
  return out.str();
}

// Rows "quantity, value..." of the metrics a reader compares between runs.
void add_metric_rows(ReportTable& table, const std::vector<const design::Metrics*>& runs,
                     const std::vector<double>& costs) {
  auto row = [&](const std::string& name, auto value) {
    std::vector<std::string> cells{name};
    for (std::size_t i = 0; i < runs.size(); ++i)
      cells.push_back(value(i));
    table.rows.push_back(cells);
  };
  row("cost", [&](std::size_t i) { return exact(costs[i]); });
  row("ISE", [&](std::size_t i) { return exact(runs[i]->ise); });
  row("IAE", [&](std::size_t i) { return exact(runs[i]->iae); });
  row("max |e| after the transient",
      [&](std::size_t i) { return exact(runs[i]->max_error_after_transient); });
  row("max |u|", [&](std::size_t i) { return exact(runs[i]->max_abs_u); });
  row("control energy", [&](std::size_t i) { return exact(runs[i]->control_energy); });
  row("simulated time [s]", [&](std::size_t i) { return exact(runs[i]->simulated_time); });
  row("diverged", [&](std::size_t i) { return std::string(runs[i]->diverged ? "yes" : "no"); });
  row("saturated samples",
      [&](std::size_t i) { return std::to_string(runs[i]->saturated_samples); });
  row("ITAE", [&](std::size_t i) { return exact(runs[i]->itae); });
  row("RMS e", [&](std::size_t i) { return exact(runs[i]->rms_error); });
  row("RMS u", [&](std::size_t i) { return exact(runs[i]->rms_u); });
  row("total variation of u", [&](std::size_t i) { return exact(runs[i]->u_total_variation); });
  row("saturation fraction", [&](std::size_t i) { return exact(runs[i]->saturation_fraction); });
  // Observer errors only for controllers with a state estimate (empty cell for the others).
  const bool any_observer = std::any_of(
      runs.begin(), runs.end(), [](const design::Metrics* m) { return m->observer_samples > 0; });
  if (any_observer) {
    auto observed = [&](double design::Metrics::*field) {
      return [&runs, field](std::size_t i) {
        return runs[i]->observer_samples > 0 ? exact(runs[i]->*field) : std::string();
      };
    };
    row("max ||x - x_hat||", observed(&design::Metrics::max_observer_error));
    row("RMS ||x - x_hat||", observed(&design::Metrics::rms_observer_error));
  }
}

ReportTable tune_table(const TuneConfig& config, const tuning::TuningOutcome& o) {
  ReportTable table;
  table.header = {"quantity", "start", "tuned"};
  for (std::size_t i = 0; i < config.problem.parameters.size(); ++i) {
    table.rows.push_back({"parameter " + config.problem.parameters[i].name,
                          exact(o.initial_values[i]), exact(o.best_values[i])});
  }
  if (!config.problem.variations.empty()) {
    table.rows.push_back(
        {"aggregate cost over the cases", exact(o.initial.cost), exact(o.best.cost)});
    for (std::size_t k = 0; k < o.best.case_costs.size(); ++k) {
      const std::string name = k == 0 ? "nominal" : config.problem.variations[k - 1].name;
      const std::string start =
          k < o.initial.case_costs.size() ? exact(o.initial.case_costs[k]) : std::string();
      table.rows.push_back({"cost, case " + name, start, exact(o.best.case_costs[k])});
    }
  }
  add_metric_rows(table, {&o.initial.metrics, &o.best.metrics},
                  {o.initial.nominal_cost, o.best.nominal_cost});
  table.rows.push_back({"evaluations", "", std::to_string(o.search.evaluations)});
  return table;
}

// The cases a run was priced on, for the frozen file: names and costs, and each variation's
// normalised plant and scenario (the nominal one is the file's scenario block).
nlohmann::json recorded_cases(const TuneConfig& config, const tuning::TuningOutcome& o) {
  nlohmann::json cases = nlohmann::json::array();
  for (std::size_t k = 0; k < o.best.case_costs.size(); ++k) {
    nlohmann::json c = k == 0 ? nlohmann::json{{"name", "nominal"}} : config.cases_json.at(k - 1);
    if (k < o.initial.case_costs.size())  // empty when the start could not be priced
      c["starting_cost"] = o.initial.case_costs[k];
    c["cost"] = o.best.case_costs[k];
    cases.push_back(std::move(c));
  }
  return cases;
}

}  // namespace

std::string format_metrics(const design::Metrics& m, double cost) {
  std::ostringstream out;
  out << "  cost: " << exact(cost) << "\n";
  out << "  ise: " << exact(m.ise) << "\n";
  out << "  iae: " << exact(m.iae) << "\n";
  out << "  itae: " << exact(m.itae) << "\n";
  out << "  rms_error: " << exact(m.rms_error) << "\n";
  out << "  max_error_after_transient: " << exact(m.max_error_after_transient) << "\n";
  out << "  max_abs_u: " << exact(m.max_abs_u) << "\n";
  out << "  control_energy: " << exact(m.control_energy) << "\n";
  out << "  rms_u: " << exact(m.rms_u) << "\n";
  out << "  u_total_variation: " << exact(m.u_total_variation) << "\n";
  out << "  simulated_time: " << exact(m.simulated_time) << "\n";
  out << "  diverged: " << (m.diverged ? "true" : "false") << "\n";
  out << "  controller_samples: " << m.controller_samples << "\n";
  out << "  fault_samples: " << m.fault_samples << "\n";
  out << "  gain_floor_samples: " << m.gain_floor_samples << "\n";
  out << "  saturated_samples: " << m.saturated_samples << "\n";
  out << "  saturation_fraction: " << exact(m.saturation_fraction) << "\n";
  // Only controllers with a state estimate (an observer) have an observer error.
  if (m.observer_samples > 0) {
    out << "  observer_samples: " << m.observer_samples << "\n";
    out << "  max_observer_error: " << exact(m.max_observer_error) << "\n";
    out << "  rms_observer_error: " << exact(m.rms_observer_error) << "\n";
  }
  out << "  max_parameter_norms:";
  for (double v : m.max_parameter_norms)
    out << " " << exact(v);
  out << "\n";
  return out.str();
}

TuneRun tune_to_directory(const std::string& config_path, const std::string& out_dir,
                          std::ostream& log, bool plots) {
  TuneOptions options;
  options.plots = plots;
  return tune_to_directory(config_path, out_dir, log, options);
}

TuneRun tune_to_directory(const std::string& config_path, const std::string& out_dir,
                          std::ostream& log, const TuneOptions& options) {
  const bool plots = options.plots;
  TuneConfig config = load_tune_config(config_path);
  // Checked before the tuning runs, not after: an output path that is an existing file.
  if (std::filesystem::exists(out_dir) && !std::filesystem::is_directory(out_dir))
    throw io::InputError(out_dir, "--out", "exists and is not a directory");
  tuning::SearchOptions& search = config.problem.search;
  search.checkpoint.path = (std::filesystem::path(out_dir) / kCheckpointFileName).string();
  search.checkpoint.resume = options.resume;
  search.checkpoint.source_sha256 = config.sha256;
  search.stop_requested = options.stop_requested;
  std::optional<tuning::ProgressLine> progress;
  if (options.progress != nullptr) {
    progress.emplace(*options.progress);
    search.on_progress = [&progress](const tuning::SearchProgress& p) { progress->update(p); };
  }
  TuneRun run;
  try {
    log << "afc tune: " << config.name << ": " << config.problem.parameters.size()
        << " parameters, up to " << config.problem.search.max_evaluations << " evaluations of "
        << config.problem.scenario.duration << " s simulations";
    if (std::isfinite(search.max_seconds))
      log << ", at most " << search.max_seconds << " s";
    log << (options.resume ? ", resuming from " + search.checkpoint.path : std::string()) << "\n";
    log.flush();
    run.outcome = tuning::tune(config.problem);
  } catch (const std::invalid_argument& e) {
    // tune() names the field; the config is the file at fault.
    const std::string what = e.what();
    const auto colon = what.find(": ");
    throw config.locations.locate(
        io::InputError(config_path, what.substr(0, colon),
                       colon == std::string::npos ? what : what.substr(colon + 2)));
  }
  const tuning::TuningOutcome& o = run.outcome;
  if (!o.best.valid)
    throw std::runtime_error("tuning produced no valid controller: " + o.best.failure);

  io::FrozenFile& f = run.frozen;
  f.controller = o.best.design.params;
  f.certificate = o.best.design.certificate;
  nlohmann::json tuned = nlohmann::json::object();
  for (std::size_t i = 0; i < config.problem.parameters.size(); ++i) {
    tuned[config.problem.parameters[i].name] = o.best_values[i];
  }
  f.provenance = {{"afc_version", AFC_VERSION},
                  {"created", utc_now()},
                  {"config", config.path},
                  {"config_sha256", config.sha256},
                  {"example", config.name},
                  {"optimiser", config.problem.search.algorithm},
                  {"optimiser_seed", config.problem.search.seed},
                  {"consequent_seed", config.problem.spec.seed},
                  {"evaluations", o.search.evaluations},
                  {"stop_reason", o.search.stop_reason},
                  {"replayed_evaluations", o.search.replayed_evaluations},
                  {"seconds", o.seconds},
                  {"tuned_values", tuned},
                  {"nominal_metrics", metrics_to_json(o.best.metrics, o.best.nominal_cost)},
                  {"scenario_costs", o.best.case_costs},
                  {"scenario_cases", recorded_cases(config, o)},
                  {"aggregate_cost", o.best.cost},
                  {"starting_cost", o.initial.cost}};
  f.scenario = {{"plant", config.plant_json},
                {"simulation", config.scenario_json},
                {"cost", cost_to_json(config.problem.weights)}};

  std::filesystem::create_directories(out_dir);
  run.params_path = (std::filesystem::path(out_dir) / "params.afc.json").string();
  io::write_file_atomically((std::filesystem::path(out_dir) / "trace.csv").string(),
                            o.best.trace.to_csv());
  io::write_file_atomically((std::filesystem::path(out_dir) / "convergence.csv").string(),
                            convergence_csv(config.problem, o.search));
  const std::string summary = summary_text(config, o);
  io::write_file_atomically((std::filesystem::path(out_dir) / "summary.txt").string(), summary);
  io::save_frozen_file(run.params_path, f);
  if (plots || options.report) {
    RunFigures figures;
    figures.title = config.name;
    figures.trace_csv = (std::filesystem::path(out_dir) / "trace.csv").string();
    figures.columns = o.best.trace.columns;
    figures.convergence_csv = (std::filesystem::path(out_dir) / "convergence.csv").string();
    add_frozen_bounds(f, figures);
    figures.control_bounds.push_back({config.problem.weights.max_abs_u, "max|u| constraint"});
    if (options.report) {
      write_run_report(out_dir, "afc tune: " + config.name, figures, tune_table(config, o), summary,
                       log);
    } else {
      for (const Figure& figure : draw_run_figures(figures, out_dir, {FigureFormat::kPng}))
        log << "wrote " << figure.paths.front() << "\n";
    }
  }
  log << summary;
  log << "wrote " << run.params_path << " (and trace.csv, convergence.csv, summary.txt; the "
      << "evaluations are logged in " << kCheckpointFileName << ")\n";
  return run;
}

nlohmann::json controller_part(const io::FrozenFile& file) {
  nlohmann::json j = io::to_json(file);
  return {{"scheme", j["scheme"]},
          {"sample_time", j["sample_time"]},
          {"dimensions", j["dimensions"]},
          {"controller", j["controller"]},
          {"certificate", j["certificate"]}};
}

namespace {

// The values a seed example's frozen file was made from: the tuned values afc tune records, or the
// paper's (afc design on the example's tune file records no values: it froze the start).
std::vector<double> example_values(const io::FrozenFile& frozen, const tuning::TuningTarget& target,
                                   const std::string& params_path) {
  const nlohmann::json& provenance = frozen.provenance;
  if (!provenance.is_object() || !provenance.contains("tuned_values"))
    return target.initial_values();
  const io::JsonField recorded(provenance.at("tuned_values"), params_path,
                               "provenance.tuned_values");
  std::vector<double> values;
  for (const tuning::TunableParameter& p : target.parameters())
    values.push_back(recorded.at(p.name).number());
  return values;
}

// A seed example's frozen file (afc tune or afc design on an afc-tune-example file) names its
// example and case instead of carrying a plant: the registered target rebuilds the controller from
// the recorded values and simulates the case with the runtime scheme. The replay first checks that
// those values give exactly the file's controller, so what runs is what the file holds.
Replay replay_example_file(const std::string& params_path, Replay replay, bool record_trace) {
  const io::JsonField scenario(replay.frozen.scenario, params_path, "scenario");
  scenario.require_only({"example", "case"});
  const std::string name = scenario.at("example").string();
  const examples::TuningExample* example = nullptr;
  try {
    example = &examples::find_tuning_example(name);
  } catch (const std::invalid_argument& e) {
    scenario.at("example").fail(e.what());
  }
  const std::unique_ptr<tuning::TuningTarget> target = example->make_target();
  const std::vector<std::string> cases = target->case_names();
  const std::string case_name = scenario.at("case").string();
  const auto found = std::find(cases.begin(), cases.end(), case_name);
  if (found == cases.end())
    scenario.at("case").fail("not a case of " + name);
  const std::vector<double> values = example_values(replay.frozen, *target, params_path);
  if (controller_part(target->freeze(values)) != controller_part(replay.frozen)) {
    throw io::InputError(params_path, "provenance.tuned_values",
                         "these values do not give the file's controller with example " + name +
                             " (edited file, or another afc version)");
  }
  const std::size_t k = static_cast<std::size_t>(found - cases.begin());
  const tuning::CaseRun run = target->run_case(values, k, record_trace);
  replay.result.metrics = run.metrics;
  replay.result.trace = run.trace;
  // Priced with the weights the tuning used (recorded in the provenance), else the example's own.
  tuning::CostWeights weights = example->default_settings().weights;
  if (replay.frozen.provenance.is_object() && replay.frozen.provenance.contains("cost_weights")) {
    weights = read_cost(io::JsonField(replay.frozen.provenance.at("cost_weights"), params_path,
                                      "provenance.cost_weights"));
  }
  design::Scenario priced;
  priced.duration = run.duration;
  priced.sample_time = run.sample_time;
  replay.cost = tuning::price(run.metrics, priced, weights);
  return replay;
}

}  // namespace

Replay replay_frozen_file(const std::string& params_path, bool record_trace) {
  Replay replay;
  replay.frozen = io::load_frozen_file(params_path);
  if (replay.frozen.scenario.is_object() && replay.frozen.scenario.contains("example"))
    return replay_example_file(params_path, std::move(replay), record_trace);
  if (replay.frozen.scheme != "gp_robust_fnn") {
    // Tuned or designed from an afc-tune config of that scheme (scheme_config.hpp).
    SchemeReplay run = replay_scheme_file(replay.frozen, params_path, record_trace);
    replay.result = std::move(run.result);
    replay.cost = run.cost;
    return replay;
  }
  const runtime::GpRobustFnnParams& frozen =
      io::parameters<runtime::GpRobustFnnParams>(replay.frozen, params_path);
  const io::JsonField scenario(replay.frozen.scenario, params_path, "scenario");
  scenario.require_only({"plant", "simulation", "cost"});
  const auto plant = read_plant(scenario.at("plant"));
  design::Scenario s = read_scenario(scenario.at("simulation"));
  s.sample_time = frozen.sample_time;
  const std::string why = s.validate(*plant);
  if (!why.empty())
    scenario.at("simulation").fail(why);
  if (plant->state_dimension() != frozen.order) {
    scenario.at("plant").fail("its order does not match the controller's");
  }
  const tuning::CostWeights weights = read_cost(scenario.at("cost"));
  runtime::GpRobustFnnController<double> controller(frozen);
  design::SimulationOptions options;
  options.record_trace = record_trace;
  replay.result = design::simulate(*plant, controller, s, options);
  replay.cost = tuning::price(replay.result.metrics, s, weights);
  return replay;
}

std::string write_replay_report(const std::string& params_path, const Replay& replay,
                                const std::string& out_dir, std::ostream& log) {
  if (std::filesystem::exists(out_dir) && !std::filesystem::is_directory(out_dir))
    throw io::InputError(out_dir, "--report", "exists and is not a directory");
  std::filesystem::create_directories(out_dir);
  RunFigures figures;
  figures.title = std::filesystem::path(params_path).filename().string();
  figures.trace_csv = (std::filesystem::path(out_dir) / "trace.csv").string();
  figures.columns = replay.result.trace.columns;
  io::write_file_atomically(figures.trace_csv, replay.result.trace.to_csv());
  add_frozen_bounds(replay.frozen, figures);
  // The frozen file's scenario carries the cost (a seed example's file: its provenance), and with
  // it the max |u| constraint if any.
  const nlohmann::json* cost = nullptr;
  if (replay.frozen.scenario.contains("cost"))
    cost = &replay.frozen.scenario.at("cost");
  else if (replay.frozen.provenance.is_object() &&
           replay.frozen.provenance.contains("cost_weights"))
    cost = &replay.frozen.provenance.at("cost_weights");
  if (cost != nullptr && cost->contains("max_abs_u") && cost->at("max_abs_u").is_number() &&
      cost->at("max_abs_u").get<double>() > 0.0)
    figures.control_bounds.push_back({cost->at("max_abs_u").get<double>(), "max|u| constraint"});
  ReportTable table;
  table.header = {"quantity", "replay"};
  table.rows.push_back({"frozen file", params_path});
  table.rows.push_back({"scheme", replay.frozen.scheme});
  add_metric_rows(table, {&replay.result.metrics}, {replay.cost});
  const std::string details =
      "afc simulate: " + params_path + "\n" + format_metrics(replay.result.metrics, replay.cost);
  return write_run_report(out_dir, "afc simulate: " + params_path, figures, table, details, log);
}

}  // namespace afc::cli
