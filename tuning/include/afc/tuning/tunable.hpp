// Tunable parameters: a named number with bounds, searched in a normalised coordinate.
#pragma once

#include <string>

namespace afc::tuning {

enum class Scale { kLinear, kLog };

/// The optimisers work on u in [0, 1]: value = lower + u (upper - lower) on a linear scale, or
/// lower (upper / lower)^u on a log scale (for gains and rates that span decades; lower > 0).
struct TunableParameter {
  std::string name;
  double lower = 0.0;
  double upper = 1.0;
  Scale scale = Scale::kLinear;

  double to_unit(double value) const;
  double from_unit(double unit) const;
  /// Empty when valid, else the reason.
  std::string validate() const;
};

}  // namespace afc::tuning
