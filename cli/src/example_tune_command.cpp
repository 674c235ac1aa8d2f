#include "example_tune_command.hpp"

#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>

#include "afc/examples/tuning_targets.hpp"
#include "afc/io/atomic_file.hpp"
#include "afc/io/input_error.hpp"
#include "afc/io/json_field.hpp"
#include "afc/io/sha256.hpp"
#include "afc/tuning/algorithms.hpp"
#include "afc/tuning/progress_line.hpp"
#include "config.hpp"
#include "number_text.hpp"
#include "report_figures.hpp"
#include "yaml_json.hpp"

namespace afc::cli {
namespace {

using number_text::exact;

using io::JsonField;

tuning::SearchOptions read_stage(const JsonField& f) {
  f.require_only({"algorithm", "max_evaluations", "seed", "initial_step", "relative_tolerance",
                  "max_seconds"});
  tuning::SearchOptions s;
  s.algorithm = f.at("algorithm").string();
  if (!tuning::is_derivative_free_algorithm(s.algorithm)) {
    f.at("algorithm").fail(tuning::unknown_algorithm_reason(s.algorithm, true));
  }
  const long evaluations = f.at("max_evaluations").integer();
  if (evaluations < 1 || evaluations > 1000000)
    f.at("max_evaluations").fail("must lie in [1, 1000000]");
  s.max_evaluations = static_cast<int>(evaluations);
  if (auto seed = f.find("seed")) {
    const long v = seed->integer();
    if (v < 0 || v > 0xffffffffL)
      seed->fail("must lie in [0, 2^32 - 1]");
    s.seed = static_cast<unsigned>(v);
  }
  if (auto step = f.find("initial_step")) {
    s.initial_step = step->positive();
    if (s.initial_step > 1.0)
      step->fail("must lie in (0, 1] (unit coordinates)");
  }
  if (auto tol = f.find("relative_tolerance"))
    s.relative_tolerance = tol->positive();
  if (auto t = f.find("max_seconds"))
    s.max_seconds = t->positive();
  return s;
}

std::string stage_log_name(std::size_t k) {
  return "checkpoint-stage" + std::to_string(k + 1) + ".jsonl";
}

std::string case_table(const tuning::TuningTarget& target, const tuning::TargetOutcome& o,
                       const std::string& start) {
  std::ostringstream out;
  const std::vector<std::string> names = target.case_names();
  char head[256];
  std::snprintf(head, sizeof head, "%-29s %-23s %-23s %-23s %s\n", "case",
                (start + " cost").c_str(), "tuned cost", (start + " max|u|").c_str(),
                "tuned max|u|");
  out << head;
  for (std::size_t k = 0; k < names.size(); ++k) {
    char row[256];
    std::snprintf(row, sizeof row, "%-29s %-23s %-23s %-23s %s\n", names[k].c_str(),
                  exact(o.initial.case_costs[k]).c_str(), exact(o.best.case_costs[k]).c_str(),
                  exact(o.initial.runs[k].metrics.max_abs_u).c_str(),
                  exact(o.best.runs[k].metrics.max_abs_u).c_str());
    out << row;
  }
  return out.str();
}

ReportTable example_table(const tuning::TuningTarget& target,
                          const std::vector<tuning::TunableParameter>& parameters,
                          const tuning::TargetOutcome& o, const std::string& start) {
  ReportTable table;
  table.header = {"quantity", start, "tuned"};
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    table.rows.push_back(
        {"parameter " + parameters[i].name, exact(o.initial_values[i]), exact(o.best_values[i])});
  }
  const std::vector<std::string> names = target.case_names();
  for (std::size_t k = 0; k < names.size(); ++k) {
    table.rows.push_back(
        {"cost, case " + names[k], exact(o.initial.case_costs[k]), exact(o.best.case_costs[k])});
    table.rows.push_back({"max |u|, case " + names[k], exact(o.initial.runs[k].metrics.max_abs_u),
                          exact(o.best.runs[k].metrics.max_abs_u)});
  }
  table.rows.push_back({"aggregate cost", exact(o.initial.cost), exact(o.best.cost)});
  table.rows.push_back({"evaluations", "", std::to_string(o.evaluations)});
  return table;
}

}  // namespace

