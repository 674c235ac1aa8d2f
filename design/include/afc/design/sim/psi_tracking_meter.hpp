// hinf_tracking (seed 003) tracks the reference model's psi_m, not the scenario's reference, so
// its tracking figures come from e = psi - psi_m. This wrapper is the controller as the simulator
// drives it: before each step it measures e against the reference model (which then still holds
// psi_m(t_k)); faults and parameter norms pass through. Used by the seed-003 tuning target and by
// afc-tune configs of the scheme, so both price the same error.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "afc/design/sim/scenario.hpp"
#include "afc/runtime/schemes/hinf_tracking.hpp"

namespace afc::design {

class PsiTrackingMeter {
 public:
  /// `transient`: max |e| is taken from this time on (as Scenario::transient).
  PsiTrackingMeter(runtime::HInfinityTrackingController& controller, double sample_time,
                   double transient)
      : controller_(controller), sample_time_(sample_time), transient_(transient) {}

  void step(const double* x, const double* r, double* u) noexcept {
    const double t = static_cast<double>(samples_) * sample_time_;
    const double e = x[2] - controller_.reference_model()[0];
    ise_ += e * e * sample_time_;
    iae_ += std::abs(e) * sample_time_;
    itae_ += t * std::abs(e) * sample_time_;
    if (t >= transient_)
      after_transient_ = std::max(after_transient_, std::abs(e));
    if (record_every_ > 0 && samples_ % record_every_ == 0)
      recorded_.push_back(e);
    ++samples_;
    controller_.step(x, r, u);
  }
  /// Keep e of every k-th sample (0: none), e.g. at the rows of the simulator's trace
  /// (SimulationOptions::trace_every).
  void record_every(long k) { record_every_ = k; }
  /// e = psi - psi_m at samples 0, k, 2k, ... of record_every(k).
  const std::vector<double>& recorded_errors() const { return recorded_; }

  std::uint32_t faults() const { return controller_.faults(); }
  Eigen::Index parameter_block_count() const { return controller_.parameter_block_count(); }
  double consequent_norm(Eigen::Index k) const { return controller_.consequent_norm(k); }

  /// Replaces the tracking figures of `m` (a finished simulation's) by those of psi - psi_m.
  void write_to(Metrics& m) const {
    m.ise = ise_;
    m.iae = iae_;
    m.itae = itae_;
    m.max_error_after_transient = after_transient_;
    m.rms_error = m.simulated_time > 0.0 ? std::sqrt(ise_ / m.simulated_time) : 0.0;
  }

 private:
  runtime::HInfinityTrackingController& controller_;
  double sample_time_, transient_;
  long samples_ = 0;
  long record_every_ = 0;
  std::vector<double> recorded_;
  double ise_ = 0.0, iae_ = 0.0, itae_ = 0.0, after_transient_ = 0.0;
};

}  // namespace afc::design
