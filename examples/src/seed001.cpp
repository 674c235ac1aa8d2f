// Seed 001 (Mohammadzadeh & Hashemzadeh 2015), Example 2: the two-link arm tracking sin t with the
// observer-based ST2FNN controller, for the three readings of the compensator (36) (specs A4).
#include "afc/design/plants/robots.hpp"
#include "afc/examples/paper_parameters.hpp"
#include "common.hpp"

namespace afc::examples::detail {
namespace {

ReproductionResult run(const io::JsonField& options) {
  options.require_only({"forms", "duration", "error_signal"});
  std::vector<runtime::CompensatorForm> forms = {runtime::CompensatorForm::kRobust,
                                                 runtime::CompensatorForm::kExact,
                                                 runtime::CompensatorForm::kLiteral};
  static const char* kNames[] = {"literal", "exact", "robust"};
  if (auto f = options.find("forms")) {
    forms.clear();
    for (std::size_t i = 0; i < f->size(); ++i)
      forms.push_back(static_cast<runtime::CompensatorForm>(
          f->element(i).choice({"literal", "exact", "robust"})));
  }
  const double duration = options.has("duration") ? options.at("duration").positive() : 10.0;
  runtime::ObservationErrorSignal signal = runtime::ObservationErrorSignal::kOracle;
  if (auto e = options.find("error_signal"))
    signal = e->choice({"oracle", "output_only"}) == 0
                 ? runtime::ObservationErrorSignal::kOracle
                 : runtime::ObservationErrorSignal::kOutputOnly;
  const design::PlanarArm arm(design::PlanarArmParams::seed001());
  design::Scenario s;
  s.duration = duration;
  s.plant_step = 1e-3;
  s.sample_time = 1e-3;
  s.initial_state = Eigen::Vector4d::Zero();
  const design::Signal sine{design::Signal::Shape::kSine, 1.0, 1.0, 0.0, 0.0};
  s.references = {sine, sine};
  s.transient = 5.0;
  ReproductionResult out;
  for (auto form : forms) {
    auto p = seed001_example2_params();
    p.compensator = form;
    p.error_signal = signal;
    runtime::ObserverIt2FnnController<double> controller(p);
    const std::string label = std::string("compensator ") + kNames[static_cast<int>(form)];
    out.runs.push_back(simulate_run(label, arm, controller, s, 10));
    const Run& r = out.runs.back();
    out.findings.push_back({"diverged, " + label, r.metrics.diverged ? 1.0 : 0.0, "0", ""});
    out.findings.push_back({"max |e_i| for t >= 5 s, " + label, r.metrics.max_error_after_transient,
                            "within ~1 (Fig. 8 axis)", ""});
    out.findings.push_back({"max |u_i| for t >= 1 s, " + label,
                            std::max(max_abs(r.trace, "u1", 1.0), max_abs(r.trace, "u2", 1.0)),
                            "within ~200 (Fig. 9 axis)", ""});
  }
  out.figures.push_back({"tracking.png",
                         "Fig. 8: y_1, y_2 and r (first run)",
                         "q [rad]",
                         {{0, "x1", "y_1", 0.0}, {0, "x3", "y_2", 0.0}, {0, "r1", "r", 0.0}}});
  out.figures.push_back(
      {"error_link1.png", "tracking error of link 1", "r - y_1 [rad]", per_run(out.runs, "e1")});
  out.figures.push_back(
      {"error_link2.png", "tracking error of link 2", "r - y_2 [rad]", per_run(out.runs, "e2")});
  out.figures.push_back(
      {"control_link1.png", "Fig. 9: control input u_1", "u_1 [N m]", per_run(out.runs, "u1")});
  out.figures.push_back(
      {"control_link2.png", "Fig. 9: control input u_2", "u_2 [N m]", per_run(out.runs, "u2")});
  std::vector<Curve> norms;
  for (int k = 0; k < 4; ++k) {
    static const char* kBlocks[] = {"||theta_f1||", "||theta_g1||", "||theta_f2||", "||theta_g2||"};
    norms.push_back({0, "theta" + std::to_string(k) + "_norm", kBlocks[k], 0.0});
  }
  out.figures.push_back({"parameters.png", "ST2FNN parameter norms (first run)", "norm", norms});
  return out;
}

}  // namespace

Reproduction seed001_two_link_robot() {
  return {"seed001_two_link_robot", "Mohammadzadeh & Hashemzadeh 2015 (seed 001), Example 2",
          "two-link arm, observer + ST2FNN estimates of f and g + adaptive compensator; the three "
          "readings of eq. (36)",
          run};
}

}  // namespace afc::examples::detail
