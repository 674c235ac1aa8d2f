#include "report_figures.hpp"

#include <cmath>

namespace afc::cli {

void add_frozen_bounds(const io::FrozenFile& frozen, RunFigures& run) {
  add_scheme_bounds(frozen.controller, run);
}

void add_scheme_bounds(const io::SchemeParams& params, RunFigures& run) {
  auto limit = [&run](double value, const char* label) {
    if (std::isfinite(value) && value > 0.0)
      run.control_bounds.push_back({value, label});
  };
  if (const auto* c = std::get_if<runtime::GpRobustFnnParams>(&params)) {
    limit(c->output_limit, "output limit");
    run.parameter_bounds.clear();
    for (Eigen::Index k = 0; k < c->radii.size(); ++k)
      run.parameter_bounds.push_back(double(c->zeta) * c->radii[k]);
  } else if (const auto* m = std::get_if<runtime::MimoRegularisedFuzzyParams>(&params)) {
    limit(m->input_bound, "u_M");
  } else if (const auto* h = std::get_if<runtime::HybridPetriFnnParams>(&params)) {
    limit(h->output_limit, "output limit");
    // Blocks theta_f1..p, theta_g11..pp, theta_D1..p (HybridPetriFnnController::consequent_norm).
    run.parameter_bounds.clear();
    const auto add = [&run](Eigen::Index columns, const runtime::ProjectionBand& band) {
      for (Eigen::Index k = 0; k < columns; ++k)
        run.parameter_bounds.push_back(band.zeta * band.radius);
    };
    add(h->theta_f0.cols(), h->band_f);
    add(h->theta_g0.cols(), h->band_g);
    add(h->theta_d0.cols(), h->band_d);
  } else if (const auto* o = std::get_if<runtime::ObserverIt2FnnParams>(&params)) {
    limit(o->output_limit, "output limit");
  }
}

std::string write_run_report(const std::string& directory, const std::string& title,
                             const RunFigures& run, const ReportTable& summary,
                             const std::string& details, std::ostream& log) {
  const std::vector<Figure> figures =
      draw_run_figures(run, directory, {FigureFormat::kSvg, FigureFormat::kPng});
  const std::string page = write_html_report(directory, title, summary, figures, details);
  log << "wrote " << page << " (" << figures.size() << " figures, each as .svg and .png)\n";
  return page;
}

}  // namespace afc::cli
