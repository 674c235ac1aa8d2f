// Soak (ctest label `soak`, docs/reliability.md): every projection-based scheme runs 10^7 control
// steps on an adversarial bounded input sequence and, after every step, its adaptive parameters
// stay inside the set the projection promises and everything it computes stays finite:
//   gp_robust_fnn     generalized projection + clip: ||theta_k|| <= zeta m_k for every block k;
//   hybrid_petri_fnn  improved projection (recommended mode) + clip: every column of theta_f,
//                     theta_g, theta_D inside zeta m of its band;
//   observer_it2_fnn  box projection: f weights in [-W, W], g weights in [g_min, g_max], the
//                     type-reduction weights q in [0, 1].
// No plant: the measurements and references are the disturbance, designed to push the
// adaptation outward (long stretches of large errors of one sign that drive the parameters onto
// the boundary, then sign flips, random signs, chaos, corners and sweeps that move them along
// it). AFC_SOAK_STEPS overrides the number of steps (e.g. 100000 for a quick local run).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "afc/examples/paper_parameters.hpp"
#include "afc/runtime/faults.hpp"

namespace afc::runtime {

// observer_it2_fnn exposes only the norms of its parameter blocks, but its projection is a box on
// each entry. This reads the private channel list without changing the runtime: naming a private
// member in an explicit instantiation is allowed ([temp.spec.general]/6), and the friend defined
// there returns it. Replace with an accessor once the controller offers one.
template <auto Member>
struct ObserverChannelsAccess {
  friend auto& observer_channels(ObserverIt2FnnController<double>& c) { return c.*Member; }
};
auto& observer_channels(ObserverIt2FnnController<double>& c);
template struct ObserverChannelsAccess<&ObserverIt2FnnController<double>::channels_>;

}  // namespace afc::runtime

namespace afc::soak {
namespace {

using runtime::ObserverIt2FnnController;

// Relative slack allowed above zeta m: clip_to_ball guarantees the bound exactly as computed, and
// norm() may round a few ulps differently from the squaredNorm the clip tested.
constexpr double kNormSlack = 1e-12;
// "On the boundary": within this fraction of the bound (or of a box limit's scale).
constexpr double kBoundaryFraction = 1e-3;

std::uint64_t soak_steps() {
  if (const char* s = std::getenv("AFC_SOAK_STEPS"))
    return std::strtoull(s, nullptr, 10);
  return 10'000'000;
}

// splitmix64: a fast, well-mixed, reproducible generator.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double symmetric() { return 2.0 * uniform() - 1.0; }                        // [-1, 1)
  double sign() { return (next() >> 63) ? 1.0 : -1.0; }

 private:
  std::uint64_t state_;
};

/// Measurements x (channels x order) and references r (channels x (order + 1)) for one step, all
/// bounded by kMaxAmplitude. The sequence is a chain of segments of log-uniform length (1 to
/// 3 10^4 steps) and log-uniform amplitude (0.01 to kMaxAmplitude), each of one regime.
class AdversarialInputs {
 public:
  static constexpr double kMaxAmplitude = 300.0;

  AdversarialInputs(int channels, int order, std::uint64_t seed)
      : nx_(channels * order),
        nr_(channels * (order + 1)),
        random_(seed),
        cx_(static_cast<std::size_t>(nx_)),
        cr_(static_cast<std::size_t>(nr_)),
        chaos_(static_cast<std::size_t>(nx_ + nr_)) {
    for (auto& c : chaos_)
      c = 0.1 + 0.8 * random_.uniform();
  }