bool is_example_tune_config(const std::string& text) {
  // A top-level `format:` line naming afc-tune-example (quoted or not).
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("format:", 0) != 0)
      continue;
    return line.find("afc-tune-example") != std::string::npos;
  }
  return false;
}

namespace {

ExampleTuneConfig read_example_tune_config(const nlohmann::json& tree, const std::string& path) {
  ExampleTuneConfig config;
  config.path = path;
  const JsonField root(tree, path);
  if (!tree.is_object())
    root.fail("expected a mapping at the top level");
  root.require_only({"format", "version", "example", "tuning"});
  if (root.at("format").string() != "afc-tune-example")
    root.at("format").fail("expected \"afc-tune-example\"");
  if (root.at("version").integer() != 1)
    root.at("version").fail("only version 1 is supported");
  config.example = root.at("example").string();
  try {
    examples::find_tuning_example(config.example);
  } catch (const std::invalid_argument& e) {
    root.at("example").fail(e.what());
  }

  const JsonField t = root.at("tuning");
  t.require_only({"optimiser", "aggregate", "cvar_alpha", "threads", "nominal_only", "cost"});
  tuning::TargetTuning& s = config.settings;
  const JsonField stages = t.at("optimiser");
  if (!stages.json().is_array() || stages.size() == 0)
    stages.fail("expected a non-empty list of stages ({algorithm, max_evaluations})");
  s.stages.clear();
  for (std::size_t i = 0; i < stages.size(); ++i)
    s.stages.push_back(read_stage(stages.element(i)));
  if (auto a = t.find("aggregate")) {
    const std::size_t k = a->choice({"mean", "worst", "cvar"});
    s.aggregation = k == 0   ? tuning::Aggregation::kMean
                    : k == 1 ? tuning::Aggregation::kWorst
                             : tuning::Aggregation::kCvar;
  }
  if (auto alpha = t.find("cvar_alpha")) {
    s.cvar_alpha = alpha->positive();
    if (s.cvar_alpha > 1.0)
      alpha->fail("must lie in (0, 1]");
  }
  if (auto threads = t.find("threads")) {
    const long n = threads->integer();
    if (n < 1 || n > 256)
      threads->fail("must lie in [1, 256]");
    s.threads = static_cast<int>(n);
  }
  if (auto nominal = t.find("nominal_only"))
    s.nominal_only = nominal->boolean();

  // The cost block is afc-tune's (read_cost), except that max_abs_u may say "paper".
  const JsonField cost = t.at("cost");
  nlohmann::json weights = cost.json();
  if (weights.is_object() && weights.contains("max_abs_u") && weights["max_abs_u"].is_string()) {
    if (weights["max_abs_u"].get<std::string>() != "paper")
      cost.at("max_abs_u").fail("expected a number > 0 or \"paper\"");
    config.max_abs_u_from_paper = true;
    weights.erase("max_abs_u");
  }
  s.weights = read_cost(JsonField(weights, path, cost.path()));
  return config;
}

}  // namespace

ExampleTuneConfig parse_example_tune_config(const std::string& text, const std::string& path) {
  const YamlDocument document = parse_yaml_document(text, path);
  ExampleTuneConfig config =
      document.read_located([&] { return read_example_tune_config(document.tree, path); });
  config.sha256 = io::sha256_hex(text);
  config.locations = document.locations;
  return config;
}

