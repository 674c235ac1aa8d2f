// Seed 001 (Mohammadzadeh & Hashemzadeh 2015): Example 1 (flexible joint), Example 2 (the two-link
// arm, for the three readings of the compensator (36), specs A4), and Table 1 (type-1 against
// type-2 on Examples 2 and 3).
#include <cmath>

#include "afc/design/plants/coupled_pendulums.hpp"
#include "afc/design/plants/flexible_joint.hpp"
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
  const double duration = duration_option(options, "duration", 10.0);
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
    out.runs.back().scheme = p;
    const Run& r = out.runs.back();
    out.findings.push_back(
        {"diverged, " + label, r.metrics.diverged ? 1.0 : 0.0, "0", "", Check::near(0.0, 0.0)});
    out.findings.push_back({"max |e_i| for t >= 5 s, " + label, r.metrics.max_error_after_transient,
                            "within ~1 (Fig. 8 axis)", "", Check::at_most(1.0)});
    out.findings.push_back({"max |u_i| for t >= 1 s, " + label,
                            std::max(max_abs(r.trace, "u1", 1.0), max_abs(r.trace, "u2", 1.0)),
                            "within ~200 (Fig. 9 axis)", "", Check::at_most(200.0)});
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

namespace afc::examples::detail {
namespace {

// Wraps the controller to sum, over the samples as Table 1 does, the squares of e_i = y_i - r_i,
// of the state-estimation errors x_ij - x_hat_ij (x_hat = e_hat + y_r, read before the step) and
// of u_i.
struct TableSums {
  runtime::ObserverIt2FnnController<double>* c;
  int p, n;
  std::vector<double> e, estimation, u;

