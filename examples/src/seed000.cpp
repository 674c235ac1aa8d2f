// Seed 000 (Wang, Leu, Hsu 2001): Example 1, parameter drift of the gradient law and its cure by
// the generalized projection; Example 2, the pendulum under 0.3 sin 10t with and without the
// robust (variable-structure) term.
#include <algorithm>
#include <cmath>

#include "afc/design/examples/parameter_drift.hpp"
#include "afc/design/gp_robust_fnn_design.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/sim/rk4.hpp"
#include "common.hpp"

namespace afc::examples::detail {
namespace {

ReproductionResult drift(const io::JsonField& options) {
  options.require_only({"duration", "radius", "zeta"});
  const double duration = duration_option(options, "duration", 1000.0);
  const double radius = options.has("radius") ? options.at("radius").positive() : 1.5;
  const double zeta = options.has("zeta") ? options.at("zeta").number() : 1.0;
  if (!(zeta >= 1.0 && zeta <= 2.0))
    options.at("zeta").fail("must lie in [1, 2]");
  ReproductionResult out;
  for (auto law :
       {runtime::AdaptationLaw::kGradient, runtime::AdaptationLaw::kGeneralizedProjection}) {
    design::ParameterDriftLoop loop;
    loop.law = law;
    loop.band = {radius, zeta};
    Eigen::VectorXd s(4);
    s << 1.0, 1.0, 0.5, 0.5;
    design::Rk4Workspace w(4);
    const double h = 1e-3;
    Run run;
    run.label =
        law == runtime::AdaptationLaw::kGradient ? "gradient (27)" : "generalized projection (33)";
    run.trace.columns = {"t", "x1", "x2", "a1_hat", "a2_hat", "a_hat_norm", "closed_form_norm"};
    const long steps = static_cast<long>(std::lround(duration / h));
    double largest = 0.0;
    for (long k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) * h;
      largest = std::max(largest, std::hypot(s[2], s[3]));
      if (k % 1000 == 0) {
        run.trace.rows.push_back({t, s[0], s[1], s[2], s[3], std::hypot(s[2], s[3]),
                                  std::sqrt(0.5) * std::pow(1.0 + t, 1.0 / 7.0)});
      }
      if (k < steps)
        design::rk4_step(loop, t, h, s, w);
    }
    const double norm = std::hypot(s[2], s[3]);
    const bool gradient = law == runtime::AdaptationLaw::kGradient;
    // (32) in closed form; the RK4 run (h = 1 ms) follows it to 1e-6 relative.
    const double closed = std::sqrt(0.5) * std::pow(1.0 + duration, 1.0 / 7.0);
    const double bound = zeta * radius;
    out.findings.push_back(
        {"||a_hat(" + std::to_string(static_cast<int>(duration)) + ")||, " + run.label, norm,
         gradient ? "(1/sqrt 2)(1+t)^(1/7) = " + std::to_string(closed) : "<= zeta m_a",
         gradient ? "grows without bound under the gradient law" : "",
         gradient ? Check::near(closed, 1e-6 * closed) : Check::at_most(bound, 1e-6 * bound)});
    out.findings.push_back({"max ||a_hat|| over the run, " + run.label, largest,
                            gradient ? "-" : "<= zeta m_a", "",
                            gradient ? Check{} : Check::at_most(bound, 1e-6 * bound)});
    run.metrics.simulated_time = duration;
    out.runs.push_back(std::move(run));
  }
  std::vector<Curve> norms = per_run(out.runs, "a_hat_norm");
  norms.push_back({0, "closed_form_norm", "closed form (32)", 0.0});
  norms.push_back({-1, "", "zeta m_a", zeta * radius});
  out.figures.push_back(
      {"parameter_norm.png", "Example 1: ||a_hat|| (drift and its cure)", "||a_hat||", norms});
  out.figures.push_back({"state.png", "Example 1: x_1", "x_1", per_run(out.runs, "x1")});
  return out;
}

ReproductionResult robustness(const io::JsonField& options) {
  options.require_only({"switching_gain", "duration"});
  const double gain =
      options.has("switching_gain") ? options.at("switching_gain").positive() : 20.0;
  const double duration = duration_option(options, "duration", 10.0);
  design::GpRobustFnnSpec spec;
  spec.base.order = 2;
  spec.base.sample_time = 1e-4;
  spec.base.learning_rate = 10.0;
  spec.base.zeta = 2.0;
  spec.base.radii = Eigen::Vector4d(30, 30, 30, 15);
  spec.base.b_hat_floor = 0.05;
  spec.pole_rate = 1.0;
  spec.q = 10.0 * Eigen::Matrix2d::Identity();
  const double mx = M_PI / 6;
  spec.grids = {{-mx, mx, 5, 0.0}, {-mx, mx, 5, 0.0}, {-50, 50, 5, 0.0}};
  spec.seed = 2001;
  const design::InvertedPendulum plant({1.0, 0.1, 0.5, 9.8});
  design::Scenario s;
  s.duration = duration;
  s.plant_step = 1e-4;
  s.sample_time = 1e-4;
  s.initial_state = Eigen::Vector2d(M_PI / 30, 0.0);
  s.references = {{design::Signal::Shape::kSine, M_PI / 30, 1.0, 0.0, 0.0}};
  s.disturbances = {{design::Signal::Shape::kSine, 0.3, 10.0, 0.0, 0.0}};
  s.transient = 2.0;
  s.divergence_bound = 100.0;
  ReproductionResult out;
  for (double yf : {gain, 0.0}) {
    spec.base.switching_gain = yf;
    const design::GpRobustFnnDesign d = design::design_gp_robust_fnn(spec);
    runtime::GpRobustFnnController<double> controller(d.params);
    out.runs.push_back(simulate_run(
        yf > 0 ? "robust, y_f = " + std::to_string(static_cast<int>(yf)) : "non-robust, y_f = 0",
        plant, controller, s, 100));
    out.runs.back().scheme = d.params;
    const Run& r = out.runs.back();
    out.findings.push_back({"ISE, " + r.label, r.metrics.ise, "-", ""});
    out.findings.push_back({"max |e| for t >= 2 s, " + r.label, r.metrics.max_error_after_transient,
                            "-",
                            "the paper claims the robust law tracks better under the disturbance"});
    out.findings.push_back({"max |u|, " + r.label, r.metrics.max_abs_u, "-", ""});
  }
  std::vector<Curve> tracking = per_run(out.runs, "x1");
  tracking.push_back({0, "r", "r = (pi/30) sin t", 0.0});
  out.figures.push_back({"tracking.png", "Example 2: x_1 against r", "x_1 [rad]", tracking});
  out.figures.push_back(
      {"error.png", "Example 2: tracking error", "e [rad]", per_run(out.runs, "e")});
  out.figures.push_back(
      {"control.png", "Example 2: control input", "u [N]", per_run(out.runs, "u")});
  std::vector<Curve> theta;
  for (int k = 0; k < 4; ++k)
    theta.push_back(
        {0, "theta" + std::to_string(k) + "_norm", "||theta_" + std::to_string(k) + "||", 0.0});
  for (int k = 0; k < 4; ++k)
    theta.push_back({-1, "", "zeta m_" + std::to_string(k), 2.0 * spec.base.radii[k]});
  out.figures.push_back(
      {"parameters.png", "Example 2: consequent norms (robust run) and zeta m", "norm", theta});
  return out;
}

}  // namespace

Reproduction seed000_parameter_drift() {
  return {"seed000_parameter_drift", "Wang, Leu, Hsu 2001 (seed 000), Example 1",
          "the gradient law drifts ((1+t)^(1/7)); the generalized projection keeps ||a_hat|| <= "
          "zeta m_a",
          drift};
}

Reproduction seed000_pendulum_robustness() {
  return {"seed000_pendulum_robustness", "Wang, Leu, Hsu 2001 (seed 000), Example 2",
          "inverted pendulum under 0.3 sin 10t: the robust FNN (y_f = 20) against the same "
          "adaptive law without the robust term",
          robustness};
}

}  // namespace afc::examples::detail
