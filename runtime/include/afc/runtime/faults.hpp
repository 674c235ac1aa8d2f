// Fault flags reported by every runtime controller after step().
#pragma once

#include <cstdint>

namespace afc::runtime {

/// Bits of Controller::faults(). step() never throws; instead it reports here. The flags describe
/// the last step only and are cleared by the next step whose inputs are valid.
enum FaultFlag : std::uint32_t {
  kFaultNone = 0,
  /// A measurement or reference was NaN or infinite. The controller held its previous output and
  /// skipped adaptation for this step.
  kFaultNonFiniteInput = 1u << 0,
  /// The computed output or the adaptive update was not finite (e.g. an overflow). The previous
  /// output was held and the update discarded, so the adaptive state stays finite.
  kFaultNonFiniteOutput = 1u << 1,
  /// The output was clipped to the configured output limit.
  kFaultOutputSaturated = 1u << 2,
  /// b_hat was below its floor and the floor was used in the division.
  kFaultGainFloorActive = 1u << 3,
};

}  // namespace afc::runtime
