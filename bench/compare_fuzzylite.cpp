// Zero-order Takagi-Sugeno inference, afc's GridBasis against fuzzylite 6 (libfuzzylite-dev), on
// matched systems: Gaussian memberships exp(-(x - c)^2 / (2 s^2)), product conjunction, weighted
// average over the full rule grid, one constant consequent per rule. Three systems: 2 inputs x 3
// sets (9 rules), 4 inputs x 5 sets (625 rules) and 2 inputs x 25 sets (the same 625 rules over
// half the inputs). The program first checks that both give the same output (max |afc -
// fuzzylite| <= 1e-12 relative to the largest consequent, over random points; exits 1 otherwise),
// then times one evaluation (inputs in, output out) of each, on random points and on a smooth
// trajectory, and prints ns per evaluation, ns per rule, the growth with the rule count and, last,
// the line "fuzzylite/afc time ratio: X" for the small system on random points.
// docs/performance.md keeps the numbers.
#include <fl/Engine.h>
#include <fl/activation/General.h>
#include <fl/defuzzifier/WeightedAverage.h>
#include <fl/fuzzylite.h>
#include <fl/norm/t/AlgebraicProduct.h>
#include <fl/rule/Rule.h>
#include <fl/rule/RuleBlock.h>
#include <fl/term/Constant.h>
#include <fl/term/Gaussian.h>
#include <fl/variable/InputVariable.h>
#include <fl/variable/OutputVariable.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/runtime/membership/gaussian.hpp"
#include "afc/runtime/rules/grid_basis.hpp"

namespace {

using afc::runtime::GaussianForm;
using afc::runtime::GridBasis;
using afc::runtime::InputPartition;

constexpr double kTolerance = 1e-12;  // on |afc - fuzzylite| / max_i |theta_i|
constexpr std::size_t kCheckPoints = 1000;
constexpr std::size_t kTimingPoints = 1024;  // a power of two, cycled through while timing
constexpr int kTrials = 15;                  // the minimum over these is reported
constexpr double kTrialSeconds = 0.03;       // each trial runs at least this long

// One zero-order T-S system: the partitions of the inputs and one constant per grid rule (first
// input varying slowest, GridBasis's order).
struct System {
  std::string label;
  std::vector<InputPartition> partitions;
  std::vector<double> theta;
  double lower = -1.0;  // inputs are drawn uniformly from [lower, upper]
  double upper = 1.0;

  std::size_t inputs() const { return partitions.size(); }
  std::size_t rules() const { return theta.size(); }
};

// M sets per input, centres evenly spread over [-1, 1], widths about the spacing; consequents
// uniform in [-2, 2]. Inputs reach a little beyond the outer centres. `jittered`: centres moved
// by up to 15 % of the spacing and widths drawn per set; otherwise a uniform grid with one width,
// the layout afc's design layer builds (the `grid` entries of a config) and the papers use.
System make_system(const std::string& label, std::size_t inputs, std::size_t sets,
                   std::mt19937_64& rng, bool jittered = true) {
  System s;
  s.label = label;
  const double spacing = 2.0 / static_cast<double>(sets - 1);
  std::uniform_real_distribution<double> jitter(-0.15 * spacing, 0.15 * spacing);
  std::uniform_real_distribution<double> width(0.35 * spacing, 0.9 * spacing);
  std::size_t rules = 1;
  for (std::size_t j = 0; j < inputs; ++j) {
    InputPartition p;
    for (std::size_t k = 0; k < sets; ++k) {
      p.centres.push_back(-1.0 + spacing * static_cast<double>(k) + (jittered ? jitter(rng) : 0.0));
      p.widths.push_back(jittered ? width(rng) : 0.6 * spacing);
    }
    s.partitions.push_back(p);
    rules *= sets;
  }
  std::uniform_real_distribution<double> consequent(-2.0, 2.0);
  for (std::size_t i = 0; i < rules; ++i)
    s.theta.push_back(consequent(rng));
  s.lower = -1.2;
  s.upper = 1.2;
  return s;
}

// afc: w = GridBasis::evaluate(z), y = sum_i w_i theta_i.
class AfcSystem {
 public:
  explicit AfcSystem(const System& s)
      : basis_(s.partitions, GaussianForm::kHalfExponent),
        theta_(s.theta),
        w_(s.theta.size(), 0.0) {}

