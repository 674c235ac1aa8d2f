// The tuning examples' definitions (one file per seed example), collected by registry.cpp.
#pragma once

#include "afc/examples/tuning_targets.hpp"

namespace afc::examples::detail {

// Declare each example's factory here, e.g.  TuningExample seed002_pendulum_tuning();

}  // namespace afc::examples::detail
