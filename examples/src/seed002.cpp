// Seed 002 (Chien et al. 2012): Example 1 case 1 (the pendulum, alpha swept as in Fig. 8), case 2
// (coupled pendulums) and Example 2 (the two-link rigid arm from Table 1's initial states), all
// under uniform disturbances in [-0.03, 0.03].
#include <cmath>
#include <cstdio>

#include "afc/design/plants/coupled_pendulums.hpp"
#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/design/plants/robots.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "common.hpp"

namespace afc::examples::detail {
namespace {

ReproductionResult run(const io::JsonField& options) {
  options.require_only({"alphas", "duration", "disturbance_seed", "tokens"});
  const std::vector<double> alphas = numbers_option(
      options, "alphas", {0.1, 0.2, 0.3, 0.5, 0.75, 0.99},
      [](double v) { return v >= 0.0 && v <= 1.0; }, "alpha must lie in [0, 1]");
  const double duration = duration_option(options, "duration", 20.0);
  long seed = 1;
  if (auto s = options.find("disturbance_seed")) {
    seed = s->integer();
    if (seed < 0)
      s->fail("must be >= 0");
  }
  const bool tokens = options.has("tokens") ? options.at("tokens").boolean() : true;
  const design::InvertedPendulum plant(design::InvertedPendulumParams{});
  design::Scenario s;
  s.duration = duration;
  s.plant_step = 1e-3;
  s.sample_time = 1e-3;
  s.initial_state = Eigen::Vector2d(0.2, 0.0);
  s.references = {design::Signal::sum({{design::Signal::Shape::kSine, 0.1, 0.5, 0.0, 0.0},
                                       {design::Signal::Shape::kSine, 0.1, 1.0, M_PI / 2, 0.0}})};
  design::Signal noise;
  noise.shape = design::Signal::Shape::kUniform;
  noise.amplitude = 0.03;
  noise.seed = static_cast<std::uint64_t>(seed);
  noise.hold = 1e-3;
  s.disturbances = {noise};
  s.transient = 1.0;
  ReproductionResult out;
  for (double alpha : alphas) {
    auto p = seed002_case1_params(alpha);
    if (!tokens)
      p.k_a = 0.0;
    runtime::HybridPetriFnnController<double> controller(p);
    char label[32];
    std::snprintf(label, sizeof label, "alpha = %.2f", alpha);
    Run r = simulate_run(label, plant, controller, s, 10);
    r.scheme = p;
    append_running_cost(r.trace, {"e"}, "J");
    out.findings.push_back({std::string("J(") + std::to_string(static_cast<int>(duration)) +
                                ") = (1/2) int e^2 dt, " + label,
                            0.5 * r.metrics.ise, "~1e-3 (Fig. 8, x10^-3 axis)",
                            "paper's probable order: 0.1 > 0.99 > 0.75 > 0.5 > 0.2 > 0.3",
                            Check::at_most(5e-3)});
    out.findings.push_back({std::string("max |u|, ") + label, r.metrics.max_abs_u,
                            "<= 100 (Fig. 7)", "", Check::at_most(100.0)});
    out.runs.push_back(std::move(r));
  }
  // Fig. 5-7 show alpha = 0.3; use it when swept, else the first run.
  int shown = 0;
  for (std::size_t i = 0; i < alphas.size(); ++i) {
    if (std::abs(alphas[i] - 0.3) < 1e-12)
      shown = static_cast<int>(i);
  }
  out.figures.push_back({"tracking.png",
                         "Fig. 5: y and y_m (" + out.runs[shown].label + ")",
                         "angle [rad]",
                         {{shown, "x1", "y", 0.0}, {shown, "r", "y_m", 0.0}}});
  out.figures.push_back({"control.png",
                         "Fig. 7: u (" + out.runs[shown].label + ")",
                         "u [N]",
                         {{shown, "u", "u", 0.0}}});
  out.figures.push_back(
      {"cost.png", "Fig. 8: J(t) = (1/2) int_0^t e^2 for each alpha", "J", per_run(out.runs, "J")});
  out.figures.push_back(
      {"error.png", "tracking error for each alpha", "e [rad]", per_run(out.runs, "e")});
  std::vector<Curve> norms;
  static const char* kBlocks[] = {"||theta_f||", "||theta_g||", "||theta_D||"};
  static const double kBounds[] = {75.0, 30.0, 150.0};
  for (int k = 0; k < 3; ++k)
    norms.push_back({shown, "theta" + std::to_string(k) + "_norm", kBlocks[k], 0.0});
  for (int k = 0; k < 3; ++k)
    norms.push_back({-1, "", std::string("zeta m: ") + kBlocks[k], kBounds[k]});
  out.figures.push_back(
      {"parameters.png", "parameter norms and their bounds zeta m", "norm", norms});
  return out;
}

}  // namespace

Reproduction seed002_pendulum_alpha_sweep() {
  return {
      "seed002_pendulum_alpha_sweep", "Chien et al. 2012 (seed 002), Example 1 case 1, Figs. 5-8",
      "pendulum with the hybrid direct/indirect Petri FNN output-feedback controller; J(20) for "
      "alpha in {0.1, 0.2, 0.3, 0.5, 0.75, 0.99}",
      run};
}

}  // namespace afc::examples::detail