  double evaluate(const double* z) {
    basis_.evaluate(z, w_.data());
    double y = 0.0;
    for (std::size_t i = 0; i < theta_.size(); ++i)
      y += w_[i] * theta_[i];
    return y;
  }

 private:
  GridBasis<double> basis_;
  std::vector<double> theta_;
  std::vector<double> w_;
};

// fuzzylite: an Engine built term by term. Inputs x1..xN with Gaussian terms t0..t(M-1), output y
// with one Constant term c<i> per rule, WeightedAverage (Takagi-Sugeno) without aggregation, rule
// block with AlgebraicProduct conjunction, no implication (a T-S output ignores it) and General
// activation, rules "if x1 is t<i1> and x2 is t<i2> ... then y is c<i>".
class FuzzyliteSystem {
 public:
  explicit FuzzyliteSystem(const System& s) : engine_(new fl::Engine("compare")) {
    for (std::size_t j = 0; j < s.inputs(); ++j) {
      auto* input = new fl::InputVariable("x" + std::to_string(j + 1));
      input->setRange(-fl::inf, fl::inf);
      input->setLockValueInRange(false);
      const InputPartition& p = s.partitions[j];
      for (std::size_t k = 0; k < p.centres.size(); ++k)
        input->addTerm(new fl::Gaussian("t" + std::to_string(k), p.centres[k], p.widths[k]));
      engine_->addInputVariable(input);
      inputs_.push_back(input);
    }
    output_ = new fl::OutputVariable("y");
    // Nothing may replace or clip the defuzzified value: no range lock, no previous-value lock,
    // and a NaN default so that an empty rule activation shows up as a failed comparison.
    output_->setRange(-fl::inf, fl::inf);
    output_->setLockValueInRange(false);
    output_->setLockPreviousValue(false);
    output_->setDefaultValue(fl::nan);
    output_->setAggregation(fl::null);
    output_->setDefuzzifier(new fl::WeightedAverage(fl::WeightedDefuzzifier::TakagiSugeno));
    for (std::size_t i = 0; i < s.rules(); ++i)
      output_->addTerm(new fl::Constant("c" + std::to_string(i), s.theta[i]));
    engine_->addOutputVariable(output_);

    auto* block = new fl::RuleBlock("rules");
    block->setConjunction(new fl::AlgebraicProduct);
    block->setDisjunction(fl::null);
    block->setImplication(fl::null);
    block->setActivation(new fl::General);
    engine_->addRuleBlock(block);
    std::vector<std::size_t> index(s.inputs(), 0);  // grid index, last input fastest
    for (std::size_t i = 0; i < s.rules(); ++i) {
      std::string text = "if";
      for (std::size_t j = 0; j < s.inputs(); ++j) {
        text +=
            (j == 0 ? " x" : " and x") + std::to_string(j + 1) + " is t" + std::to_string(index[j]);
      }
      text += " then y is c" + std::to_string(i);
      block->addRule(fl::Rule::parse(text, engine_.get()));
      for (std::size_t j = s.inputs(); j-- > 0;) {
        if (++index[j] < s.partitions[j].centres.size())
          break;
        index[j] = 0;
      }
    }
    std::string status;
    if (!engine_->isReady(&status))
      throw std::runtime_error("fuzzylite engine not ready: " + status);
  }

  double evaluate(const double* z) {
    for (std::size_t j = 0; j < inputs_.size(); ++j)
      inputs_[j]->setValue(z[j]);
    engine_->process();
    return output_->getValue();
  }

