// Seed 004 (Song, Fang, Liu, Lu 2020), Section 5: the two-link robot tracking sin t on both joints,
// without an input bound and with u_M = 150, 100, 50 (specs seed-000-004 B.8-B.10).
#include <cmath>
#include <limits>

#include "afc/design/plants/robots.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "common.hpp"

namespace afc::examples::detail {
namespace {

design::Scenario paper_scenario(double duration) {
  design::Scenario s;
  s.duration = duration;
  s.plant_step = 1e-4;
  s.sample_time = 1e-4;
  s.initial_state = Eigen::Vector4d(0.5, 0, 0.25, 0);
  const design::Signal sine{design::Signal::Shape::kSine, 1.0, 1.0, 0.0, 0.0};
  s.references = {sine, sine};
  s.transient = 5.0;
  return s;
}

ReproductionResult run(const io::JsonField& options) {
  options.require_only({"bounds", "unbounded", "duration"});
  std::vector<double> bounds = numbers_option(
      options, "bounds", {150.0, 100.0, 50.0}, [](double v) { return v > 0.0; },
      "an input bound must be > 0");
  const bool unbounded = options.has("unbounded") ? options.at("unbounded").boolean() : true;
  const double duration = duration_option(options, "duration", 10.0);
  if (unbounded)
    bounds.insert(bounds.begin(), std::numeric_limits<double>::infinity());

  const design::PlanarArm arm(design::PlanarArmParams::seed004());
  ReproductionResult out;
  for (double bound : bounds) {
    runtime::MimoRegularisedFuzzyController<double> controller(seed004_params(bound));
    const std::string label =
        std::isfinite(bound) ? "u_M = " + std::to_string(static_cast<int>(bound)) : "no bound";
    out.runs.push_back(simulate_run(label, arm, controller, paper_scenario(duration), 20));
    out.runs.back().scheme = seed004_params(bound);
    const Run& r = out.runs.back();
    const std::string tag = std::isfinite(bound) ? " (" + label + ")" : " (no bound)";
    const double max_u = std::max(max_value(r.trace, "u1"), max_value(r.trace, "u2"));
    const double min_u = std::min(min_value(r.trace, "u1"), min_value(r.trace, "u2"));
    // The bound (36) holds exactly; the unbounded run's extremes depend on the unpublished
    // theta(0).
    const bool bounded = std::isfinite(bound);
    out.findings.push_back({"max u" + tag, max_u, bounded ? "<= u_M" : "333.7",
                            bounded ? "" : "theta(0) is not published; afc uses theta_gii(0) = 1",
                            bounded ? Check::at_most(bound) : Check{}});
    out.findings.push_back({"min u" + tag, min_u, bounded ? ">= -u_M" : "-291.4", "",
                            bounded ? Check::at_least(-bound) : Check{}});
    out.findings.push_back(
        {"max |e_i| for t >= 5 s" + tag, r.metrics.max_error_after_transient, "-", ""});
    out.findings.push_back({"delta at the end" + tag, controller.delta(), "-",
                            "the delta law only grows (specs B.10 item 6)"});
  }
  out.figures.push_back({"error_link1.png", "Fig. 2-5 (a): tracking error of link 1", "e_1 [rad]",
                         per_run(out.runs, "e1")});
  out.figures.push_back({"error_link2.png", "Fig. 2-5 (b): tracking error of link 2", "e_2 [rad]",
                         per_run(out.runs, "e2")});
  out.figures.push_back({"control_link1.png", "Fig. 2-5 (c): control input u_1", "u_1 [N m]",
                         per_run(out.runs, "u1")});
  out.figures.push_back({"control_link2.png", "Fig. 2-5 (d): control input u_2", "u_2 [N m]",
                         per_run(out.runs, "u2")});
  out.figures.push_back({"tracking.png",
                         "tracking of both links (first run)",
                         "q [rad]",
                         {{0, "x1", "q_1", 0.0},
                          {0, "r1", "y_d1", 0.0},
                          {0, "x3", "q_2", 0.0},
                          {0, "r2", "y_d2", 0.0}}});
  return out;
}

}  // namespace

Reproduction seed004_two_link_robot() {
  return {"seed004_two_link_robot", "Song, Fang, Liu, Lu 2020 (seed 004), Section 5",
          "two-link robot, regularised inverse + delta robust term, with and without the tanh "
          "input bound u_M",
          run};
}

}  // namespace afc::examples::detail
