// Fault flags reported by every runtime controller after step().
#pragma once

#include <cmath>
#include <cstdint>

namespace afc::runtime {

/// Bits of Controller::faults(). step() never throws; instead it reports here. The flags describe
/// the last step only and are cleared by the next step whose inputs are valid.
enum FaultFlag : std::uint32_t {
  kFaultNone = 0,
  /// A measurement or reference was NaN, infinite or larger in magnitude than
  /// kInputMagnitudeLimit. The controller held its previous output and skipped adaptation and
  /// observer updates for this step, so one bad sample leaves no trace in its state.
  kFaultNonFiniteInput = 1u << 0,
  /// The computed output or the adaptive update was not finite (e.g. an overflow). The previous
  /// output was held and the update discarded, so the adaptive state stays finite.
  kFaultNonFiniteOutput = 1u << 1,
  /// The output was clipped to the configured output limit.
  kFaultOutputSaturated = 1u << 2,
  /// b_hat was below its floor and the floor was used in the division.
  kFaultGainFloorActive = 1u << 3,
};

/// Measurements and references beyond this magnitude are treated like NaN: no physical signal in
/// SI units is that large, and admitting it would let one corrupted sample overflow the adaptive
/// state (e.g. an observer driven by 1e300) so that the controller could never recover.
inline constexpr double kInputMagnitudeLimit = 1e9;

/// True for a finite value within kInputMagnitudeLimit.
template <typename Scalar>
bool valid_input(const Scalar& v) noexcept {
  using std::abs;
  using std::isfinite;
  return isfinite(v) && !(abs(v) > Scalar(kInputMagnitudeLimit));
}

}  // namespace afc::runtime
