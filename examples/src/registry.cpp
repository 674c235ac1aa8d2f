#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common.hpp"

namespace afc::examples {

bool Check::passes(double value) const {
  switch (kind) {
    case Kind::kNone:
      return true;
    case Kind::kNear:
      return std::abs(value - target) <= tolerance;
    case Kind::kAtMost:
      return value <= target + tolerance;
    case Kind::kAtLeast:
      return value >= target - tolerance;
  }
  return false;
}

std::string Check::condition() const {
  std::ostringstream s;
  s.precision(6);
  switch (kind) {
    case Kind::kNone:
      return "-";
    case Kind::kNear:
      if (tolerance == 0.0)
        s << "= " << target;
      else
        s << "|afc - " << target << "| <= " << tolerance;
      break;
    case Kind::kAtMost:
      s << "<= " << target;
      break;
    case Kind::kAtLeast:
      s << ">= " << target;
      break;
  }
  if (kind != Kind::kNear && tolerance > 0.0)
    s << " (slack " << tolerance << ")";
  return s.str();
}

const std::vector<Reproduction>& reproductions() {
  static const std::vector<Reproduction> all = {
      detail::seed000_parameter_drift(),   detail::seed000_pendulum_robustness(),
      detail::seed001_flexible_joint(),    detail::seed001_two_link_robot(),
      detail::seed001_type1_vs_type2(),    detail::seed002_pendulum_alpha_sweep(),
      detail::seed002_coupled_pendulums(), detail::seed002_two_link_robot(),
      detail::seed003_gyroscope(),         detail::seed004_two_link_robot()};
  return all;
}

const Reproduction& find_reproduction(const std::string& name) {
  std::string known;
  for (const Reproduction& r : reproductions()) {
    if (r.name == name)
      return r;
    known += (known.empty() ? "" : ", ") + r.name;
  }
  throw std::invalid_argument("unknown reproduction '" + name + "' (known: " + known + ")");
}

}  // namespace afc::examples