  void next(double* x, double* r) {
    if (remaining_ == 0)
      start_segment();
    --remaining_;
    ++t_;
    const double a = amplitude_;
    switch (regime_) {
      case kPersistent:  // constant large error: drives the parameters outward along one w
        for (int i = 0; i < nx_; ++i)
          x[i] = cx_[static_cast<std::size_t>(i)];
        for (int i = 0; i < nr_; ++i)
          r[i] = cr_[static_cast<std::size_t>(i)];
        break;
      case kAlternating:  // the same error with its sign flipped every step
        flip_ = -flip_;
        for (int i = 0; i < nx_; ++i)
          x[i] = flip_ * cx_[static_cast<std::size_t>(i)];
        for (int i = 0; i < nr_; ++i)
          r[i] = -flip_ * cr_[static_cast<std::size_t>(i)];
        break;
      case kRandomSign:  // full amplitude, random sign per entry and step
        for (int i = 0; i < nx_; ++i)
          x[i] = a * random_.sign();
        for (int i = 0; i < nr_; ++i)
          r[i] = a * random_.sign();
        break;
      case kUniform:
        for (int i = 0; i < nx_; ++i)
          x[i] = a * random_.symmetric();
        for (int i = 0; i < nr_; ++i)
          r[i] = a * random_.symmetric();
        break;
      case kChaotic:  // logistic map at r = 3.99, per entry
        for (int i = 0; i < nx_ + nr_; ++i) {
          double& c = chaos_[static_cast<std::size_t>(i)];
          c = 3.99 * c * (1.0 - c);
          if (!(c > 1e-12 && c < 1.0 - 1e-12))  // leave the fixed points and rounding traps
            c = 0.1 + 0.8 * random_.uniform();
          (i < nx_ ? x[i] : r[i - nx_]) = a * (2.0 * c - 1.0);
        }
        break;
      case kSweep:
      case kRegimes: {  // slow sinusoids: move the operating point across the rule grid
        const double phase = omega_ * static_cast<double>(t_);
        for (int i = 0; i < nx_; ++i)
          x[i] = a * std::sin(phase + 0.7 * i);
        for (int i = 0; i < nr_; ++i)
          r[i] = -a * std::cos(1.3 * phase + 0.4 * i);
        break;
      }
    }
  }

 private:
  enum Regime { kPersistent, kAlternating, kRandomSign, kUniform, kChaotic, kSweep, kRegimes };

  void start_segment() {
    regime_ = static_cast<Regime>(random_.next() % kRegimes);
    remaining_ = static_cast<std::uint64_t>(std::pow(10.0, 4.5 * random_.uniform())) + 1;
    amplitude_ = kMaxAmplitude * std::pow(10.0, -4.5 * random_.uniform());
    // Persistent and alternating errors at the segment's amplitude, of random sign per entry,
    // with the references opposing the measurements so that the error is as large as possible.
    for (auto& c : cx_)
      c = amplitude_ * random_.sign() * (0.5 + 0.5 * random_.uniform());
    for (std::size_t i = 0; i < cr_.size(); ++i)
      cr_[i] = (i < cx_.size() ? -cx_[i] : amplitude_ * random_.sign());
    omega_ = 1e-4 * std::pow(10.0, 3.0 * random_.uniform());
  }

