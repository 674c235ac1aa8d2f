#include "afc/design/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace afc::design {

std::string Scenario::validate(const Plant& plant) const {
  const int state_dimension = plant.state_dimension();
  if (!(duration > 0.0) || !std::isfinite(duration))
    return "duration: must be > 0";
  if (!(plant_step > 0.0) || !std::isfinite(plant_step))
    return "plant_step: must be > 0";
  if (!(sample_time > 0.0) || !std::isfinite(sample_time))
    return "sample_time: must be > 0";
  const double ratio = sample_time / plant_step;
  if (std::round(ratio) < 1.0 || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    return "sample_time: must be an integer multiple of plant_step";
  }
  if (duration / plant_step > 1e9)
    return "duration: more than 1e9 plant steps";
  if (initial_state.size() != state_dimension) {
    return "initial_state: expected " + std::to_string(state_dimension) + " values";
  }
  if (!initial_state.allFinite())
    return "initial_state: must be finite";
  if (!(transient >= 0.0))
    return "transient: must be >= 0";
  if (!(divergence_bound > 0.0))
    return "divergence_bound: must be > 0";
  const auto* companion = dynamic_cast<const CompanionPlant*>(&plant);
  const std::size_t outputs = companion ? static_cast<std::size_t>(companion->output_count()) : 1u;
  if (references.size() != outputs) {
    return "references: expected " + std::to_string(outputs) + " (one per output), got " +
           std::to_string(references.size());
  }
  for (std::size_t i = 0; i < references.size(); ++i) {
    const Signal& r = references[i];
    if (!r.differentiable())
      return "references: a reference must be differentiable (constant, sine, exponential, "
             "reference_model or a sum of these)";
    if (r.shape != Signal::Shape::kReferenceModel)
      continue;
    // The controller reads r .. r^(rho); the model's r^(n) is the highest bounded derivative.
    const int rho = companion ? companion->relative_degrees()[i] : 2;
    const std::string at = "references[" + std::to_string(i) + "].";
    if (r.model_order < std::max(rho, 1) || r.model_order > 8) {
      return at + "order: must lie in [" + std::to_string(std::max(rho, 1)) +
             ", 8] (the controller reads " + std::to_string(rho) + " derivatives)";
    }
    if (!(r.angular_frequency > 0.0) || !std::isfinite(r.angular_frequency))
      return at + "angular_frequency: must be > 0";
    for (std::size_t j = 0; j < r.steps.size(); ++j) {
      const auto& [time, value] = r.steps[j];
      if (!std::isfinite(time) || !std::isfinite(value))
        return at + "steps: must be finite";
      if (j > 0 && time < r.steps[j - 1].first)
        return at + "steps: times must be non-decreasing";
    }
  }
  if (!disturbances.empty() &&
      disturbances.size() != static_cast<std::size_t>(plant.disturbance_dimension())) {
    return "disturbances: expected " + std::to_string(plant.disturbance_dimension()) +
           " (one per channel), got " + std::to_string(disturbances.size());
  }
  if (!measurement_noise.empty() &&
      measurement_noise.size() != static_cast<std::size_t>(state_dimension)) {
    return "measurement_noise: expected " + std::to_string(state_dimension) +
           " (one per state), got " + std::to_string(measurement_noise.size());
  }
  for (double delay : plant.delays()) {
    if (!(delay >= plant_step))
      return "plant_step: must not exceed the plant's smallest delay";
  }
  return {};
}

long Scenario::substeps() const {
  return std::lround(sample_time / plant_step);
}

long Scenario::samples() const {
  return static_cast<long>(std::floor(duration / sample_time + 1e-9));
}

std::string Trace::to_csv() const {
  std::ostringstream out;
  for (std::size_t c = 0; c < columns.size(); ++c)
    out << (c ? "," : "") << columns[c];
  out << "\n";
  char buffer[32];
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      std::snprintf(buffer, sizeof buffer, "%.17g", row[c]);
      out << (c ? "," : "") << buffer;
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace afc::design
