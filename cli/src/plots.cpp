#include "plots.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace afc::cli {
namespace {

bool has_column(const std::vector<std::string>& columns, const std::string& name) {
  for (const auto& c : columns) {
    if (c == name)
      return true;
  }
  return false;
}

// A gnuplot single-quoted string: the only escape inside is '' for a quote.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text)
    out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// A POSIX shell single-quoted word.
std::string shell_quoted(const std::string& text) {
  std::string out = "'";
  for (char c : text)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Where a line is drawn: every digit.
std::string position(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// Six significant digits: what a legend needs (the exact values are in the summary table).
std::string number(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

// The tracked outputs (suffix "" for one output, "1", "2", .. for several) and the inputs
// ("u" or "u1", "u2", ..) of a simulator trace.
std::vector<std::string> output_suffixes(const std::vector<std::string>& columns) {
  if (has_column(columns, "r") && has_column(columns, "e"))
    return {""};
  std::vector<std::string> suffixes;
  for (int i = 1; has_column(columns, "r" + std::to_string(i)); ++i)
    suffixes.push_back(std::to_string(i));
  return suffixes;
}

std::vector<std::string> input_columns(const std::vector<std::string>& columns) {
  if (has_column(columns, "u"))
    return {"u"};
  std::vector<std::string> inputs;
  for (int j = 1; has_column(columns, "u" + std::to_string(j)); ++j)
    inputs.push_back("u" + std::to_string(j));
  return inputs;
}

// "y_1" from suffix "1", "y" from "".
std::string indexed(const std::string& symbol, const std::string& suffix) {
  return suffix.empty() ? symbol : symbol + "_" + suffix;
}

struct FigureSpec {
  std::string name, caption, settings, plot;
};

// Builds the plot commands; `curve` joins the tuned curve and, where the comparison run has the
// column, its dashed twin.
class FigureBuilder {
 public:
  explicit FigureBuilder(const RunFigures& run) : run_(run) {}

  bool compared(const std::string& column) const {
    return !run_.comparison_csv.empty() && has_column(run_.comparison_columns, column);
  }

  // `using_x_y` is the gnuplot using spec; `needed` the columns it reads.
  std::string curve(const std::string& using_spec, const std::vector<std::string>& needed,
                    const std::string& label, int colour) const {
    std::ostringstream out;
    const std::string run_label = run_.run_label.empty() ? "" : " (" + run_.run_label + ")";
    out << quoted(run_.trace_csv) << " using " << using_spec << " with lines lw 1.5 lc " << colour
        << " title " << quoted(label + run_label);
    bool all = !run_.comparison_csv.empty();
    for (const auto& c : needed)
      all = all && compared(c);
    if (all) {
      out << ", " << quoted(run_.comparison_csv) << " using " << using_spec
          << " with lines lw 1.2 dt 2 lc " << colour << " title "
          << quoted(label + " (" + run_.comparison_label + ")");
    }
    return out.str();
  }

 private:
  const RunFigures& run_;
};

std::string bound_lines(double value, const std::string& label, const std::string& colour) {
  return ", " + position(value) + " with lines lw 1.2 dt 4 lc rgb " + quoted(colour) + " title " +
         quoted(label + " = ±" + number(value)) + ", " + position(-value) +
         " with lines lw 1.2 dt 4 lc rgb " + quoted(colour) + " notitle";
}

std::vector<FigureSpec> figure_specs(const RunFigures& run) {
  const FigureBuilder build(run);
  const std::vector<std::string>& columns = run.columns;
  std::vector<FigureSpec> specs;
  const std::vector<std::string> outputs = output_suffixes(columns);
  if (!outputs.empty()) {
    std::ostringstream tracking, error;
    int colour = 1;
    for (const auto& s : outputs) {
      const std::string r = "r" + s, e = "e" + s;
      // y = r - e exactly (the simulator's e = r - y), whatever state the output is.
      const std::string y_spec = "'t':(column('" + r + "') - column('" + e + "'))";
      tracking << (tracking.tellp() > 0 ? ", " : "")
               << build.curve(y_spec, {r, e}, indexed("y", s), colour) << ", "
               << quoted(run.trace_csv) << " using 't':'" << r
               << "' with lines lw 1.2 dt 3 lc rgb 'black' title " << quoted(indexed("r", s));
      error << (error.tellp() > 0 ? ", " : "")
            << build.curve("'t':'" + e + "'", {e},
                           indexed("e", s) + " = " + indexed("r", s) + " - " + indexed("y", s),
                           colour);
      ++colour;
    }
    specs.push_back({"tracking", "Tracking: each output y against its reference r.",
                     "set ylabel 'y, r'", "plot " + tracking.str()});
    specs.push_back(
        {"error", "Tracking error e = r - y.", "set ylabel 'e'", "plot " + error.str()});
  }
  const std::vector<std::string> inputs = input_columns(columns);
  if (!inputs.empty()) {
    std::ostringstream control;
    int colour = 1;
    for (const auto& u : inputs) {
      const std::string suffix = u.size() > 1 ? u.substr(1) : "";
      control << (control.tellp() > 0 ? ", " : "")
              << build.curve("'t':'" + u + "'", {u}, indexed("u", suffix), colour++);
    }
    std::string caption = "Control input u";
    const char* colours[] = {"#d62728", "#9467bd", "#8c564b"};
    std::size_t drawn = 0;
    for (const ControlBound& b : run.control_bounds) {
      if (!(b.value > 0.0) || !std::isfinite(b.value))
        continue;
      control << bound_lines(b.value, b.label, colours[drawn % 3]);
      caption += std::string(drawn == 0 ? " with " : ", ") + b.label + " = ±" + number(b.value);
      ++drawn;
    }
    specs.push_back({"control", caption + ".", "set ylabel 'u'", "plot " + control.str()});
  }
  if (has_column(columns, "theta0_norm")) {
    std::ostringstream plot;
    plot << "plot ";
    int blocks = 0;
    for (int k = 0; has_column(columns, "theta" + std::to_string(k) + "_norm"); ++k) {
      plot << (k ? ", " : "") << quoted(run.trace_csv) << " using 't':'theta" << k
           << "_norm' with lines lw 1.5 lc " << k + 1 << " title "
           << quoted("‖θ_" + std::to_string(k) + "‖");
      ++blocks;
    }
    std::string caption = "Norms of the adaptive parameter blocks";
    if (!run.parameter_bounds.empty()) {
      caption += " with the projection bounds ζ m_θ (dotted)";
      for (std::size_t k = 0; k < run.parameter_bounds.size() && static_cast<int>(k) < blocks;
           ++k) {
        plot << ", " << position(run.parameter_bounds[k]) << " with lines lw 2 dt 3 lc " << k + 1
             << " title "
             << quoted("ζ m_{θ" + std::to_string(k) + "} = " + number(run.parameter_bounds[k]));
      }
    }
    specs.push_back({"parameters", caption + ".", "set ylabel '‖θ_k‖'", plot.str()});
  }
  if (!run.convergence_csv.empty()) {
    const std::vector<std::string> c = csv_columns(run.convergence_csv);
    const bool staged = has_column(c, "stage");
    const std::string data = quoted(run.convergence_csv);
    specs.push_back(
        {"convergence",
         std::string("Tuning convergence: the cost of each evaluation and the best so far, "
                     "against the evaluation number") +
             (staged ? " (the stages one after another)" : "") + "; logarithmic cost axis.",
         "set logscale y\nset xlabel 'evaluation'\nset ylabel 'cost'",
         "plot " + data +
             " using ($0 + 1):'cost' with points pt 7 ps 0.5 lc 1 title 'cost of the "
             "evaluation', " +
             data + " using ($0 + 1):'best_cost' with steps lw 2 lc 2 title 'best so far'"});
  }
  return specs;
}

}  // namespace

std::vector<std::string> csv_columns(const std::string& csv_path) {
  std::ifstream in(csv_path);
  std::string header;
  std::getline(in, header);
  std::vector<std::string> columns;
  std::istringstream fields(header);
  std::string field;
  while (std::getline(fields, field, ','))
    columns.push_back(field);
  return columns;
}

std::vector<Figure> draw_run_figures(const RunFigures& run, const std::string& directory,
                                     const std::vector<FigureFormat>& formats) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    throw std::runtime_error(
        "plots: gnuplot is not installed (Debian package gnuplot-nox; scripts/setup.sh installs "
        "it)");
  }
  namespace fs = std::filesystem;
  const std::vector<FigureSpec> specs = figure_specs(run);
  std::vector<Figure> figures;
  for (const auto& s : specs)
    figures.push_back({s.name, s.caption, {}});
  const std::string temporary_suffix = ".tmp-" + std::to_string(::getpid());
  std::ostringstream script;
  script << "set encoding utf8\nset datafile separator ','\nset key autotitle columnhead\n"
         << "set key outside right top\nset grid\n"
         // Fixed margins: every figure's plot area has the same width, whatever its key; the
         // offsets keep bound lines at the edge of the data off the frame.
         << "set lmargin at screen 0.08\nset rmargin at screen 0.78\n"
         << "set offsets graph 0, graph 0, graph 0.05, graph 0.05\n";
  for (FigureFormat format : formats) {
    const bool svg = format == FigureFormat::kSvg;
    script << (svg ? "set terminal svg size 1000,420 font 'sans,11' background rgb 'white'\n"
                   : "set terminal pngcairo size 1000,420 font ',10'\n");
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const std::string path =
          (fs::path(directory) / (specs[i].name + (svg ? ".svg" : ".png"))).string();
      figures[i].paths.push_back(path);
      // gnuplot writes beside the figure; the rename below makes each figure appear whole.
      script << "unset logscale\nset xlabel 't [s]'\nset output " << quoted(path + temporary_suffix)
             << "\n"
             << "set title " << quoted(run.title + ": " + specs[i].name) << " noenhanced\n"
             << specs[i].settings << "\n"
             << specs[i].plot << "\n";
    }
    script << "unset output\n";
  }
  const std::string script_path =
      (fs::path(directory) / (".afc-plots-" + std::to_string(::getpid()) + ".gp")).string();
  std::ofstream(script_path) << script.str();
  const std::string log_path = script_path + ".log";
  const int status = std::system(
      ("gnuplot " + shell_quoted(script_path) + " > " + shell_quoted(log_path) + " 2>&1").c_str());
  std::ifstream log_in(log_path);
  std::ostringstream log;
  log << log_in.rdbuf();
  fs::remove(script_path);
  fs::remove(log_path);
  for (const Figure& f : figures) {
    for (const std::string& path : f.paths) {
      std::error_code ec;
      if (status != 0) {
        fs::remove(path + temporary_suffix, ec);
        continue;
      }
      fs::rename(path + temporary_suffix, path, ec);
      if (ec)
        throw std::runtime_error("plots: cannot write " + path + ": " + ec.message());
    }
  }
  if (status != 0) {
    throw std::runtime_error("plots: gnuplot failed (exit status " + std::to_string(status) +
                             "): " + log.str());
  }
  return figures;
}

std::vector<std::string> write_plots(const std::string& trace_csv, const std::string& directory,
                                     const std::vector<std::string>& columns,
                                     const std::vector<double>& parameter_bounds,
                                     const std::string& title) {
  RunFigures run;
  run.title = title;
  run.trace_csv = trace_csv;
  run.columns = columns;
  run.parameter_bounds = parameter_bounds;
  std::vector<std::string> paths;
  for (const Figure& f : draw_run_figures(run, directory, {FigureFormat::kPng}))
    paths.insert(paths.end(), f.paths.begin(), f.paths.end());
  return paths;
}

}  // namespace afc::cli