  int nx_, nr_;
  Random random_;
  std::vector<double> cx_, cr_, chaos_;
  Regime regime_ = kPersistent;
  std::uint64_t remaining_ = 0, t_ = 0;
  double amplitude_ = 1.0, flip_ = 1.0, omega_ = 1e-3;
};

/// What a soak found. `violation` is empty when every check held at every step.
struct SoakReport {
  std::uint64_t steps = 0;
  std::string violation;
  double largest_ratio = 0.0;            ///< max over steps and blocks of ||theta|| / bound
  std::uint64_t boundary_steps = 0;      ///< steps with some parameter on its boundary
  std::uint64_t held_steps = 0;          ///< steps that held the output (a fault flag)
  std::uint64_t saturated_or_floor = 0;  ///< steps with the gain floor or saturation active
  double seconds = 0.0;
};

template <typename Harness>
SoakReport soak(Harness& h, std::uint64_t steps, std::uint64_t seed) {
  AdversarialInputs inputs(h.channels(), h.order(), seed);
  std::vector<double> x(static_cast<std::size_t>(h.channels() * h.order()));
  std::vector<double> r(static_cast<std::size_t>(h.channels() * (h.order() + 1)));
  std::vector<double> u(static_cast<std::size_t>(h.channels()));
  SoakReport report;
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < steps; ++k) {
    inputs.next(x.data(), r.data());
    h.step(x.data(), r.data(), u.data());
    report.steps = k + 1;
    for (double v : u) {
      if (!std::isfinite(v)) {
        report.violation = "step " + std::to_string(k) + ": non-finite output";
        break;
      }
    }
    bool on_boundary = false;
    if (report.violation.empty())
      report.violation = h.check(report.largest_ratio, on_boundary);
    if (!report.violation.empty()) {
      report.violation = "step " + std::to_string(k) + ": " + report.violation;
      break;
    }
    report.boundary_steps += on_boundary;
    const std::uint32_t faults = h.faults();
    report.held_steps +=
        (faults & (runtime::kFaultNonFiniteInput | runtime::kFaultNonFiniteOutput)) != 0;
    report.saturated_or_floor +=
        (faults & (runtime::kFaultGainFloorActive | runtime::kFaultOutputSaturated)) != 0;
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

void print(const char* scheme, const SoakReport& r) {
  std::printf(
      "[ soak     ] %s: %llu steps in %.2f s, largest ||theta|| / bound %.15g, on the boundary in "
      "%llu steps, %llu held, %llu with the gain floor or saturation\n",
      scheme, static_cast<unsigned long long>(r.steps), r.seconds, r.largest_ratio,
      static_cast<unsigned long long>(r.boundary_steps),
      static_cast<unsigned long long>(r.held_steps),
      static_cast<unsigned long long>(r.saturated_or_floor));
}

// The check of one ball constraint: a violation message, or "" (updates the statistics).
std::string check_ball(double norm, double bound, const char* what, Eigen::Index k,
                       double& largest_ratio, bool& on_boundary) {
  const double ratio = norm / bound;
  if (!(ratio <= 1.0 + kNormSlack)) {  // also catches NaN
    std::ostringstream s;
    s.precision(17);
    s << what << " block " << k << ": ||theta|| = " << norm << " > zeta m = " << bound;
    return s.str();
  }
  largest_ratio = std::max(largest_ratio, ratio);
  on_boundary = on_boundary || ratio >= 1.0 - kBoundaryFraction;
  return {};
}

std::string check_finite(const Eigen::VectorXd& v, const char* what) {
  return v.allFinite() ? std::string() : std::string(what) + " is not finite";
}

// --- gp_robust_fnn ------------------------------------------------------------------------------

class GpHarness {
 public:
  explicit GpHarness(const runtime::GpRobustFnnParams& p) : p_(p), c_(p) {}
  int channels() const { return 1; }
  int order() const { return p_.order; }
  void step(const double* x, const double* r, double* u) { u[0] = c_.step(x, r); }
  std::uint32_t faults() const { return c_.faults(); }
  std::string check(double& largest_ratio, bool& on_boundary) const {
    for (Eigen::Index k = 0; k < c_.parameter_block_count(); ++k) {
      std::string v = check_ball(c_.consequent_norm(k), p_.zeta * p_.radii[k], "theta", k,
                                 largest_ratio, on_boundary);
      if (!v.empty())
        return v;
    }
    return {};
  }

 private:
  runtime::GpRobustFnnParams p_;
  runtime::GpRobustFnnController<double> c_;
};

// --- hybrid_petri_fnn ---------------------------------------------------------------------------

class HybridHarness {
 public:
  explicit HybridHarness(const runtime::HybridPetriFnnParams& p) : p_(p), c_(p) {}
  int channels() const { return p_.outputs; }
  int order() const { return p_.order; }
  void step(const double* x, const double* r, double* u) { c_.step(x, r, u); }
  std::uint32_t faults() const { return c_.faults(); }
  std::string check(double& largest_ratio, bool& on_boundary) const {
    const Eigen::Index np = p_.outputs;
    for (Eigen::Index k = 0; k < c_.parameter_block_count(); ++k) {
      const bool f = k < np, g = !f && k < np + np * np;
      const runtime::ProjectionBand& band = f ? p_.band_f : (g ? p_.band_g : p_.band_d);
      std::string v =
          check_ball(c_.consequent_norm(k), band.zeta * band.radius,
                     f ? "theta_f" : (g ? "theta_g" : "theta_D"), k, largest_ratio, on_boundary);
      if (!v.empty())
        return v;
    }
    for (int i = 0; i < p_.outputs; ++i) {
      if (!c_.error_estimate(i).allFinite())
        return "observer estimate " + std::to_string(i) + " is not finite";
    }
    return {};
  }

 private:
  runtime::HybridPetriFnnParams p_;
  runtime::HybridPetriFnnController<double> c_;
};

// --- observer_it2_fnn ---------------------------------------------------------------------------

class ObserverHarness {
 public:
  explicit ObserverHarness(const runtime::ObserverIt2FnnParams& p) : p_(p), c_(p) {}
  int channels() const { return p_.subsystems; }
  int order() const { return p_.order; }
  void step(const double* x, const double* r, double* u) { c_.step(x, r, u); }
  std::uint32_t faults() const { return c_.faults(); }
  std::string check(double& largest_ratio, bool& on_boundary) {
    auto& channels = runtime::observer_channels(c_);
    for (std::size_t i = 0; i < channels.size(); ++i) {
      const auto& ch = channels[i];
      std::string v = check_box(ch.theta_f, -p_.weight_f_limit, p_.weight_f_limit, "theta_f",
                                largest_ratio, on_boundary);
      if (v.empty() && !p_.channels[i].g_sets.empty()) {
        v = check_box(ch.theta_g, p_.weight_g_min, p_.weight_g_max, "theta_g", largest_ratio,
                      on_boundary);
      }
      if (v.empty())
        v = check_finite(c_.error_estimate(static_cast<int>(i)), "the observer estimate");
      const auto& b = c_.bound_estimates(static_cast<int>(i));
      if (v.empty() && !(std::isfinite(b.e_f) && std::isfinite(b.e_g) && std::isfinite(b.d)))
        v = "a compensator bound estimate is not finite";
      if (!v.empty())
        return "subsystem " + std::to_string(i) + ": " + v;
    }
    return {};
  }

 private:
  // Weights (all but the last two entries) in [lower, upper], q_r and q_l in [0, 1]. The ratio
  // reported is the weight's distance from the box centre over the half-width.
  static std::string check_box(const Eigen::VectorXd& theta, double lower, double upper,
                               const char* what, double& largest_ratio, bool& on_boundary) {
    const Eigen::Index m = theta.size() - 2;
    const double centre = 0.5 * (lower + upper), half = 0.5 * (upper - lower);
    for (Eigen::Index k = 0; k < theta.size(); ++k) {
      const bool weight = k < m;
      const double lo = weight ? lower : 0.0, hi = weight ? upper : 1.0;
      if (!(theta[k] >= lo && theta[k] <= hi)) {  // also catches NaN
        std::ostringstream s;
        s.precision(17);
        s << what << (weight ? " weight [" : " q entry [") << k << "]";
        if (std::isnan(theta[k]))
          s << " is NaN";
        else
          s << " = " << theta[k] << " outside [" << lo << ", " << hi << "]";
        return s.str();
      }
      if (weight && half > 0.0) {
        largest_ratio = std::max(largest_ratio, std::abs(theta[k] - centre) / half);
        on_boundary = on_boundary || theta[k] <= lo + kBoundaryFraction * half ||
                      theta[k] >= hi - kBoundaryFraction * half;
      }
    }
    return {};
  }

  runtime::ObserverIt2FnnParams p_;
  ObserverIt2FnnController<double> c_;
};

// --- The soaks ----------------------------------------------------------------------------------

// Every soak must reach its boundary often: otherwise the inputs were not adversarial enough to
// test the projection at all.
void expect_sound(const char* scheme, const SoakReport& r, std::uint64_t steps) {
  print(scheme, r);
  EXPECT_EQ(r.violation, "") << scheme;
  EXPECT_EQ(r.steps, steps) << scheme;
  EXPECT_GT(r.largest_ratio, 1.0 - kBoundaryFraction) << scheme << ": the boundary was not reached";
  EXPECT_GT(r.boundary_steps, steps / 100) << scheme << ": the boundary was rarely reached";
  EXPECT_LE(r.held_steps, steps / 100) << scheme << ": the controller mostly held its output";
}

TEST(Soak, GpRobustFnnStaysInsideZetaM) {
  const std::uint64_t steps = soak_steps();
  GpHarness h(examples::seed000_smooth_params());
  expect_sound("gp_robust_fnn", soak(h, steps, 1), steps);
}

TEST(Soak, GpRobustFnnWithZetaOneStaysOnTheSphere) {
  // zeta = 1: the exact gradient projection onto ||theta|| = m (no band at all), the hardest case
  // for the discrete step.
  runtime::GpRobustFnnParams p = examples::seed000_smooth_params();
  p.zeta = 1.0;
  const std::uint64_t steps = soak_steps();
  GpHarness h(p);
  expect_sound("gp_robust_fnn zeta = 1", soak(h, steps, 2), steps);
}

// With b_hat_projection the gain block is projected onto w^T theta >= b_min and must stay inside
// the ball as well (found by this soak: the half-space step used to leave it; fixed by moving to
// the nearest point of the intersection).
TEST(Soak, GpRobustFnnWithGainProjectionStaysInsideZetaM) {
  runtime::GpRobustFnnParams p = examples::seed000_smooth_params();
  p.b_hat_projection = true;
  const std::uint64_t steps = soak_steps();
  GpHarness h(p);
  const SoakReport r = soak(h, steps, 5);
  expect_sound("gp_robust_fnn b_hat_projection", r, steps);
}

TEST(Soak, HybridPetriFnnStaysInsideZetaM) {
  const std::uint64_t steps = soak_steps();
  HybridHarness h(examples::seed002_case1_params(0.3));
  expect_sound("hybrid_petri_fnn", soak(h, steps, 3), steps);
}

TEST(Soak, HybridPetriFnnWithTwoOutputsStaysInsideZetaM) {
  // Case 2 (G = 6 I): 81 rules, theta_g with off-diagonal blocks.
  const std::uint64_t steps = soak_steps();
  HybridHarness h(examples::seed002_case2_params(0.3));
  expect_sound("hybrid_petri_fnn two outputs", soak(h, steps, 6), steps);
}

// With an output limit (the embedded configuration): without one, see
// ObserverIt2FnnWithoutOutputLimitKeepsAdapting.
//
// Found by this soak: SimplifiedIntervalFnn's q gradient was 0/0 = NaN when q_r = 1 (or q_l = 0)
// and the lower firing strengths were subnormal (an input ~17 widths outside the sets), and the
// controller added it to theta unchecked. Fixed twice over: the lower sums count as vanished
// below 1e-100 of the upper ones, and a non-finite regressor now discards the update.
TEST(Soak, ObserverIt2FnnStaysInsideItsBoxes) {
  runtime::ObserverIt2FnnParams p = examples::seed001_example2_params();
  p.output_limit = 1000.0;
  const std::uint64_t steps = soak_steps();
  ObserverHarness h(p);
  const SoakReport r = soak(h, steps, 4);
  expect_sound("observer_it2_fnn", r, steps);
}

TEST(Soak, ObserverIt2FnnWithKnownGStaysInsideItsBox) {
  // Example 1 (p = 1, n = 4, g known): only the f network adapts, slowly (gamma_f = 0.1), so the
  // box is narrowed to [-5, 5] for the soak to reach it.
  runtime::ObserverIt2FnnParams p = examples::seed001_example1_params(true);
  p.output_limit = 1000.0;
  p.weight_f_limit = 5.0;
  const std::uint64_t steps = soak_steps();
  ObserverHarness h(p);
  expect_sound("observer_it2_fnn known g", soak(h, steps, 7), steps);
}

// Found by this soak: without an output limit the compensator term E_g |u_{k-1}| (the loop
// u <-> u_s broken with the previous sample) made |u_k| ~ (E_g / g_hat) |u_{k-1}| grow
// geometrically once E_g > g_hat, until u overflowed and was held for good. afc now limits the E_g
// the compensator uses to half the divisor (a contraction), so the controller keeps adapting.
TEST(Soak, ObserverIt2FnnWithoutOutputLimitKeepsAdapting) {
  const std::uint64_t steps = soak_steps();
  ObserverHarness h(examples::seed001_example2_params());
  expect_sound("observer_it2_fnn no output limit", soak(h, steps, 8), steps);
}

}  // namespace
}  // namespace afc::soak
