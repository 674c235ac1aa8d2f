#include <stdexcept>

#include "afc/examples/tuning_targets.hpp"
#include "targets.hpp"

namespace afc::examples {

const std::vector<TuningExample>& tuning_examples() {
  static const std::vector<TuningExample> all = {
      // seed order; each entry is defined in examples/src/targets/seedNNN_*.cpp
      detail::seed000_pendulum_tuning(),
      detail::seed001_two_link_robot_tuning(),
      detail::seed002_pendulum_tuning(),
      detail::seed003_gyroscope_tuning(),
      detail::seed004_two_link_robot_tuning(),
  };
  return all;
}

const TuningExample& find_tuning_example(const std::string& name) {
  std::string known;
  for (const TuningExample& e : tuning_examples()) {
    if (e.name == name)
      return e;
    known += (known.empty() ? "" : ", ") + e.name;
  }
  throw std::invalid_argument("unknown tuning example '" + name + "' (known: " + known + ")");
}

}  // namespace afc::examples