  TableSums(runtime::ObserverIt2FnnController<double>& controller, int outputs, int order)
      : c(&controller), p(outputs), n(order), e(outputs), estimation(outputs * order), u(outputs) {}
  std::uint32_t faults() const { return c->faults(); }
  void step(const double* x, const double* r, double* out) noexcept {
    for (int i = 0; i < p; ++i) {
      const auto& e_hat = c->error_estimate(i);
      for (int k = 0; k < n; ++k) {
        const double d = x[i * n + k] - (e_hat[k] + r[i * (n + 1) + k]);
        estimation[static_cast<std::size_t>(i * n + k)] += d * d;
      }
      const double err = x[i * n] - r[i * (n + 1)];
      e[static_cast<std::size_t>(i)] += err * err;
    }
    c->step(x, r, out);
    for (int i = 0; i < p; ++i)
      u[static_cast<std::size_t>(i)] += out[i] * out[i];
  }
};

design::Scenario sine_scenario(double duration, int outputs, double amplitude) {
  design::Scenario s;
  s.duration = duration;
  s.plant_step = 1e-3;
  s.sample_time = 1e-3;
  s.initial_state = Eigen::VectorXd::Zero(2 * outputs);
  const design::Signal sine{design::Signal::Shape::kSine, amplitude, 1.0, 0.0, 0.0};
  s.references.assign(static_cast<std::size_t>(outputs), sine);
  s.transient = duration / 2;
  return s;
}

ReproductionResult flexible_joint(const io::JsonField& options) {
  options.require_only({"gains", "duration", "noise_variance", "noise_seed"});
  const bool printed =
      options.has("gains") && options.at("gains").choice({"text", "printed_p"}) == 1;
  const double duration = duration_option(options, "duration", 40.0);
  const double variance =
      options.has("noise_variance") ? options.at("noise_variance").number_at_least(0.0) : 0.1;
  long seed = 1;
  if (auto v = options.find("noise_seed")) {
    seed = v->integer();
    if (seed < 0)
      v->fail("must be >= 0");
  }
  const design::FlexibleJointCompanion plant(design::FlexibleJointParams{});
  design::Scenario s;
  s.duration = duration;
  s.plant_step = 1e-3;
  s.sample_time = 1e-3;
  s.initial_state = Eigen::Vector4d::Zero();
  // y_r = 10/(s + 10) applied to sin t from rest (specs 2.6 reading A; the command is the spec's
  // placeholder): (10/sqrt(101)) sin(t - atan(1/10)) + (10/101) e^{-10 t}.
  design::Signal steady{design::Signal::Shape::kSine, 10.0 / std::sqrt(101.0), 1.0, -std::atan(0.1),
                        0.0};
  design::Signal transient;
  transient.shape = design::Signal::Shape::kExponential;
  transient.amplitude = 10.0 / 101.0;
  transient.rate = -10.0;
  s.references = {design::Signal::sum({steady, transient})};
  if (variance > 0.0) {
    design::Signal noise;
    noise.shape = design::Signal::Shape::kGaussian;
    noise.amplitude = std::sqrt(variance);  // per-sample variance (specs A15)
    noise.seed = static_cast<std::uint64_t>(seed);
    noise.hold = 1e-3;
    s.disturbances = {noise};
  }
  s.transient = 10.0;
  runtime::ObserverIt2FnnController<double> controller(seed001_example1_params(printed));
  ReproductionResult out;
  out.runs.push_back(simulate_run(
      printed ? "gains of the printed P (poles -8,-8,-9,-9 / -25)" : "text gains (poles -10 / -20)",
      plant, controller, s, 10));
  out.runs.back().scheme = seed001_example1_params(printed);
  const Run& r = out.runs.back();
  out.findings.push_back(
      {"diverged", r.metrics.diverged ? 1.0 : 0.0, "0", "", Check::near(0.0, 0.0)});
  out.findings.push_back(
      {"max |e| for t >= 10 s", r.metrics.max_error_after_transient, "small (Fig. 4)", ""});
  out.findings.push_back({"max |u|", r.metrics.max_abs_u, "within ~500 (Fig. 5 axis)",
                          "the peak is the first samples: observer peaking (K_o up to 3.9e5)",
                          Check::at_most(500.0)});
  out.findings.push_back({"max |u| for t >= 1 s", max_abs(r.trace, "u", 1.0), "within ~500", "",
                          Check::at_most(500.0)});
  out.figures.push_back({"tracking.png",
                         "Fig. 4: y and y_r",
                         "z_1 [rad]",
                         {{0, "x1", "y", 0.0}, {0, "r", "y_r", 0.0}}});
  out.figures.push_back(
      {"error.png", "Fig. 4: tracking error", "y_r - y [rad]", {{0, "e", "e", 0.0}}});
  out.figures.push_back({"control.png", "Fig. 5: control input", "u", {{0, "u", "u", 0.0}}});
  out.figures.push_back({"parameters.png",
                         "||theta_f|| (weights boxed to [-W, W], q to [0, 1])",
                         "norm",
                         {{0, "theta0_norm", "||theta_f||", 0.0}}});
  return out;
}

// Ex. 2 and Ex. 3 with type-1 (one width) and type-2 sets; the sums of Table 1.
ReproductionResult type1_vs_type2(const io::JsonField& options) {
  options.require_only({"example2_duration", "example3_duration", "type1_width"});
  const double t2 = duration_option(options, "example2_duration", 10.0);
  const double t3 = duration_option(options, "example3_duration", 5.0);
  const double w1 = options.has("type1_width") ? options.at("type1_width").positive() : 0.6;
  struct Case {
    const char* label;
    int example, sets;
    bool type2;
  };
  const Case cases[] = {
      {"Ex. 2, type-1, 3 sets", 2, 3, false}, {"Ex. 2, type-2, 2 sets", 2, 2, true},
      {"Ex. 2, type-2, 3 sets", 2, 3, true},  {"Ex. 3, type-1, 5 sets", 3, 5, false},
      {"Ex. 3, type-2, 2 sets", 3, 2, true},  {"Ex. 3, type-2, 3 sets", 3, 3, true}};
  const design::PlanarArm arm(design::PlanarArmParams::seed001());
  const design::MovingSpringPendulums pendulums(design::MovingSpringPendulumsParams{});
  ReproductionResult out;
  for (const Case& c : cases) {
    const double narrow = c.type2 ? 0.4 : w1, wide = c.type2 ? 0.8 : w1;
    auto p = c.example == 2 ? seed001_example2_params(c.sets, narrow, wide)
                            : seed001_example3_params(c.sets, narrow, wide);
    runtime::ObserverIt2FnnController<double> controller(p);
    TableSums sums(controller, 2, 2);
    design::Scenario s = c.example == 2 ? sine_scenario(t2, 2, 1.0) : sine_scenario(t3, 2, 0.0);
    if (c.example == 3)
      s.initial_state = Eigen::Vector4d(0.5, 0.0, 0.5, 0.0);  // not given; specs 8.3 hint
    out.runs.push_back(simulate_run(
        c.label, c.example == 2 ? static_cast<const design::Plant&>(arm) : pendulums, sums, s, 10));
    out.runs.back().scheme = p;
    const std::string tag = std::string(", ") + c.label;
    const bool ex2 = c.example == 2;
    auto paper = [&](double t1_2, double t2_2, double t1_3, double t2_3) {
      const double v = ex2 ? (c.type2 ? t2_2 : t1_2) : (c.type2 ? t2_3 : t1_3);
      return (c.type2 && c.sets == 3) ? std::string("-") : std::to_string(v);
    };
    out.findings.push_back(
        {"sum e1^2" + tag, sums.e[0], paper(8.9897, 6.5844, 3.9912, 3.9108), ""});
    out.findings.push_back(
        {"sum e2^2" + tag, sums.e[1], paper(10.4152, 9.1876, 3.9633, 3.9456), ""});
    out.findings.push_back({"sum (x11 - x11_hat)^2" + tag, sums.estimation[0],
                            paper(0.6245, 0.0980, 6.5231, 4.7794), ""});
    out.findings.push_back({"sum (x12 - x12_hat)^2" + tag, sums.estimation[1],
                            paper(536.1854, 515.1561, 908.7340, 803.7724), ""});
    out.findings.push_back({"sum (x21 - x21_hat)^2" + tag, sums.estimation[2],
                            paper(10.2652, 14.1028, 2.5452, 0.8003), ""});
    out.findings.push_back({"sum (x22 - x22_hat)^2" + tag, sums.estimation[3],
                            paper(96.8741, 53.8202, 363.0379, 468.0687), ""});
    out.findings.push_back({"sum u1^2" + tag, sums.u[0], paper(30825, 18574, 14102, 13940), ""});
    out.findings.push_back(
        {"sum u2^2" + tag, sums.u[1], paper(906.1204, 977.7816, 18181, 18342), ""});
    out.findings.push_back({"diverged" + tag, out.runs.back().metrics.diverged ? 1.0 : 0.0, "0", "",
                            Check::near(0.0, 0.0)});
  }
  std::vector<Curve> ex2, ex3;
  for (int i = 0; i < 6; ++i)
    (i < 3 ? ex2 : ex3).push_back({i, "e1", out.runs[static_cast<std::size_t>(i)].label, 0.0});
  out.figures.push_back(
      {"example2_error.png", "Ex. 2: r - y_1, type-1 against type-2", "e_1 [rad]", ex2});
  out.figures.push_back(
      {"example3_error.png", "Ex. 3 (Fig. 13): r - y_1, type-1 against type-2", "e_1 [rad]", ex3});
  return out;
}

}  // namespace

Reproduction seed001_flexible_joint() {
  return {"seed001_flexible_joint",
          "Mohammadzadeh & Hashemzadeh 2015 (seed 001), Example 1, Figs. 4-5",
          "single-link flexible-joint robot in its companion coordinates (g = 1 known), the "
          "prefiltered sine reference and white noise of variance 0.1 on the input",
          flexible_joint};
}

Reproduction seed001_type1_vs_type2() {
  return {"seed001_type1_vs_type2", "Mohammadzadeh & Hashemzadeh 2015 (seed 001), Table 1",
          "Ex. 2 (two-link arm) and Ex. 3 (coupled pendulums, moving spring) with type-1 and "
          "type-2 sets: the sums of squared errors, estimation errors and inputs",
          type1_vs_type2};
}

}  // namespace afc::examples::detail
