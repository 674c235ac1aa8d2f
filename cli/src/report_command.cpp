#include "report_command.hpp"

#include <filesystem>
#include <sstream>
#include <vector>

#include "afc/io/atomic_file.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/io/input_error.hpp"
#include "report_figures.hpp"

namespace afc::cli {
namespace {

namespace fs = std::filesystem;

// The columns of a trace CSV written by design::Trace::to_csv (the figures need the names).
std::vector<std::string> trace_columns(const std::string& path) {
  std::vector<std::string> columns = csv_columns(path);
  if (columns.empty() || columns.front() != "t")
    throw io::InputError(path, "", "not a trace CSV of afc (its first column is not 't')");
  return columns;
}

std::string text_of(const nlohmann::json& value) {
  if (value.is_string())
    return value.get<std::string>();
  if (value.is_number()) {
    std::ostringstream out;
    out.precision(6);
    out << value.get<double>();
    return out.str();
  }
  return value.dump();
}

}  // namespace

std::string report_tune_directory(const std::string& dir, const std::string& out_dir,
                                  std::ostream& log) {
  if (!fs::is_directory(dir))
    throw io::InputError(dir, "", "not a directory (give the --out directory of afc tune)");
  const fs::path root(dir);
  const std::string params_path = (root / "params.afc.json").string();
  if (!fs::exists(params_path))
    throw io::InputError(params_path, "", "missing (DIR must be an afc tune output directory)");
  const io::FrozenFile frozen = io::load_frozen_file(params_path);
  const std::string trace_path = (root / "trace.csv").string();
  if (!fs::exists(trace_path))
    throw io::InputError(trace_path, "", "missing (DIR must be an afc tune output directory)");
  const std::string target = out_dir.empty() ? dir : out_dir;
  if (fs::exists(target) && !fs::is_directory(target))
    throw io::InputError(target, "--out", "exists and is not a directory");
  fs::create_directories(target);

  RunFigures figures;
  figures.title = root.filename().string();
  figures.trace_csv = trace_path;
  figures.columns = trace_columns(trace_path);
  // The start's run beside the tuned one: a seed example's paper values, or a scheme config's
  // configured controller (tune_target_to_directory writes trace_<label>.csv).
  for (const char* label : {"paper", "start"}) {
    const fs::path start = root / ("trace_" + std::string(label) + ".csv");
    if (!fs::exists(start))
      continue;
    figures.comparison_csv = start.string();
    figures.comparison_columns = trace_columns(start.string());
    figures.comparison_label = label;
    figures.run_label = "tuned";
    break;
  }
  const fs::path convergence = root / "convergence.csv";
  if (fs::exists(convergence))
    figures.convergence_csv = convergence.string();
  add_frozen_bounds(frozen, figures);
  // The max |u| constraint the run was priced with: in the scenario (afc-tune files) or in the
  // provenance (seed example files).
  const nlohmann::json* cost = nullptr;
  if (frozen.scenario.is_object() && frozen.scenario.contains("cost"))
    cost = &frozen.scenario.at("cost");
  else if (frozen.provenance.is_object() && frozen.provenance.contains("cost_weights"))
    cost = &frozen.provenance.at("cost_weights");
  if (cost != nullptr && cost->contains("max_abs_u") && cost->at("max_abs_u").is_number() &&
      cost->at("max_abs_u").get<double>() > 0.0) {
    figures.control_bounds.push_back({cost->at("max_abs_u").get<double>(), "max|u| constraint"});
  }

  ReportTable table;
  table.header = {"quantity", "value"};
  table.rows.push_back({"frozen file", params_path});
  table.rows.push_back({"scheme", frozen.scheme});
  for (const char* key :
       {"tool", "example", "paper", "config", "paper_cost", "start_cost", "tuned_cost",
        "initial_cost", "best_cost", "evaluations", "seconds", "interrupted"}) {
    if (frozen.provenance.is_object() && frozen.provenance.contains(key))
      table.rows.push_back({key, text_of(frozen.provenance.at(key))});
  }
  std::string details;
  const fs::path summary = root / "summary.txt";
  if (fs::exists(summary))
    details = io::read_file(summary.string());
  return write_run_report(target, "afc report: " + dir, figures, table, details, log);
}

}  // namespace afc::cli
