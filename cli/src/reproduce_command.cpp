#include "reproduce_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "afc/examples/reproduction.hpp"
#include "afc/io/atomic_file.hpp"
#include "afc/io/input_error.hpp"
#include "afc/io/json_field.hpp"
#include "commands.hpp"
#include "report_figures.hpp"
#include "yaml_json.hpp"

namespace afc::cli {
namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s)
    out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// One gnuplot script for every figure; curves read the run CSVs by column name.
// Returns the paths written, in the order of result.figures.
std::vector<std::string> draw_figures(const examples::ReproductionResult& result,
                                      const std::string& dir, const std::string& title,
                                      std::ostream& log) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0)
    throw std::runtime_error("plots: gnuplot is not installed (Debian package gnuplot-nox)");
  std::ostringstream script;
  script << "set datafile separator ','\nset terminal pngcairo size 1000,460 font ',10'\n"
         << "set key autotitle columnhead\nset grid\nset xlabel 't [s]'\n";
  std::vector<std::string> written;
  for (const examples::Figure& f : result.figures) {
    const std::string path = (fs::path(dir) / f.file).string();
    script << "set output " << quoted(path) << "\nset title " << quoted(title + ": " + f.title)
           << " noenhanced\nset ylabel " << quoted(f.y_label) << " noenhanced\nplot ";
    for (std::size_t i = 0; i < f.curves.size(); ++i) {
      const examples::Curve& c = f.curves[i];
      script << (i ? ", " : "");
      if (c.run < 0) {
        script << c.level << " with lines dt 3 lw 1.5 title " << quoted(c.title) << " noenhanced";
      } else {
        const std::string csv =
            (fs::path(dir) / ("run" + std::to_string(c.run + 1) + ".csv")).string();
        script << quoted(csv) << " using 't':" << quoted(c.column) << " with lines lw 1.3 title "
               << quoted(c.title) << " noenhanced";
      }
    }
    script << "\n";
    written.push_back(path);
  }
  const std::string script_path =
      (fs::path(dir) / (".afc-figures-" + std::to_string(::getpid()) + ".gp")).string();
  std::ofstream(script_path) << script.str();
  const int status = std::system(("gnuplot " + quoted(script_path) + " 2>&1").c_str());
  fs::remove(script_path);
  if (status != 0)
    throw std::runtime_error("plots: gnuplot failed (exit status " + std::to_string(status) + ")");
  for (const auto& p : written)
    log << "wrote " << p << "\n";
  return written;
}

std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

// "pass", "FAIL" or "not checked".
std::string verdict(const examples::Finding& f) {
  if (!f.check.checked())
    return "not checked";
  return f.check.passes(f.value) ? "pass" : "FAIL";
}

std::string checks_line(const examples::ReproductionResult& result) {
  std::size_t checked = 0, passed = 0;
  for (const auto& f : result.findings) {
    checked += f.check.checked() ? 1 : 0;
    passed += f.check.checked() && f.check.passes(f.value) ? 1 : 0;
  }
  return "checks against the paper: " + std::to_string(passed) + " of " + std::to_string(checked) +
         " passed (" + std::to_string(result.findings.size() - checked) + " findings not checked)";
}

// DIR/report.html: the paper-number checks as the table; for every run of a registered scheme
// its tracking, error, control (with its input bound) and parameter-norm (with the projection
// bounds) figures, drawn into DIR/run<k>/; then the reproduction's own figures (the paper's
// figure layout, `paper_figures` as drawn by draw_figures, PNG); summary.txt as the details.
void write_reproduction_report(const examples::Reproduction& r,
                               const examples::ReproductionResult& result,
                               const std::vector<std::string>& paper_figures,
                               const std::string& dir, const std::string& summary,
                               std::ostream& log) {
  ReportTable table;
  table.header = {"finding", "afc", "paper", "check", "verdict", "note"};
  for (const auto& f : result.findings)
    table.rows.push_back(
        {f.name, number(f.value), f.paper, f.check.condition(), verdict(f), f.note});
  std::vector<Figure> figures;
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    const examples::Run& run = result.runs[i];
    const auto& columns = run.trace.columns;
    const auto has = [&columns](const char* c) {
      return std::find(columns.begin(), columns.end(), c) != columns.end();
    };
    if (!has("e") && !has("e1") && !has("u") && !has("u1"))
      continue;  // not a closed-loop trace (e.g. seed 000's drift): its figures are the paper's
    const std::string stem = "run" + std::to_string(i + 1);
    const std::string run_dir = (fs::path(dir) / stem).string();
    fs::create_directories(run_dir);
    RunFigures spec;
    spec.title = r.name + ", " + run.label;
    spec.trace_csv = (fs::path(dir) / (stem + ".csv")).string();
    spec.columns = columns;
    if (run.scheme)
      add_scheme_bounds(*run.scheme, spec);
    for (Figure f : draw_run_figures(spec, run_dir, {FigureFormat::kSvg, FigureFormat::kPng})) {
      f.name = stem + "_" + f.name;
      f.caption = "Run " + std::to_string(i + 1) + " (" + run.label + "): " + f.caption;
      figures.push_back(std::move(f));
    }
  }
  for (std::size_t k = 0; k < result.figures.size() && k < paper_figures.size(); ++k) {
    const examples::Figure& f = result.figures[k];
    figures.push_back({"paper_" + fs::path(f.file).stem().string(),
                       "As in the paper: " + f.title,
                       {paper_figures[k]}});
  }
  const std::string page = write_html_report(dir, "afc reproduce: " + r.name + " (" + r.paper + ")",
                                             table, figures, summary);
  log << "wrote " << page << " (" << figures.size() << " figures; " << checks_line(result) << ")\n";
}

