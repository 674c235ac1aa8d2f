// Figures of a run, drawn by gnuplot (Debian's gnuplot-nox) from a trace CSV.
#pragma once

#include <string>
#include <vector>

namespace afc::cli {

/// Writes tracking.png (x_1 against r), error.png (e), control.png (u) and, when the trace has
/// parameter-norm columns, parameters.png (||theta_k|| with the bounds zeta m_theta_k), into
/// `directory`. Returns the paths written. Throws std::runtime_error when gnuplot is missing or
/// fails (the message says which).
std::vector<std::string> write_plots(const std::string& trace_csv, const std::string& directory,
                                     const std::vector<std::string>& columns,
                                     const std::vector<double>& parameter_bounds,
                                     const std::string& title);

}  // namespace afc::cli
