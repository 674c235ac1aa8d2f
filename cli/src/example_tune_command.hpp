// `afc tune` on a registered seed example (format "afc-tune-example", docs/config.md): the
// example's target (examples/include/afc/examples/tuning_targets.hpp) starts from the paper's
// values and is tuned on the paper's scenario and the example's scenario set.
#pragma once

#include <atomic>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "afc/tuning/target.hpp"
#include "yaml_json.hpp"

namespace afc::cli {

struct ExampleTuneConfig {
  std::string path;
  std::string sha256;   ///< of the config text (provenance, checkpoint headers)
  std::string example;  ///< a registered tuning example
  tuning::TargetTuning settings;
  /// `cost.max_abs_u: paper`: each case's bound is the paper's controller's own max |u| there.
  bool max_abs_u_from_paper = false;
  YamlLocations locations;  ///< where each field is written (for later errors about it)
};

/// True when the YAML text declares `format: afc-tune-example` (cheap check for dispatch; any
/// other problem is left to the full parser).
bool is_example_tune_config(const std::string& text);

/// Reads and validates the config; errors are io::InputError(path, field, reason) with the line
/// and column of the field.
ExampleTuneConfig parse_example_tune_config(const std::string& text, const std::string& path);

struct ExampleTuneOptions {
  bool resume = false;  ///< continue the stages logged in DIR/checkpoint-stageK.jsonl
  bool plots = false;   ///< also draw the figures (PNG), the tuned run against the paper's
  bool report = false;  ///< also draw them as SVG and PNG and write DIR/report.html
  const std::atomic<bool>* stop_requested = nullptr;
  std::ostream* progress = nullptr;
};

struct ExampleTuneRun {
  tuning::TargetOutcome outcome;
  std::string params_path;
  bool interrupted = false;
};

/// What tune_target_to_directory writes besides the outcome: names, provenance, replay scenario.
struct TargetTuneJob {
  std::string title;     ///< e.g. the example's or the config's name
  std::string subtitle;  ///< second line of the summary (the paper, or the scheme)
  std::string config_path;
  std::string config_sha256;
  const YamlLocations* locations = nullptr;  ///< of the config (for errors tune_target reports)
  /// What the starting values are called in the summary, the report and the provenance keys
  /// (<label>_values, <label>_cost, <label>_case_costs) and DIR/trace_<label>.csv: "paper" for a
  /// seed example, "start" for a config.
  std::string start_label = "paper";
  nlohmann::json provenance = nlohmann::json::object();  ///< extra provenance fields
  nlohmann::json scenario = nlohmann::json::object();    ///< the frozen file's scenario
  bool start_bound_is_paper = false;                     ///< label of the max |u| line
};

/// Runs tune_target on `target` and writes DIR/params.afc.json (target.freeze of the best values,
/// the job's provenance and scenario), DIR/summary.txt, DIR/trace.csv (tuned, case 0),
/// DIR/trace_<label>.csv (the start, case 0), DIR/convergence.csv and the figures or report.
ExampleTuneRun tune_target_to_directory(const tuning::TuningTarget& target,
                                        tuning::TargetTuning settings, const TargetTuneJob& job,
                                        const std::string& out_dir, std::ostream& log,
                                        const ExampleTuneOptions& options);

/// Tunes and writes DIR/params.afc.json (with the paper-vs-tuned figures in its provenance),
/// DIR/summary.txt, DIR/trace.csv (tuned, case 0), DIR/trace_paper.csv and DIR/convergence.csv,
/// each atomically; nothing is written when the config is bad.
ExampleTuneRun tune_example_to_directory(const std::string& config_path, const std::string& out_dir,
                                         std::ostream& log, const ExampleTuneOptions& options);

}  // namespace afc::cli
