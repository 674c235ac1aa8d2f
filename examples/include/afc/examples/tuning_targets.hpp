// The seed papers' main examples as tuning targets: the paper's controller values are the start,
// the paper's scenario is case 0 and a scenario set (plant variations, other initial states,
// disturbance seeds) follows. `afc tune` runs them from examples/<folder>/tune.yaml and
// bench/tuning_vs_paper compares the tuned controllers with the papers' own.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "afc/tuning/target.hpp"

namespace afc::examples {

struct TuningExample {
  std::string name;     ///< e.g. "seed002_pendulum"
  std::string paper;    ///< e.g. "Chien et al. 2012 (seed 002), Example 1 case 1"
  std::string summary;  ///< one line: plant, scheme, what moves
  std::function<std::unique_ptr<tuning::TuningTarget>()> make_target;
  /// Cost weights, aggregation and search stages that the example's tune.yaml states and the
  /// benchmark uses. The max |u| constraint is not set here: the caller sets it to the paper's
  /// controller's own max |u| on case 0 ("same or lower max |u|").
  std::function<tuning::TargetTuning()> default_settings;
};

/// Every registered tuning example, in seed order.
const std::vector<TuningExample>& tuning_examples();
/// Throws std::invalid_argument listing the known names when `name` is not registered.
const TuningExample& find_tuning_example(const std::string& name);

}  // namespace afc::examples