 private:
  std::unique_ptr<fl::Engine> engine_;
  std::vector<fl::InputVariable*> inputs_;  // owned by engine_
  fl::OutputVariable* output_ = nullptr;    // owned by engine_
};

std::vector<double> random_points(const System& s, std::size_t count, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(s.lower, s.upper);
  std::vector<double> z(count * s.inputs());
  for (double& v : z)
    v = u(rng);
  return z;
}

// A smooth closed path through the input box, sampled at kTimingPoints points: input j follows
// sin(2 pi k_j p / kTimingPoints + phase_j) at point p, with distinct small integers k_j, so
// consecutive points are close (as the states of a sampled control loop are) and the path wraps
// around without a jump.
std::vector<double> trajectory_points(const System& s) {
  const double pi = 3.14159265358979323846;
  const double mid = 0.5 * (s.lower + s.upper), half = 0.5 * (s.upper - s.lower);
  const int frequency[] = {1, 2, 3, 5, 7, 11, 13, 17};
  std::vector<double> z(kTimingPoints * s.inputs());
  for (std::size_t p = 0; p < kTimingPoints; ++p) {
    for (std::size_t j = 0; j < s.inputs(); ++j) {
      const double t = static_cast<double>(p) / static_cast<double>(kTimingPoints);
      z[p * s.inputs() + j] =
          mid + half * std::sin(2.0 * pi * frequency[j % 8] * t + 0.7 * static_cast<double>(j));
    }
  }
  return z;
}

double output_scale(const System& s) {
  double scale = 0.0;
  for (double t : s.theta)
    scale = std::max(scale, std::abs(t));
  return scale;
}

// max |afc - fuzzylite| / max|theta| over the points (NaN or infinity if either is not finite).
template <typename Afc, typename Fl>
double max_relative_difference(Afc& afc, Fl& fuzzy, const System& s, const std::vector<double>& z) {
  const double scale = output_scale(s);
  double worst = 0.0;
  for (std::size_t p = 0; p < z.size() / s.inputs(); ++p) {
    const double* x = z.data() + p * s.inputs();
    const double a = afc.evaluate(x);
    const double f = fuzzy.evaluate(x);
    const double d = std::abs(a - f) / scale;
    if (!std::isfinite(d))
      return std::numeric_limits<double>::infinity();
    worst = std::max(worst, d);
  }
  return worst;
}

volatile double g_sink = 0.0;

// Times a batch of evaluations: `reps` calls, cycling through the points. Every output is summed
// into a volatile sink so that no evaluation can be dropped, and the inputs change from call to
// call.
template <typename F>
double batch_seconds(F& f, const std::vector<double>& z, std::size_t inputs, std::size_t reps) {
  using clock = std::chrono::steady_clock;
  const std::size_t points = z.size() / inputs;  // a power of two
  double acc = 0.0;
  const auto start = clock::now();
  for (std::size_t r = 0; r < reps; ++r)
    acc += f.evaluate(z.data() + (r & (points - 1)) * inputs);
  const auto stop = clock::now();
  g_sink = g_sink + acc;
  return std::chrono::duration<double>(stop - start).count();
}

// The repetition count is doubled until one batch lasts kTrialSeconds.
template <typename F>
std::size_t calibrate(F& f, const std::vector<double>& z, std::size_t inputs) {
  std::size_t reps = 16;
  while (batch_seconds(f, z, inputs, reps) < kTrialSeconds)
    reps *= 2;
  return reps;
}

struct Timing {
  double afc_ns = 0.0;
  double fl_ns = 0.0;
};

// Nanoseconds per evaluation for both: kTrials rounds, each one batch of afc then one of
// fuzzylite (interleaved, so that a slow spell of the machine hits both alike), minimum per side.
Timing time_both(AfcSystem& afc, FuzzyliteSystem& fuzzy, const std::vector<double>& z,
                 std::size_t inputs) {
  const std::size_t afc_reps = calibrate(afc, z, inputs);
  const std::size_t fl_reps = calibrate(fuzzy, z, inputs);
  double afc_best = std::numeric_limits<double>::infinity();
  double fl_best = std::numeric_limits<double>::infinity();
  for (int t = 0; t < kTrials; ++t) {
    afc_best = std::min(afc_best, batch_seconds(afc, z, inputs, afc_reps));
    fl_best = std::min(fl_best, batch_seconds(fuzzy, z, inputs, fl_reps));
  }
  Timing result;
  result.afc_ns = afc_best / static_cast<double>(afc_reps) * 1e9;
  result.fl_ns = fl_best / static_cast<double>(fl_reps) * 1e9;
  return result;
}

}  // namespace

