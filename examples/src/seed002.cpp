// Seed 002 (Chien et al. 2012), Example 1 case 1: the pendulum tracking 0.1 sin 0.5t + 0.1 cos t
// under a uniform disturbance in [-0.03, 0.03], with the hybrid weight alpha swept as in Fig. 8.
#include <cmath>
#include <cstdio>

#include "afc/design/plants/inverted_pendulum.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "common.hpp"

namespace afc::examples::detail {
namespace {

ReproductionResult run(const io::JsonField& options) {
  options.require_only({"alphas", "duration", "disturbance_seed", "tokens"});
  std::vector<double> alphas = {0.1, 0.2, 0.3, 0.5, 0.75, 0.99};
  if (auto a = options.find("alphas")) {
    alphas = a->numbers();
    for (std::size_t i = 0; i < alphas.size(); ++i) {
      if (!(alphas[i] >= 0.0 && alphas[i] <= 1.0))
        a->element(i).fail("alpha must lie in [0, 1]");
    }
  }
  const double duration = options.has("duration") ? options.at("duration").positive() : 20.0;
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
    append_running_cost(r.trace, {"e"}, "J");
    out.findings.push_back({std::string("J(") + std::to_string(static_cast<int>(duration)) +
                                ") = (1/2) int e^2 dt, " + label,
                            0.5 * r.metrics.ise, "~1e-3 (Fig. 8, x10^-3 axis)",
                            "paper's probable order: 0.1 > 0.99 > 0.75 > 0.5 > 0.2 > 0.3"});
    out.findings.push_back(
        {std::string("max |u|, ") + label, r.metrics.max_abs_u, "<= 100 (Fig. 7)", ""});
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
