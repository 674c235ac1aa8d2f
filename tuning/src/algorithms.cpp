#include "afc/tuning/algorithms.hpp"

#include <nlopt.h>

#include "afc/tuning/bounded_search.hpp"

namespace afc::tuning {

const std::vector<TuningAlgorithm>& gradient_tuning_algorithms() {
  static const std::vector<TuningAlgorithm> kBackEnds = {
      {"ipopt", false,
       "Ipopt with the exact pathwise gradient of the simulated cost (forward-mode AD)"},
      {"ipopt_fd", false, "Ipopt with its own finite-difference gradients"},
      {"ceres_lm", false, "Ceres Levenberg-Marquardt on the nominal run's error series"},
  };
  return kBackEnds;
}

std::vector<TuningAlgorithm> derivative_free_algorithms() {
  std::vector<TuningAlgorithm> out;
  for (int i = 0; i < NLOPT_NUM_ALGORITHMS; ++i) {
    const auto algorithm = static_cast<nlopt_algorithm>(i);
    const char* name = nlopt_algorithm_to_string(algorithm);
    if (name == nullptr || !is_derivative_free_algorithm(name))
      continue;
    const char* what = nlopt_algorithm_name(algorithm);
    out.push_back({name, true, what ? what : ""});
  }
  return out;
}

std::vector<TuningAlgorithm> tuning_algorithms() {
  std::vector<TuningAlgorithm> out = derivative_free_algorithms();
  const auto& gradient = gradient_tuning_algorithms();
  out.insert(out.end(), gradient.begin(), gradient.end());
  return out;
}

}  // namespace afc::tuning