std::string summary_text(const examples::Reproduction& r,
                         const examples::ReproductionResult& result) {
  std::ostringstream s;
  s << r.name << ": " << r.paper << "\n" << r.summary << "\n\ncases:\n";
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    const auto& m = result.runs[i].metrics;
    s << "  run" << i + 1 << ".csv  " << result.runs[i].label << (m.diverged ? "  (DIVERGED)" : "")
      << "\n";
  }
  s << "\nfindings (afc value | paper):\n";
  for (const auto& f : result.findings) {
    s << "  " << f.name << ": " << std::setprecision(6) << f.value << " | " << f.paper;
    if (f.check.checked())
      s << "  [" << verdict(f) << ": " << f.check.condition() << "]";
    if (!f.note.empty())
      s << "  (" << f.note << ")";
    s << "\n";
  }
  s << "\n" << checks_line(result) << "\n";
  return s.str();
}

}  // namespace

std::string list_reproductions() {
  std::ostringstream s;
  for (const auto& r : examples::reproductions())
    s << "  " << r.name << "\n      " << r.paper << ": " << r.summary << "\n";
  return s.str();
}

namespace {

int run_reproduction(const nlohmann::json& tree, const std::string& config_path,
                     const std::string& out_dir, bool plots, bool report, std::ostream& log) {
  const io::JsonField root(tree, config_path);
  root.require_only({"format", "version", "name", "reproduction", "options"});
  if (root.at("format").string() != "afc-reproduce")
    root.at("format").fail("must be 'afc-reproduce'");
  if (root.at("version").integer() != 1)
    root.at("version").fail("unsupported version (this afc reads version 1)");
  const std::string name = root.at("reproduction").string();
  const examples::Reproduction* reproduction = nullptr;
  try {
    reproduction = &examples::find_reproduction(name);
  } catch (const std::invalid_argument& e) {
    root.at("reproduction").fail(e.what());
  }
  const nlohmann::json empty = nlohmann::json::object();
  const io::JsonField options =
      root.has("options") ? root.at("options") : io::JsonField(empty, config_path, "options");
  if (!options.json().is_object())
    options.fail("must be a mapping");
  log << "running " << reproduction->name << " (" << reproduction->paper << ")\n";
  const examples::ReproductionResult result = reproduction->run(options);

  fs::create_directories(out_dir);
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    io::write_file_atomically(
        (fs::path(out_dir) / ("run" + std::to_string(i + 1) + ".csv")).string(),
        result.runs[i].trace.to_csv());
  }
  nlohmann::json findings = nlohmann::json::array();
  for (const auto& f : result.findings) {
    findings.push_back({{"name", f.name},
                        {"afc", f.value},
                        {"paper", f.paper},
                        {"note", f.note},
                        {"check", f.check.condition()},
                        {"passed", f.check.checked() ? nlohmann::json(f.check.passes(f.value))
                                                     : nlohmann::json(nullptr)}});
  }
  nlohmann::json runs = nlohmann::json::array();
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    const auto& m = result.runs[i].metrics;
    runs.push_back({{"file", "run" + std::to_string(i + 1) + ".csv"},
                    {"label", result.runs[i].label},
                    {"diverged", m.diverged},
                    {"ise", m.ise},
                    {"max_abs_u", m.max_abs_u},
                    {"max_error_after_transient", m.max_error_after_transient}});
  }
  const nlohmann::json doc = {{"reproduction", reproduction->name},
                              {"paper", reproduction->paper},
                              {"runs", runs},
                              {"findings", findings}};
  io::write_file_atomically((fs::path(out_dir) / "findings.json").string(), doc.dump(2) + "\n");
  const std::string summary = summary_text(*reproduction, result);
  io::write_file_atomically((fs::path(out_dir) / "summary.txt").string(), summary);
  std::vector<std::string> paper_figures;
  if (plots || report)
    paper_figures = draw_figures(result, out_dir, reproduction->name, log);
  if (report)
    write_reproduction_report(*reproduction, result, paper_figures, out_dir, summary, log);
  log << summary;
  // A diverged case is a finding of the reproduction (listed above), not a failure of the command.
  return kExitOk;
}

}  // namespace

int run_reproduce(const std::string& config_path, const std::string& out_dir, bool plots,
                  bool report, std::ostream& log) {
  const YamlDocument document = load_yaml_document(config_path);
  // Errors about the config (also those of the reproduction's run, about its options) carry the
  // line and column of the field.
  return document.read_located(
      [&] { return run_reproduction(document.tree, config_path, out_dir, plots, report, log); });
}

}  // namespace afc::cli
