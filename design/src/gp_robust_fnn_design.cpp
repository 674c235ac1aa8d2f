#include "afc/design/gp_robust_fnn_design.hpp"

#include <cmath>
#include <random>

#include "afc/design/lmi_gains.hpp"
#include "afc/design/placement.hpp"
#include "afc/lmi/definiteness.hpp"
#include "afc/runtime/math/companion.hpp"

namespace afc::design {
namespace {

// Uniform on [low, high] from the top 53 bits of mt19937_64, whose output sequence the C++
// standard fixes; std::uniform_real_distribution is implementation-defined, this is not.
double portable_uniform(std::mt19937_64& engine, double low, double high) {
  const double unit = static_cast<double>(engine() >> 11) * 0x1.0p-53;
  return low + (high - low) * unit;
}

}  // namespace

runtime::InputPartition make_partition(const MembershipGrid& grid) {
  if (grid.sets < 1)
    throw std::invalid_argument("sets: must be >= 1");
  if (!(grid.upper > grid.lower) && grid.sets > 1)
    throw std::invalid_argument("max: must exceed min");
  if (grid.width < 0.0)
    throw std::invalid_argument("width: must be >= 0");
  runtime::InputPartition p;
  const double spacing = grid.sets > 1 ? (grid.upper - grid.lower) / (grid.sets - 1) : 1.0;
  const double width = grid.width > 0.0 ? grid.width : spacing;
  if (!(width > 0.0))
    throw std::invalid_argument("width: must be > 0");
  for (int k = 0; k < grid.sets; ++k) {
    p.centres.push_back(grid.sets > 1 ? grid.lower + k * spacing : 0.5 * (grid.lower + grid.upper));
    p.widths.push_back(width);
  }
  return p;
}

GpRobustFnnDesign design_gp_robust_fnn(const GpRobustFnnSpec& spec) {
  GpRobustFnnDesign out;
  runtime::GpRobustFnnParams& p = out.params;
  p = spec.base;
  const int n = p.order;
  if (n < 1)
    throw std::invalid_argument("order: must be >= 1");
  if (static_cast<int>(spec.grids.size()) != n + 1) {
    throw std::invalid_argument("memberships.inputs: expected n + 1 = " + std::to_string(n + 1) +
                                " grids");
  }

  // Step 1: gains from poles. Step 2: P from Lambda^T P + P Lambda = -Q.
  p.kappa = spec.gain_design == GainDesign::kLmi ? companion_gains_lmi(n, spec.pole_rate)
                                                 : companion_gains_repeated_pole(n, spec.pole_rate);
  p.lyapunov_q = spec.q;
  const Eigen::MatrixXd lambda = runtime::companion_matrix(p.kappa);
  const LyapunovResult lyap = solve_continuous_lyapunov(lambda, spec.q);
  if (!lyap.ok())
    throw std::runtime_error("lyapunov_q: " + lyap.reason);
  p.lyapunov_p = lyap.x;

  out.certificate.relative_residual = lyap.relative_residual;
  out.certificate.lambda_max_real_part = lyap.spectral_abscissa;
  const lmi::DefinitenessCheck q_check = lmi::check_positive_definite(spec.q);
  if (!q_check.holds)
    throw std::invalid_argument("lyapunov_q: " + q_check.reason);
  const lmi::DefinitenessCheck p_check = lmi::check_positive_definite(p.lyapunov_p);
  if (!p_check.holds)
    throw std::runtime_error("P: " + p_check.reason + " (is Lambda Hurwitz?)");
  out.certificate.p_min_eigenvalue = p_check.min_eigenvalue;
  out.certificate.q_min_eigenvalue = q_check.min_eigenvalue;

  // Step 3: the fuzzy sets of x_0 and u_0.
  p.partitions.clear();
  for (std::size_t j = 0; j < spec.grids.size(); ++j) {
    try {
      p.partitions.push_back(make_partition(spec.grids[j]));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("memberships.inputs[" + std::to_string(j) + "]." + e.what());
    }
  }

  // Step 4: initial consequents, reproducible from the seed.
  if (!(spec.consequent_high >= spec.consequent_low) || !(spec.gain_high >= spec.gain_low)) {
    throw std::invalid_argument("initial_consequents: each range needs low <= high");
  }
  std::mt19937_64 engine(spec.seed);
  const auto h = static_cast<Eigen::Index>(p.rule_count());
  p.initial_consequents.resize(h, n + 2);
  for (Eigen::Index k = 0; k < n + 2; ++k) {
    const bool gain = k == n + 1;
    for (Eigen::Index i = 0; i < h; ++i) {
      p.initial_consequents(i, k) =
          gain ? portable_uniform(engine, spec.gain_low, spec.gain_high)
               : portable_uniform(engine, spec.consequent_low, spec.consequent_high);
    }
  }
  runtime::GpRobustFnnController<double>::validate(p);
  return out;
}

}  // namespace afc::design
