// Offline design of the seed-000 controller: gains from poles, P from the Lyapunov equation,
// the membership grid and the initial consequents (the paper's Design Algorithm, specs A.8).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "afc/design/lyapunov.hpp"
#include "afc/io/frozen_file.hpp"
#include "afc/runtime/schemes/gp_robust_fnn.hpp"

namespace afc::design {

/// Evenly spaced fuzzy sets on [lower, upper]; width 0 means "one spacing" (specs A.11 item 2).
struct MembershipGrid {
  double lower = -1.0;
  double upper = 1.0;
  int sets = 5;
  double width = 0.0;
};

/// How Step 1 turns pole_rate into the error-dynamics gains kappa.
enum class GainDesign {
  kRepeatedPole,  ///< an n-fold pole at -pole_rate (the paper's choice)
  kLmi,           ///< the smallest-gain LMI feedback with decay rate pole_rate (lmi_gains.hpp)
};

/// What a designer chooses. Fields of `base` that the design computes (kappa, P, Q, partitions,
/// initial consequents) are overwritten; everything else is taken as given.
struct GpRobustFnnSpec {
  runtime::GpRobustFnnParams base;
  double pole_rate = 1.0;  ///< Lambda has an n-fold pole at -pole_rate (Step 1)
  GainDesign gain_design = GainDesign::kRepeatedPole;
  Eigen::MatrixXd q;                  ///< Q > 0 of the Lyapunov equation (Step 2)
  std::vector<MembershipGrid> grids;  ///< n + 1 inputs (Step 3)
  /// theta_k(0) entries uniform in [low, high] for k = 0..n, theta_{n+1}(0) in gain range (Step 4;
  /// seed 000 Example 2 uses [-2, 2] and [0.8, 1]).
  double consequent_low = -2.0, consequent_high = 2.0;
  double gain_low = 0.8, gain_high = 1.0;
  std::uint64_t seed = 1;
};

struct GpRobustFnnDesign {
  runtime::GpRobustFnnParams params;
  io::Certificate certificate;
};

/// Throws std::invalid_argument ("FIELD: reason") for an invalid spec and std::runtime_error when
/// the Lyapunov solve fails.
GpRobustFnnDesign design_gp_robust_fnn(const GpRobustFnnSpec& spec);

/// The fuzzy sets of one grid.
runtime::InputPartition make_partition(const MembershipGrid& grid);

}  // namespace afc::design