ExampleTuneRun tune_target_to_directory(const tuning::TuningTarget& target,
                                        tuning::TargetTuning settings, const TargetTuneJob& job,
                                        const std::string& out_dir, std::ostream& log,
                                        const ExampleTuneOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec)
    throw io::InputError(out_dir, "--out", "cannot create the directory: " + ec.message());
  std::unique_ptr<tuning::ProgressLine> line;
  if (options.progress)
    line = std::make_unique<tuning::ProgressLine>(*options.progress, 0.2, "afc tune " + job.title);
  for (std::size_t k = 0; k < settings.stages.size(); ++k) {
    tuning::SearchOptions& stage = settings.stages[k];
    stage.checkpoint.path = (fs::path(out_dir) / stage_log_name(k)).string();
    // A run stopped in an earlier stage has no log for the later ones yet: those start fresh.
    stage.checkpoint.resume = options.resume && (k == 0 || fs::exists(stage.checkpoint.path));
    stage.checkpoint.source_sha256 = job.config_sha256;
    stage.stop_requested = options.stop_requested;
    stage.feasible_below = 0.5 * settings.weights.divergence_penalty;
    if (line)
      stage.on_progress = [&line](const tuning::SearchProgress& p) { line->update(p); };
  }

  ExampleTuneRun run;
  try {
    run.outcome = tuning::tune_target(target, settings);
  } catch (const std::invalid_argument& e) {
    // tune_target names the field ("tuning.optimiser: reason"); the config is the file at fault.
    const std::string what = e.what();
    const auto colon = what.find(": ");
    const bool named = colon != std::string::npos && what.find(' ') >= colon;
    throw job.locations->locate(io::InputError(job.config_path,
                                               named ? what.substr(0, colon) : "tuning",
                                               named ? what.substr(colon + 2) : what));
  }
  const tuning::TargetOutcome& o = run.outcome;
  for (const tuning::SearchResult& r : o.stages)
    run.interrupted = run.interrupted || r.interrupted;

  io::FrozenFile frozen = target.freeze(o.best_values);
  const std::vector<tuning::TunableParameter> parameters = target.parameters();
  nlohmann::json values = nlohmann::json::object(), start = nlohmann::json::object();
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    values[parameters[i].name] = o.best_values[i];
    start[parameters[i].name] = o.initial_values[i];
  }
  nlohmann::json stages = nlohmann::json::array();
  for (std::size_t k = 0; k < o.stages.size(); ++k) {
    nlohmann::json stage = {{"algorithm", settings.stages[k].algorithm},
                            {"evaluations", o.stages[k].evaluations},
                            {"stop_reason", o.stages[k].stop_reason}};
    // NLopt's stochastic algorithms use the seed; ipopt_fd and ceres_lm are deterministic.
    if (tuning::is_derivative_free_algorithm(settings.stages[k].algorithm))
      stage["seed"] = settings.stages[k].seed;
    stages.push_back(stage);
  }
  frozen.provenance = job.provenance;
  frozen.provenance.update(nlohmann::json{{"tool", "afc tune"},
                                          {"config_sha256", job.config_sha256},
                                          {"stages", stages},
                                          {"interrupted", run.interrupted},
                                          {"cost_weights", cost_to_json(settings.weights)},
                                          {job.start_label + "_values", start},
                                          {"tuned_values", values},
                                          {"cases", target.case_names()},
                                          {job.start_label + "_case_costs", o.initial.case_costs},
                                          {"tuned_case_costs", o.best.case_costs},
                                          {job.start_label + "_cost", o.initial.cost},
                                          {"tuned_cost", o.best.cost},
                                          {"seconds", o.seconds}});
  frozen.scenario = job.scenario;

  std::ostringstream summary;
  summary << "afc tune: " << job.title << " (" << job.config_path << ")\n" << job.subtitle << "\n";
  for (std::size_t k = 0; k < o.stages.size(); ++k) {
    summary << "stage " << k + 1 << ": " << settings.stages[k].algorithm << ", "
            << o.stages[k].evaluations << " evaluations, " << o.stages[k].stop_reason << "\n";
  }
  summary << "wall time: " << exact(o.seconds)
          << " s; max |u| bound (case 0; every case has its own): "
          << exact(settings.weights.max_abs_u) << "\n\n";
  {
    char head[160];
    std::snprintf(head, sizeof head, "%-25s %-23s %s\n", "parameter", job.start_label.c_str(),
                  "tuned");
    summary << head;
  }
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    char row[160];
    std::snprintf(row, sizeof row, "%-25s %-23s %s\n", parameters[i].name.c_str(),
                  exact(o.initial_values[i]).c_str(), exact(o.best_values[i]).c_str());
    summary << row;
  }
  summary << "\n"
          << case_table(target, o, job.start_label) << "\naggregate cost: " << job.start_label
          << " " << exact(o.initial.cost) << ", tuned " << exact(o.best.cost) << "\n";

  std::ostringstream convergence;
  convergence << "stage,evaluation,cost,best_cost";
  for (const auto& p : parameters)
    convergence << "," << p.name;
  convergence << "\n";
  for (std::size_t k = 0; k < o.stages.size(); ++k) {
    for (const tuning::SearchRecord& r : o.stages[k].history) {
      convergence << k + 1 << "," << r.evaluation << "," << exact(r.cost) << ","
                  << exact(r.best_cost);
      for (double v : r.values)
        convergence << "," << exact(v);
      convergence << "\n";
    }
  }
  const tuning::TargetEvaluation paper_trace =
      tuning::evaluate_target(target, settings, o.initial_values, true, /*record_trace=*/true);

  const fs::path dir(out_dir);
  run.params_path = (dir / "params.afc.json").string();
  io::save_frozen_file(run.params_path, frozen);
  io::write_file_atomically((dir / "trace.csv").string(), o.best.runs[0].trace.to_csv());
  io::write_file_atomically((dir / ("trace_" + job.start_label + ".csv")).string(),
                            paper_trace.runs[0].trace.to_csv());
  io::write_file_atomically((dir / "convergence.csv").string(), convergence.str());
  io::write_file_atomically((dir / "summary.txt").string(), summary.str());
  log << summary.str();
  if (options.plots || options.report) {
    // The tuned run (case 0) against the paper's values on the same case.
    RunFigures figures;
    figures.title = job.title;
    figures.trace_csv = (dir / "trace.csv").string();
    figures.columns = o.best.runs[0].trace.columns;
    figures.run_label = "tuned";
    figures.comparison_csv = (dir / ("trace_" + job.start_label + ".csv")).string();
    figures.comparison_columns = paper_trace.runs[0].trace.columns;
    figures.comparison_label = job.start_label;
    figures.convergence_csv = (dir / "convergence.csv").string();
    add_frozen_bounds(frozen, figures);
    const double case0_bound =
        settings.case_max_abs_u.empty() ? settings.weights.max_abs_u : settings.case_max_abs_u[0];
    figures.control_bounds.push_back(
        {case0_bound, job.start_bound_is_paper ? "max|u| (paper's)" : "max|u| constraint"});
    if (options.report) {
      write_run_report(out_dir, "afc tune: " + job.title, figures,
                       example_table(target, parameters, o, job.start_label), summary.str(), log);
    } else {
      for (const Figure& figure : draw_run_figures(figures, out_dir, {FigureFormat::kPng}))
        log << "wrote " << figure.paths.front() << "\n";
    }
  }
  return run;
}

