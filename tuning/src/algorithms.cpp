#include "afc/tuning/algorithms.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cctype>

#include "afc/tuning/bounded_search.hpp"

namespace afc::tuning {

const std::vector<TuningAlgorithm>& gradient_tuning_algorithms() {
  static const std::vector<TuningAlgorithm> kBackEnds = {
      {"ipopt", false,
       "Ipopt with the exact pathwise gradient of the simulated cost (forward-mode AD; "
       "gp_robust_fnn only)"},
      {"ipopt_fd", false, "Ipopt with its own finite-difference gradients (every scheme)"},
      {"ceres_lm", false,
       "Ceres Levenberg-Marquardt on the nominal run's error series (every scheme; no "
       "scenarios)"},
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

namespace {

char lower(char c) {
  return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
}

// Levenshtein distance (insertions, deletions, substitutions of one character each), ignoring
// case: "ln_bobyqa" is one the user meant, not a distant name.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> previous(b.size() + 1), current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution =
          previous[j - 1] + (lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

}  // namespace

std::string unknown_algorithm_reason(const std::string& name, bool derivative_free_only) {
  const std::vector<TuningAlgorithm> known =
      derivative_free_only ? derivative_free_algorithms() : tuning_algorithms();
  std::vector<std::pair<std::size_t, std::size_t>> ranked;  // (distance, registry index)
  for (std::size_t i = 0; i < known.size(); ++i)
    ranked.emplace_back(edit_distance(name, known[i].name), i);
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string reason = "'" + name + "' is not a derivative-free NLopt algorithm";
  if (derivative_free_only) {
    reason += " this command runs";
  } else {
    const auto& gradient = gradient_tuning_algorithms();
    for (std::size_t i = 0; i < gradient.size(); ++i)
      reason += (i + 1 < gradient.size() ? ", " : " or ") + gradient[i].name;
  }
  reason += " (closest: ";
  for (std::size_t k = 0; k < ranked.size() && k < 3; ++k)
    reason += (k ? ", " : "") + known[ranked[k].second].name;
  return reason + "; see afc list)";
}

}  // namespace afc::tuning
