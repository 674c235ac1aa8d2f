// Properties every registered scheme and baseline must have: step() performs no heap allocation
// over 1e5 steps, and NaN, infinite or huge measurements and references give a finite output, a
// fault flag, and a controller that recovers as soon as its inputs are valid again.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "afc/examples/paper_parameters.hpp"
#include "afc/runtime/faults.hpp"
#include "afc/runtime/schemes/feedback_linearisation.hpp"
#include "afc/runtime/schemes/hinf_tracking.hpp"
#include "afc/runtime/schemes/pd_control.hpp"
#include "runtime/allocation_counter.hpp"

namespace afc::runtime {
namespace {

/// One scheme behind a uniform call, with a nominal operating point to perturb.
struct SchemeUnderTest {
  std::string name;
  std::vector<double> x, r;
  int inputs = 1;
  std::function<void(const double*, const double*, double*)> step;
  std::function<std::uint32_t()> faults;
};

struct DiagonalModel {
  void drift(const double* x, double* f) const { f[0] = -x[0], f[1] = -x[2]; }
  void input_gain(const double*, double* g) const { g[0] = 2, g[1] = 0.5, g[2] = 0.1, g[3] = 1; }
};

template <typename Scheme>
SchemeUnderTest wrap(std::string name, std::shared_ptr<Scheme> s, std::vector<double> x,
                     std::vector<double> r, int inputs) {
  SchemeUnderTest t;
  t.name = std::move(name);
  t.x = std::move(x);
  t.r = std::move(r);
  t.inputs = inputs;
  t.step = [s](const double* xs, const double* rs, double* u) { s->step(xs, rs, u); };
  t.faults = [s] { return s->faults(); };
  return t;
}

std::vector<SchemeUnderTest> all_schemes() {
  std::vector<SchemeUnderTest> out;
  {
    auto s = std::make_shared<GpRobustFnnController<double>>(examples::seed000_smooth_params());
    SchemeUnderTest t;
    t.name = "gp_robust_fnn";
    t.x = {0.1, 0.0};
    t.r = {0.0, 0.1, 0.0};
    t.step = [s](const double* x, const double* r, double* u) { u[0] = s->step(x, r); };
    t.faults = [s] { return s->faults(); };
    out.push_back(t);
  }
  out.push_back(wrap(
      "mimo_regularised_fuzzy",
      std::make_shared<MimoRegularisedFuzzyController<double>>(examples::seed004_params(150.0)),
      {0.5, 0, 0.25, 0}, {0, 1, 0, 0, 1, 0}, 2));
  out.push_back(
      wrap("observer_it2_fnn",
           std::make_shared<ObserverIt2FnnController<double>>(examples::seed001_example2_params()),
           {0.1, 0, -0.1, 0}, {0, 1, 0, 0, 1, 0}, 2));
  out.push_back(
      wrap("hybrid_petri_fnn",
           std::make_shared<HybridPetriFnnController<double>>(examples::seed002_case1_params(0.3)),
           {0.2, 0}, {0.1, 0.05, -0.1}, 1));
  out.push_back(wrap("hinf_tracking",
                     std::make_shared<HInfinityTrackingController>(HInfinityTrackingParams{}),
                     {0, 0, 0}, {1.0}, 1));
  out.push_back(wrap("feedback_linearisation",
                     std::make_shared<FeedbackLinearisation<DiagonalModel>>(
                         DiagonalModel{}, Eigen::Vector2d(25, 25), Eigen::Vector2d(15, 15)),
                     {0.5, 0, 0.25, 0}, {0, 1, 0, 0, 1, 0}, 2));
  out.push_back(
      wrap("pd_control",
           std::make_shared<PdController<>>(Eigen::Vector2d(50, 50), Eigen::Vector2d(10, 10)),
           {0.5, 0, 0.25, 0}, {0, 1, 0, 0, 1, 0}, 2));
  return out;
}

TEST(AllSchemes, StepDoesNotAllocateOverTenToTheFiveSteps) {
  if (!test::kCountsAllocations)
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  for (SchemeUnderTest& s : all_schemes()) {
    std::vector<double> x = s.x;
    double u[8];
    s.step(x.data(), s.r.data(), u);  // first step outside the count
    const long before = test::allocations();
    for (int i = 0; i < 100000; ++i) {
      x[0] = s.x[0] + 0.05 * std::sin(1e-3 * i);
      s.step(x.data(), s.r.data(), u);
    }
    EXPECT_EQ(test::allocations() - before, 0) << s.name;
  }
  const long before = test::allocations();
  std::vector<double> probe(100, 1.0);  // the counter does see allocations
  EXPECT_GT(test::allocations() - before, 0);
  EXPECT_EQ(probe.size(), 100u);
}

TEST(AllSchemes, InvalidInputsHoldAFiniteOutputRaiseAFlagAndRecover) {
  const double bad[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity(), 1e300, -2e9};
  for (SchemeUnderTest& s : all_schemes()) {
    double u[8], held[8];
    for (int k = 0; k < 50; ++k)
      s.step(s.x.data(), s.r.data(), u);
    ASSERT_EQ(s.faults() & (kFaultNonFiniteInput | kFaultNonFiniteOutput), 0u) << s.name;
    for (int j = 0; j < s.inputs; ++j)
      held[j] = u[j];
    for (double v : bad) {
      for (bool in_reference : {false, true}) {
        std::vector<double> x = s.x, r = s.r;
        (in_reference ? r[0] : x[0]) = v;
        s.step(x.data(), r.data(), u);
        EXPECT_TRUE(s.faults() & kFaultNonFiniteInput) << s.name << " value " << v;
        for (int j = 0; j < s.inputs; ++j)
          EXPECT_EQ(u[j], held[j]) << s.name << " value " << v << " input " << j;
      }
    }
    // Valid again: no flag, finite output, and the same output as a twin that never saw the
    // bad samples (the bad steps left no trace in the adaptive state).
    s.step(s.x.data(), s.r.data(), u);
    EXPECT_EQ(s.faults() & (kFaultNonFiniteInput | kFaultNonFiniteOutput), 0u) << s.name;
    SchemeUnderTest twin;
    for (SchemeUnderTest& t : all_schemes()) {
      if (t.name == s.name)
        twin = t;
    }
    double v[8];
    for (int k = 0; k < 51; ++k)
      twin.step(twin.x.data(), twin.r.data(), v);
    for (int j = 0; j < s.inputs; ++j) {
      EXPECT_TRUE(std::isfinite(u[j])) << s.name;
      EXPECT_EQ(u[j], v[j]) << s.name << " input " << j;
    }
  }
}

// Sensor faults that are not NaN: a sensor frozen at its last value for 10^4 samples while the
// reference keeps moving and then steps by 2 (a large but valid jump). Every scheme keeps a finite
// output, raises no non-finite fault, and returns to its nominal behaviour afterwards (finite
// output on the nominal point again).
TEST(AllSchemes, FrozenSensorsAndReferenceStepsKeepTheOutputFinite) {
  for (SchemeUnderTest& s : all_schemes()) {
    double u[8];
    const std::vector<double> frozen = s.x;
    std::vector<double> r = s.r;
    std::uint32_t worst = 0;
    for (int k = 0; k < 10000; ++k) {
      r = s.r;
      r[0] += 0.1 * std::sin(1e-3 * k) + (k >= 5000 ? 2.0 : 0.0);
      s.step(frozen.data(), r.data(), u);
      worst |= s.faults();
      for (int j = 0; j < s.inputs; ++j)
        ASSERT_TRUE(std::isfinite(u[j])) << s.name << " step " << k;
    }
    EXPECT_EQ(worst & (kFaultNonFiniteInput | kFaultNonFiniteOutput), 0u) << s.name;
    for (int k = 0; k < 100; ++k)
      s.step(s.x.data(), s.r.data(), u);
    for (int j = 0; j < s.inputs; ++j)
      EXPECT_TRUE(std::isfinite(u[j])) << s.name;
  }
}

// Huge but valid inputs (1e8): the output limit of the output-feedback schemes still holds.
TEST(AllSchemes, OutputLimitHoldsForExtremeValidInputs) {
  auto p1 = examples::seed001_example2_params();
  p1.output_limit = 50.0;
  ObserverIt2FnnController<double> seed001(p1);
  auto p2 = examples::seed002_case1_params(0.3);
  p2.output_limit = 50.0;
  HybridPetriFnnController<double> seed002(p2);
  double u[2];
  for (double v : {1e8, -1e8, 3.0, -7.0}) {
    const double x1[4] = {v, 0, -v, 0}, r1[6] = {0, 1, 0, 0, 1, 0};
    seed001.step(x1, r1, u);
    EXPECT_LE(std::abs(u[0]), 50.0);
    EXPECT_LE(std::abs(u[1]), 50.0);
    const double x2[2] = {v, 0}, r2[3] = {0.1, 0.05, -0.1};
    seed002.step(x2, r2, u);
    EXPECT_LE(std::abs(u[0]), 50.0);
    EXPECT_TRUE(std::isfinite(u[0]));
  }
}

}  // namespace
}  // namespace afc::runtime
