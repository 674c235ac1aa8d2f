// Figures of a run, drawn by gnuplot (Debian's gnuplot-nox) from a trace CSV.
#pragma once

#include <string>
#include <vector>

namespace afc::cli {

/// A horizontal line drawn at +value and -value on the control-input figure.
struct ControlBound {
  double value = 0.0;  ///< > 0 and finite (others are not drawn)
  std::string label;   ///< e.g. "u_M" or "max|u| constraint"
};

/// What the figures of one run show. The trace has the simulator's columns (design::Trace): t,
/// x1.., r and e (or r1, e1, r2, e2, .. for several outputs), u (or u1, u2, ..) and, for the
/// adaptive schemes, theta0_norm, theta1_norm, ..
struct RunFigures {
  std::string title;
  std::string trace_csv;
  std::vector<std::string> columns;  ///< the columns of trace_csv
  /// Optional second run drawn dashed next to the first (e.g. the paper's values), with its
  /// columns; a curve is drawn for it only where it has the column too.
  std::string comparison_csv;
  std::vector<std::string> comparison_columns;
  std::string comparison_label;  ///< e.g. "paper"
  std::string run_label;         ///< e.g. "tuned" (empty: none)
  /// zeta m_theta_k, one per theta_k_norm column (empty: no bound lines).
  std::vector<double> parameter_bounds;
  std::vector<ControlBound> control_bounds;
  /// Optional convergence.csv of `afc tune` (columns evaluation or stage,evaluation, cost,
  /// best_cost): drawn as convergence.* with a logarithmic cost axis.
  std::string convergence_csv;
};

enum class FigureFormat { kPng, kSvg };

/// One figure written: its stem (tracking, error, control, parameters, convergence), what it
/// shows, and one path per format asked for (same order as the formats).
struct Figure {
  std::string name;
  std::string caption;
  std::vector<std::string> paths;
};

/// Draws tracking (y_i against r_i), error (e_i), control (u_j with its bounds), parameters
/// (||theta_k|| with zeta m_theta_k, when the trace has the columns) and convergence (when
/// given) into `directory`, in each of `formats`. Throws std::runtime_error when gnuplot is
/// missing or fails (the message says which).
std::vector<Figure> draw_run_figures(const RunFigures& run, const std::string& directory,
                                     const std::vector<FigureFormat>& formats);

/// The PNG figures of `afc tune --plots`: draw_run_figures in PNG only; returns the paths.
std::vector<std::string> write_plots(const std::string& trace_csv, const std::string& directory,
                                     const std::vector<std::string>& columns,
                                     const std::vector<double>& parameter_bounds,
                                     const std::string& title);

/// The column names of a CSV file's header line (empty when it cannot be read).
std::vector<std::string> csv_columns(const std::string& csv_path);

}  // namespace afc::cli
