// The papers' examples as afc runs them (afc::examples, the code behind `afc reproduce`): the
// checkable numbers and the qualitative claims that afc's own runs support. Claims afc cannot
// reproduce are not asserted; docs/reproductions.md reports them with afc's values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "afc/examples/reproduction.hpp"

namespace afc::examples {
namespace {

struct Outcome {
  ReproductionResult result;
  std::map<std::string, double> value;
};

// Runs the reproduction and checks every finding against the paper as `afc reproduce --report`
// does: each check passes except those named in `differs` (the differences docs/reproductions.md
// explains), which must fail.
Outcome reproduce(const std::string& name, const nlohmann::json& options = nlohmann::json::object(),
                  const std::set<std::string>& differs = {}) {
  const io::JsonField field(options, "test", "options");
  Outcome o{find_reproduction(name).run(field), {}};
  for (const Finding& f : o.result.findings) {
    o.value[f.name] = f.value;
    std::printf("  %-60s %12.6g | %s  [%s]\n", f.name.c_str(), f.value, f.paper.c_str(),
                f.check.condition().c_str());
    EXPECT_EQ(f.check.passes(f.value), differs.count(f.name) == 0)
        << name << ": " << f.name << " = " << f.value << ", " << f.check.condition();
  }
  return o;
}

TEST(Reproduction, ChecksCompareWithTheirToleranceAndRefuseNaN) {
  EXPECT_TRUE(Check::near(2.0, 0.5).passes(2.5));
  EXPECT_FALSE(Check::near(2.0, 0.5).passes(2.5000001));
  EXPECT_TRUE(Check::at_most(150.0).passes(150.0));
  EXPECT_FALSE(Check::at_most(150.0).passes(150.0 + 1e-9));
  EXPECT_TRUE(Check::at_least(-150.0).passes(-150.0));
  EXPECT_FALSE(Check::at_least(-150.0).passes(-150.1));
  EXPECT_TRUE(Check::at_most(1.5, 1e-6).passes(1.5 + 1e-6));
  for (const Check& c : {Check::near(0.0, 1.0), Check::at_most(1.0), Check::at_least(-1.0)})
    EXPECT_FALSE(c.passes(std::nan(""))) << c.condition();
  EXPECT_TRUE(Check{}.passes(std::nan("")));
  EXPECT_FALSE(Check{}.checked());
  EXPECT_EQ(Check::at_most(150.0).condition(), "<= 150");
  EXPECT_EQ(Check::near(0.0, 0.0).condition(), "= 0");
}

TEST(Reproduction, UnknownNamesAndOptionsAreRejected) {
  EXPECT_THROW(find_reproduction("seed009"), std::invalid_argument);
  const nlohmann::json bad = {{"alphas", {0.3, 1.5}}};
  EXPECT_THROW(
      find_reproduction("seed002_pendulum_alpha_sweep").run(io::JsonField(bad, "test", "options")),
      io::InputError);
  const nlohmann::json typo = {{"alpha", {0.3}}};
  EXPECT_THROW(
      find_reproduction("seed002_pendulum_alpha_sweep").run(io::JsonField(typo, "test", "options")),
      io::InputError);
}

// Seed 000 Example 1: a_hat_i = (1/2)(1+t)^(1/7) under the gradient law; the projection bounds it.
TEST(Reproduction, Seed000ParameterDrift) {
  const Outcome o = reproduce("seed000_parameter_drift");
  const double closed = std::sqrt(0.5) * std::pow(1001.0, 1.0 / 7.0);
  EXPECT_NEAR(o.value.at("||a_hat(1000)||, gradient (27)"), closed, 1e-6 * closed);
  EXPECT_GT(closed, 1.5);  // the drift passes the bound within the run
  EXPECT_LE(o.value.at("max ||a_hat|| over the run, generalized projection (33)"),
            1.5 * (1 + 1e-6));
}

// Seed 000 Example 2: the robust term beats the same adaptive law without it under 0.3 sin 10t.
TEST(Reproduction, Seed000RobustTermBeatsTheNonRobustBaseline) {
  const Outcome o = reproduce("seed000_pendulum_robustness");
  EXPECT_LT(o.value.at("max |e| for t >= 2 s, robust, y_f = 20"),
            o.value.at("max |e| for t >= 2 s, non-robust, y_f = 0"));
  EXPECT_LT(o.value.at("ISE, robust, y_f = 20"), o.value.at("ISE, non-robust, y_f = 0"));
}

// Seed 001 Example 2: the robust and exact compensators track sin t (Fig. 8: errors within ~1).
TEST(Reproduction, Seed001TwoLinkTracks) {
  // The literal (36) does not track: its X/(s + eps) has the wrong sign for s < 0 (spec A4).
  const Outcome o = reproduce("seed001_two_link_robot", nlohmann::json::object(),
                              {"max |e_i| for t >= 5 s, compensator literal"});
  for (const char* form : {"robust", "exact"}) {
    const std::string tag = std::string(", compensator ") + form;
    EXPECT_EQ(o.value.at("diverged" + tag), 0.0) << form;
    EXPECT_LT(o.value.at("max |e_i| for t >= 5 s" + tag), 0.2) << form;
  }
}

// Seed 001 Example 1: the flexible joint tracks the prefiltered sine with |u| inside Fig. 5's axis
// after the first second (the start is observer peaking), for both gain sets (specs A2).
TEST(Reproduction, Seed001FlexibleJointTracks) {
  for (const char* gains : {"text", "printed_p"}) {
    // The overall peak is the observer's in the first samples, above Fig. 5's axis.
    const Outcome o = reproduce("seed001_flexible_joint", {{"gains", gains}}, {"max |u|"});
    EXPECT_EQ(o.value.at("diverged"), 0.0) << gains;
    EXPECT_LT(o.value.at("max |e| for t >= 10 s"), 0.05) << gains;
    EXPECT_LT(o.value.at("max |u| for t >= 1 s"), 500.0) << gains;
  }
}

// Seed 001 Table 1: afc's sums are reported (docs/reproductions.md); asserted is only that every
// case runs to the end. The paper's type-2-is-better claim is checked cell by cell in the docs,
// not here: the table's own cells disagree with it in 3 of 8 rows.
TEST(Reproduction, Seed001TableOneRuns) {
  const Outcome o = reproduce("seed001_type1_vs_type2");
  for (const examples::Run& r : o.result.runs)
    EXPECT_FALSE(r.metrics.diverged) << r.label;
}

// Seed 002 case 1: every alpha tracks with J(20) of order 1e-3 (the Fig. 8 axis read as x10^-3).
TEST(Reproduction, Seed002AlphaSweepTracks) {
  const Outcome o = reproduce("seed002_pendulum_alpha_sweep");
  for (const examples::Run& r : o.result.runs) {
    EXPECT_FALSE(r.metrics.diverged) << r.label;
    EXPECT_LT(0.5 * r.metrics.ise, 5e-3) << r.label;
    EXPECT_LT(r.metrics.max_abs_u, 100.0) << r.label;  // Fig. 7's axis
  }
}

// Seed 002 case 2: the coupled pendulums stay bounded and track to within 0.2 rad after 5 s.
TEST(Reproduction, Seed002CoupledPendulumsStayBounded) {
  const Outcome o = reproduce("seed002_coupled_pendulums");
  for (const examples::Run& r : o.result.runs) {
    EXPECT_FALSE(r.metrics.diverged) << r.label;
    EXPECT_LT(r.metrics.max_error_after_transient, 0.2) << r.label;
    EXPECT_LT(r.metrics.max_abs_u, 150.0) << r.label;  // Fig. 14's axis
  }
}

// Seed 003: a smaller rho gives a smaller steady-state psi error, with and without the FN part.
TEST(Reproduction, Seed003SmallerRhoGivesSmallerError) {
  const Outcome o = reproduce("seed003_gyroscope");
  for (const char* part : {"without FN (54)", "with FN (55)"}) {
    const std::string key = "max |psi - psi_m| on [3, 5] s, rho = ";
    EXPECT_LT(o.value.at(key + "0.1, " + part), o.value.at(key + "0.5, " + part)) << part;
  }
}

// Seed 004: |u| <= u_M for every bound, and the bounded runs still track.
TEST(Reproduction, Seed004BoundsHoldAndTrack) {
  const Outcome o = reproduce("seed004_two_link_robot");
  for (int bound : {150, 100, 50}) {
    const std::string tag = " (u_M = " + std::to_string(bound) + ")";
    EXPECT_LE(o.value.at("max u" + tag), bound);
    EXPECT_GE(o.value.at("min u" + tag), -bound);
    EXPECT_LT(o.value.at("max |e_i| for t >= 5 s" + tag), 1e-2);
  }
  EXPECT_LT(o.value.at("max |e_i| for t >= 5 s (no bound)"), 1e-3);
}

}  // namespace
}  // namespace afc::examples