int main() {
  try {
    std::mt19937_64 rng(20240607);
    std::vector<System> systems;
    systems.push_back(make_system("2 inputs x 3 sets", 2, 3, rng));
    systems.push_back(make_system("4 inputs x 5 sets", 4, 5, rng));
    // The same 625 rules over 2 inputs: separates the cost per rule from the cost per input.
    systems.push_back(make_system("2 inputs x 25 sets", 2, 25, rng));
    systems.push_back(make_system("2 x 3 uniform grid", 2, 3, rng, false));
    systems.push_back(make_system("4 x 5 uniform grid", 4, 5, rng, false));

    // fuzzylite skips a rule whose activation degree is not greater than 0 by more than its
    // macheps (default 1e-6): Rule::trigger uses Op::isGt(degree, 0). The exact weighted average
    // needs every rule, so macheps is set to 0 (isGt(a, 0) is then a > 0). The check also reports
    // the difference with the default, which is what an unmodified fuzzylite engine computes.
    const double default_macheps = fl::fuzzylite::macheps();

    bool ok = true;
    std::printf("accuracy: max |afc - fuzzylite| / max|theta| over %zu random points\n",
                kCheckPoints);
    for (const System& s : systems) {
      AfcSystem afc(s);
      FuzzyliteSystem fuzzy(s);
      const std::vector<double> z = random_points(s, kCheckPoints, rng);
      fl::fuzzylite::setMachEps(default_macheps);
      const double with_default = max_relative_difference(afc, fuzzy, s, z);
      fl::fuzzylite::setMachEps(0.0);
      const double exact = max_relative_difference(afc, fuzzy, s, z);
      const bool pass = exact <= kTolerance;
      ok = ok && pass;
      std::printf("  %-18s %4zu rules  %.3e (%s; with fuzzylite's default macheps %.0e: %.3e)\n",
                  s.label.c_str(), s.rules(), exact, pass ? "ok" : "FAIL", default_macheps,
                  with_default);
    }
    if (!ok) {
      std::printf("accuracy check failed (tolerance %.0e)\n", kTolerance);
      return 1;
    }

    // Timing on random points (the headline figures) and on a smooth trajectory.
    std::vector<Timing> timings;
    for (int mode = 0; mode < 2; ++mode) {
      std::printf(
          "time per evaluation, %s (inputs in, output out; min of %d trials of >= %.0f ms)\n",
          mode == 0 ? "random points" : "smooth trajectory", kTrials, kTrialSeconds * 1e3);
      std::printf("  %-18s %6s %10s %10s %9s %9s %7s\n", "system", "rules", "afc ns", "fl ns",
                  "afc ns/r", "fl ns/r", "fl/afc");
      for (const System& s : systems) {
        AfcSystem afc(s);
        FuzzyliteSystem fuzzy(s);
        const std::vector<double> z =
            mode == 0 ? random_points(s, kTimingPoints, rng) : trajectory_points(s);
        const Timing t = time_both(afc, fuzzy, z, s.inputs());
        if (mode == 0)
          timings.push_back(t);
        const double rules = static_cast<double>(s.rules());
        std::printf("  %-18s %6zu %10.1f %10.1f %9.2f %9.2f %7.1f\n", s.label.c_str(), s.rules(),
                    t.afc_ns, t.fl_ns, t.afc_ns / rules, t.fl_ns / rules, t.fl_ns / t.afc_ns);
      }
    }

    // Growth from the small to the large system, against the growth of the rule count and of
    // rules x inputs (the number of antecedent propositions fuzzylite evaluates); then the same
    // rule count with half the inputs.
    auto growth = [&](std::size_t from, std::size_t to) {
      const System& a = systems[from];
      const System& b = systems[to];
      std::printf(
          "scaling (random points) %s -> %s: afc x%.2f, fuzzylite x%.2f (rules x%.2f, rules x "
          "inputs x%.2f)\n",
          a.label.c_str(), b.label.c_str(), timings[to].afc_ns / timings[from].afc_ns,
          timings[to].fl_ns / timings[from].fl_ns,
          static_cast<double>(b.rules()) / static_cast<double>(a.rules()),
          static_cast<double>(b.rules() * b.inputs()) /
              static_cast<double>(a.rules() * a.inputs()));
    };
    growth(0, 1);
    growth(2, 1);
    growth(3, 4);
    std::printf("fuzzylite/afc time ratio: %.1f\n", timings[0].fl_ns / timings[0].afc_ns);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compare_fuzzylite: %s\n", e.what());
    return 2;
  }
}
