// The tuning examples' definitions (one file per seed example), collected by registry.cpp.
#pragma once

#include "afc/examples/tuning_targets.hpp"

namespace afc::examples::detail {

// Declare each example's factory here, e.g.  TuningExample seed002_pendulum_tuning();
TuningExample seed000_pendulum_tuning();
TuningExample seed001_two_link_robot_tuning();
TuningExample seed002_pendulum_tuning();
TuningExample seed003_gyroscope_tuning();
TuningExample seed004_two_link_robot_tuning();

}  // namespace afc::examples::detail
