// What the figures of a frozen controller's run show, and the report page that gathers them: the
// glue between the commands (tune, simulate) and plots.hpp / report.hpp.
#pragma once

#include <ostream>
#include <string>

#include "afc/io/frozen_file.hpp"
#include "plots.hpp"
#include "report.hpp"

namespace afc::cli {

/// Adds the bounds `frozen` carries to `run`: the smooth input bound u_M (mimo_regularised_fuzzy,
/// seed 004 eq. (36)) or the hard output limit, and the outer projection bounds zeta m_theta of
/// the parameter blocks whose norms the trace records (gp_robust_fnn: zeta m_theta_k, seed 000
/// eq. (10); hybrid_petri_fnn: the bands of theta_f, theta_g, theta_D in its block order).
void add_frozen_bounds(const io::FrozenFile& frozen, RunFigures& run);

/// The same bounds from the parameters of a run that has no frozen file (afc reproduce).
void add_scheme_bounds(const io::SchemeParams& params, RunFigures& run);

/// Draws `run`'s figures into `directory` as SVG and PNG, then writes directory/report.html with
/// `summary` and `details` (see write_html_report); logs "wrote PATH" for the page. Returns the
/// page's path. Throws std::runtime_error when gnuplot fails.
std::string write_run_report(const std::string& directory, const std::string& title,
                             const RunFigures& run, const ReportTable& summary,
                             const std::string& details, std::ostream& log);

}  // namespace afc::cli
