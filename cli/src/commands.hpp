// The `afc` subcommands as functions (main.cpp only parses the command line).
#pragma once

#include <atomic>
#include <ostream>
#include <string>

#include "afc/design/sim/scenario.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/tuning/gp_robust_fnn_tuning.hpp"

namespace afc::cli {

/// Exit codes of every command.
enum ExitCode { kExitOk = 0, kExitFailure = 1, kExitBadInput = 2 };

struct TuneRun {
  tuning::TuningOutcome outcome;
  io::FrozenFile frozen;
  std::string params_path;
};

/// The checkpoint log of `afc tune` in its output directory (docs/reliability.md).
inline constexpr const char* kCheckpointFileName = "checkpoint.jsonl";

struct TuneOptions {
  bool plots = false;  ///< also draw the figures (PNG) into DIR
  /// Also draw the figures as SVG and PNG and write DIR/report.html (cli/src/report.hpp).
  bool report = false;
  /// Continue the search logged in DIR/checkpoint.jsonl (refused, with io::InputError naming the
  /// log, when it was written for another config or the search diverges from it).
  bool resume = false;
  /// When it becomes true the search stops after the evaluation in progress, and the best so far
  /// is written as usual (TuneRun::outcome.search.interrupted tells).
  const std::atomic<bool>* stop_requested = nullptr;
  /// Where to draw a progress line ('\r'-redrawn; the caller checks that it is a terminal).
  std::ostream* progress = nullptr;
};

/// afc tune CONFIG --out DIR: validates CONFIG completely, tunes, then writes DIR/params.afc.json,
/// DIR/trace.csv (best run), DIR/convergence.csv and DIR/summary.txt, each atomically. Nothing is
/// written when the config is bad or the tuning fails validation; once the search starts,
/// DIR/checkpoint.jsonl logs every evaluation. Throws io::InputError for bad input.
TuneRun tune_to_directory(const std::string& config_path, const std::string& out_dir,
                          std::ostream& log, const TuneOptions& options);
TuneRun tune_to_directory(const std::string& config_path, const std::string& out_dir,
                          std::ostream& log, bool plots = false);

struct Replay {
  io::FrozenFile frozen;
  design::SimulationResult result;
  double cost = 0.0;
};

/// afc simulate PARAMS: loads and verifies the frozen file and replays its controller on the
/// scenario it carries, with the runtime code that would be embedded.
Replay replay_frozen_file(const std::string& params_path, bool record_trace);
/// The parts of a frozen file that define its controller: scheme, sample time, dimensions,
/// controller and certificate (everything but provenance and scenario), as JSON for comparison.
nlohmann::json controller_part(const io::FrozenFile& file);

/// afc simulate PARAMS --report DIR: writes DIR/trace.csv (the replay), its figures (SVG and
/// PNG) and DIR/report.html with the replay's metrics. Returns the page's path.
std::string write_replay_report(const std::string& params_path, const Replay& replay,
                                const std::string& out_dir, std::ostream& log);

/// The metrics block printed by both tune and simulate (17 significant digits, so that two runs
/// can be compared exactly as text).
std::string format_metrics(const design::Metrics& metrics, double cost);

}  // namespace afc::cli
