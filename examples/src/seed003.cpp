// Seed 003 (Yu 2004), Section 4: the gyroscope's unit step in psi with the delayed-state
// disturbance, for rho = 0.5 (Fig. 3) and rho = 0.1 (Fig. 4), without (54) and with (55) the
// fuzzy-neural part, on the spec's surrogate plant (the paper's plant cannot track, specs A2).
#include <cmath>

#include "afc/design/plants/gyroscope.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "common.hpp"

namespace afc::examples::detail {
namespace {

double psi_model(double t) {  // 125 / (s + 5)^3 step response (specs 7.5)
  return 1.0 - std::exp(-5 * t) * (1 + 5 * t + 12.5 * t * t);
}

ReproductionResult run(const io::JsonField& options) {
  options.require_only({"rhos", "fuzzy_neural_law", "sample_time", "duration"});
  const std::vector<double> rhos = numbers_option(
      options, "rhos", {0.5, 0.1}, [](double v) { return v > 0.0; }, "rho must be > 0");
  runtime::FuzzyNeuralLaw law = runtime::FuzzyNeuralLaw::kComposite;
  if (auto l = options.find("fuzzy_neural_law"))
    law = l->choice({"composite", "gradient"}) == 0 ? runtime::FuzzyNeuralLaw::kComposite
                                                    : runtime::FuzzyNeuralLaw::kGradient;
  const double sample_time =
      options.has("sample_time") ? options.at("sample_time").positive() : 1e-3;
  const double duration = duration_option(options, "duration", 5.0);

  const design::GyroscopeSurrogate plant({});
  design::Scenario s;
  s.duration = duration;
  s.plant_step = 1e-4;
  s.sample_time = sample_time;
  s.initial_state = Eigen::Vector3d::Zero();
  s.references = {design::Signal{design::Signal::Shape::kConstant, 0.0, 1.0, 0.0, 125.0}};
  s.disturbances = {design::Signal{design::Signal::Shape::kSine, 2.0, 1.0, 0.0, 0.0}};
  if (const std::string why = s.validate(plant); !why.empty())
    options.fail(why);
  const long every = std::max(1L, static_cast<long>(std::lround(0.01 / sample_time)));

  ReproductionResult out;
  for (double rho : rhos) {
    for (bool fn : {false, true}) {
      runtime::HInfinityTrackingParams p = seed003_params(rho, sample_time);
      if (fn)
        p.fuzzy_neural = seed003_fuzzy_neural(law);
      runtime::HInfinityTrackingController controller(p);
      char label[64];
      std::snprintf(label, sizeof label, "rho = %.2g, %s", rho,
                    fn ? "with FN (55)" : "without FN (54)");
      Run r = simulate_run(label, plant, controller, s, every);
      r.scheme = p;
      // psi error against the reference model psi_m (x3 = psi).
      const std::size_t psi = column(r.trace, "x3");
      r.trace.columns.push_back("psi_error");
      r.trace.columns.push_back("psi_m");
      double worst = 0.0;
      for (auto& row : r.trace.rows) {
        const double e = row[psi] - psi_model(row[0]);
        row.push_back(e);
        row.push_back(psi_model(row[0]));
        if (row[0] >= 3.0)
          worst = std::max(worst, std::abs(e));
      }
      const char* paper =
          rho == 0.5 ? (fn ? "1.8 %" : "4.1 %") : (rho == 0.1 ? (fn ? "0.86 %" : "2.15 %") : "-");
      out.findings.push_back({std::string("max |psi - psi_m| on [3, 5] s, ") + label, worst, paper,
                              "steady-state error relative to the unit step"});
      out.findings.push_back({std::string("max |tau|, ") + label, r.metrics.max_abs_u, "<= 200",
                              "Figs. 3h/4h axes", Check::at_most(200.0)});
      out.runs.push_back(std::move(r));
    }
  }
  std::vector<Curve> psi = per_run(out.runs, "x3");
  psi.push_back({0, "psi_m", "psi_m", 0.0});
  out.figures.push_back({"psi.png", "Figs. 3a/4a: psi and psi_m", "psi [rad]", psi});
  out.figures.push_back(
      {"psi_error.png", "Figs. 3b/4b: e = psi - psi_m", "e [rad]", per_run(out.runs, "psi_error")});
  out.figures.push_back(
      {"theta.png", "Figs. 3c/4c: theta", "theta [rad]", per_run(out.runs, "x1")});
  out.figures.push_back(
      {"torque.png", "Figs. 3h/4h: control input tau", "tau", per_run(out.runs, "u")});
  return out;
}

}  // namespace

Reproduction seed003_gyroscope() {
  return {"seed003_gyroscope", "Yu 2004 (seed 003), Section 4, Figs. 3-4",
          "gyroscope surrogate with a delayed-state disturbance (h = 0.02 s) and w = 2 sin t: "
          "H-infinity tracking with and without the fuzzy-neural part, rho = 0.5 and 0.1",
          run};
}

}  // namespace afc::examples::detail