namespace afc::examples::detail {
namespace {

design::Signal sines(double a1, double w1, double a2, double w2, double phase) {
  return design::Signal::sum({{design::Signal::Shape::kSine, a1, w1, phase, 0.0},
                              {design::Signal::Shape::kSine, a2, w2, phase, 0.0}});
}

std::vector<design::Signal> uniform_noise(long seed) {
  std::vector<design::Signal> out;
  for (int i = 0; i < 2; ++i) {
    design::Signal noise;
    noise.shape = design::Signal::Shape::kUniform;
    noise.amplitude = 0.03;
    noise.seed = static_cast<std::uint64_t>(seed + i);
    noise.hold = 1e-3;
    out.push_back(noise);
  }
  return out;
}

void two_output_figures(ReproductionResult& out, const char* name) {
  out.figures.push_back(
      {"tracking_y1.png",
       std::string(name) + ": y_1 and y_m1",
       "y_1 [rad]",
       {{0, "x1", "y_1 (" + out.runs[0].label + ")", 0.0}, {0, "r1", "y_m1", 0.0}}});
  out.figures.push_back(
      {"tracking_y2.png",
       std::string(name) + ": y_2 and y_m2",
       "y_2 [rad]",
       {{0, "x3", "y_2 (" + out.runs[0].label + ")", 0.0}, {0, "r2", "y_m2", 0.0}}});
  out.figures.push_back({"error_y1.png", "y_m1 - y_1", "e_1 [rad]", per_run(out.runs, "e1")});
  out.figures.push_back({"error_y2.png", "y_m2 - y_2", "e_2 [rad]", per_run(out.runs, "e2")});
  out.figures.push_back({"control_u1.png", "control input u_1", "u_1", per_run(out.runs, "u1")});
  out.figures.push_back({"control_u2.png", "control input u_2", "u_2", per_run(out.runs, "u2")});
  // Blocks: theta_f1, theta_f2, theta_g11 .. theta_g22, theta_D1, theta_D2 (first run), each
  // bounded by zeta m of its family.
  static const char* kBlocks[] = {"f1", "f2", "g11", "g12", "g21", "g22", "D1", "D2"};
  std::vector<Curve> norms;
  for (int k = 0; k < 8; ++k)
    norms.push_back({0, "theta" + std::to_string(k) + "_norm",
                     std::string("||theta_") + kBlocks[k] + "||", 0.0});
  out.figures.push_back(
      {"parameters.png", "parameter norms (first run); bounds zeta m per family", "norm", norms});
}

void two_output_findings(ReproductionResult& out, const Run& r) {
  out.findings.push_back(
      {"diverged, " + r.label, r.metrics.diverged ? 1.0 : 0.0, "0", "", Check::near(0.0, 0.0)});
  out.findings.push_back({"max |e_i| for t >= 5 s, " + r.label, r.metrics.max_error_after_transient,
                          "\"quickly track\" (figures only)", ""});
  out.findings.push_back({"max |u_i|, " + r.label, r.metrics.max_abs_u, "within -100..150 (axis)",
                          "", Check::at_most(150.0)});
}

ReproductionResult coupled(const io::JsonField& options) {
  options.require_only({"alphas", "duration"});
  const std::vector<double> alphas = numbers_option(
      options, "alphas", {0.3, 0.99}, [](double v) { return v >= 0.0 && v <= 1.0; },
      "alpha must lie in [0, 1]");
  const double duration = duration_option(options, "duration", 20.0);
  const design::FixedSpringPendulums plant(design::FixedSpringPendulumsParams{});
  design::Scenario s;
  s.duration = duration;
  s.plant_step = 1e-3;
  s.sample_time = 1e-3;
  s.initial_state = Eigen::Vector4d(0.2, 0, 0, 0);
  s.references = {sines(0.09 * M_PI, 0.5, 0.03 * M_PI, 1.5, 0.0),
                  sines(0.09 * M_PI, 0.5, 0.03 * M_PI, 1.5, M_PI / 2)};
  s.disturbances = uniform_noise(1);
  s.transient = 5.0;
  ReproductionResult out;
  for (double alpha : alphas) {
    runtime::HybridPetriFnnController<double> controller(seed002_case2_params(alpha));
    char label[32];
    std::snprintf(label, sizeof label, "alpha = %.2f", alpha);
    out.runs.push_back(simulate_run(label, plant, controller, s, 10));
    out.runs.back().scheme = seed002_case2_params(alpha);
    two_output_findings(out, out.runs.back());
  }
  two_output_figures(out, "Figs. 10-14");
  return out;
}

ReproductionResult robot(const io::JsonField& options) {
  options.require_only({"alpha", "rho", "duration"});
  const double alpha = options.has("alpha") ? options.at("alpha").number() : 1.0;
  if (!(alpha >= 0.0 && alpha <= 1.0))
    options.at("alpha").fail("must lie in [0, 1]");
  const double rho = options.has("rho") ? options.at("rho").number_at_least(0.0) : 0.5;
  const double duration = duration_option(options, "duration", 20.0);
  const design::UniformRodArm arm(design::UniformRodArmParams{});
  // Table 1: four initial states and observer initial states.
  const Eigen::Vector4d x0[4] = {
      {0.2, 0, 0, 0}, {0.25, 0, 0.15, 0}, {-0.1, 0, 0.45, 0}, {-0.15, 0, 0.4, 0}};
  const Eigen::Vector4d xh0[4] = {
      {0.1, 0, -0.1, 0}, {0, 0, 0, 0}, {0, 0, 0.6, 0}, {0.1, 0, 0.5, 0}};
  ReproductionResult out;
  for (int c = 0; c < 4; ++c) {
    design::Scenario s;
    s.duration = duration;
    s.plant_step = 1e-3;
    s.sample_time = 1e-3;
    s.initial_state = x0[c];
    s.references = {{design::Signal::Shape::kSine, 0.1 * M_PI, 1.0, 0.0, 0.0},
                    {design::Signal::Shape::kSine, 0.1 * M_PI, 1.0, M_PI / 2, 0.0}};
    s.disturbances = uniform_noise(1);
    s.transient = 5.0;
    runtime::HybridPetriFnnController<double> controller(seed002_robot_params(alpha, rho, xh0[c]));
    out.runs.push_back(simulate_run("case " + std::to_string(c + 1), arm, controller, s, 10));
    out.runs.back().scheme = seed002_robot_params(alpha, rho, xh0[c]);
    two_output_findings(out, out.runs.back());
  }
  two_output_figures(out, "Figs. 16-20");
  return out;
}

}  // namespace

Reproduction seed002_coupled_pendulums() {
  return {"seed002_coupled_pendulums",
          "Chien et al. 2012 (seed 002), Example 1 case 2, Figs. 10-14",
          "two inverted pendulums coupled by a spring (G = 6 I), references of two sines each, "
          "alpha = 0.3 (not stated; case 1's value) and 0.99",
          coupled};
}

Reproduction seed002_two_link_robot() {
  return {"seed002_two_link_robot", "Chien et al. 2012 (seed 002), Example 2, Table 1, Figs. 16-20",
          "two-link rigid arm with gravity from the four initial states of Table 1 (no design "
          "values are published; case 2's gains, theta_g(0) = M^-1(0), small rho, alpha near 1)",
          robot};
}

}  // namespace afc::examples::detail