ExampleTuneRun tune_example_to_directory(const std::string& config_path, const std::string& out_dir,
                                         std::ostream& log, const ExampleTuneOptions& options) {
  const std::string text = io::read_file(config_path);
  const ExampleTuneConfig config = parse_example_tune_config(text, config_path);
  namespace fs = std::filesystem;
  if (fs::exists(out_dir) && !fs::is_directory(out_dir))
    throw io::InputError(out_dir, "--out", "exists and is not a directory");

  const examples::TuningExample& example = examples::find_tuning_example(config.example);
  const std::unique_ptr<tuning::TuningTarget> target = example.make_target();
  tuning::TargetTuning settings = config.settings;
  if (config.max_abs_u_from_paper) {
    // The paper's controller on every case, with no constraint: its max |u| in each case is that
    // case's bound ("no more input than the paper", case by case).
    tuning::TargetTuning free = settings;
    free.weights.max_abs_u = std::numeric_limits<double>::infinity();
    const tuning::TargetEvaluation paper =
        tuning::evaluate_target(*target, free, target->initial_values(), false);
    if (!paper.valid)
      throw config.locations.locate(
          io::InputError(config_path, "example", "the paper's values fail: " + paper.failure));
    settings.case_max_abs_u.clear();
    for (const tuning::CaseRun& r : paper.runs)
      settings.case_max_abs_u.push_back(r.metrics.max_abs_u);
    settings.weights.max_abs_u = settings.case_max_abs_u.front();
  }

  TargetTuneJob job;
  job.title = config.example;
  job.config_path = config_path;
  job.config_sha256 = config.sha256;
  job.locations = &config.locations;
  job.subtitle = example.paper;
  job.provenance = {{"example", config.example}, {"paper", example.paper}};
  job.scenario = {{"example", config.example}, {"case", target->case_names().front()}};
  job.start_bound_is_paper = config.max_abs_u_from_paper;
  return tune_target_to_directory(*target, settings, job, out_dir, log, options);
}

}  // namespace afc::cli
