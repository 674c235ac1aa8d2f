#include "afc/tuning/tunable.hpp"

#include <algorithm>
#include <cmath>

namespace afc::tuning {

double TunableParameter::to_unit(double value) const {
  const double u = scale == Scale::kLog ? std::log(value / lower) / std::log(upper / lower)
                                        : (value - lower) / (upper - lower);
  return std::clamp(u, 0.0, 1.0);
}

double TunableParameter::from_unit(double unit) const {
  const double u = std::clamp(unit, 0.0, 1.0);
  // The end points are returned exactly, so that a bound is always reachable as given.
  if (u == 0.0)
    return lower;
  if (u == 1.0)
    return upper;
  return scale == Scale::kLog ? lower * std::pow(upper / lower, u) : lower + u * (upper - lower);
}

std::string TunableParameter::validate() const {
  if (!std::isfinite(lower) || !std::isfinite(upper))
    return "min and max must be finite";
  if (!(upper > lower))
    return "max must exceed min";
  if (scale == Scale::kLog && !(lower > 0.0))
    return "a log scale needs min > 0";
  return {};
}

}  // namespace afc::tuning
