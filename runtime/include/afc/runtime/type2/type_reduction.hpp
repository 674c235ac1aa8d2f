// Type reduction of interval type-2 rule bases: Karnik-Mendel with a fixed iteration bound, an
// exact exhaustive switch-point search, and the closed-form Nie-Tan approximation.
#pragma once

#include <algorithm>
#include <cstddef>

namespace afc::runtime {

/// Which end of the centroid interval [y_l, y_r] to compute.
enum class CentroidEnd { kLeft, kRight };

/// Rules j = 0..n-1 with firing interval [lower_j, upper_j] (0 <= lower <= upper) and crisp
/// consequent w_j. `order` is caller-owned scratch of n indices (no allocation here). The ends are
///   y_l = min_L [sum_{j<=L} upper_j w_j + sum_{j>L} lower_j w_j] / [sum_{j<=L} upper_j + sum_{j>L}
///   lower_j] y_r = max_R [sum_{j<=R} lower_j w_j + sum_{j>R} upper_j w_j] / [sum_{j<=R} lower_j +
///   sum_{j>R} upper_j]
/// over the rules sorted by w (ascending).
template <typename Scalar>
void sort_by_consequent(const Scalar* w, std::size_t n, std::size_t* order) noexcept {
  for (std::size_t j = 0; j < n; ++j)
    order[j] = j;
  std::sort(order, order + n, [w](std::size_t a, std::size_t b) { return w[a] < w[b]; });
}

/// Exact end point by evaluating every switch point with running sums: O(n) after sorting.
/// Needs a positive total upper firing; returns 0 when every firing is 0.
template <typename Scalar>
Scalar centroid_end_exhaustive(const Scalar* lower, const Scalar* upper, const Scalar* w,
                               std::size_t n, CentroidEnd end, std::size_t* order) noexcept {
  sort_by_consequent(w, n, order);
  // Switch point k: rules order[0..k-1] take `first`, the rest `second`.
  const Scalar* first = end == CentroidEnd::kLeft ? upper : lower;
  const Scalar* second = end == CentroidEnd::kLeft ? lower : upper;
  Scalar num(0), den(0);
  for (std::size_t j = 0; j < n; ++j) {
    num += second[j] * w[j];
    den += second[j];
  }
  bool have = false;
  Scalar best(0);
  for (std::size_t k = 0; k <= n; ++k) {
    if (k > 0) {
      const std::size_t j = order[k - 1];
      num += (first[j] - second[j]) * w[j];
      den += first[j] - second[j];
    }
    if (!(den > Scalar(0)))
      continue;
    const Scalar y = num / den;
    if (!have || (end == CentroidEnd::kLeft ? y < best : y > best))
      best = y;
    have = true;
  }
  return have ? best : Scalar(0);
}

/// The Karnik-Mendel iteration, stopped after at most `max_iterations` (it converges in at most
/// n in exact arithmetic). Returns the end point; `iterations` receives the count used.
template <typename Scalar>
Scalar centroid_end_karnik_mendel(const Scalar* lower, const Scalar* upper, const Scalar* w,
                                  std::size_t n, CentroidEnd end, std::size_t* order,
                                  int max_iterations, int* iterations = nullptr) noexcept {
  sort_by_consequent(w, n, order);
  auto weighted = [&](std::size_t switch_after) {  // rules order[0..switch_after-1] take `first`
    Scalar num(0), den(0);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t j = order[k];
      const bool before = k < switch_after;
      const Scalar f = end == CentroidEnd::kLeft ? (before ? upper[j] : lower[j])
                                                 : (before ? lower[j] : upper[j]);
      num += f * w[j];
      den += f;
    }
    return den > Scalar(0) ? num / den : Scalar(0);
  };
  // Start from the mid firing strengths.
  Scalar num(0), den(0);
  for (std::size_t j = 0; j < n; ++j) {
    const Scalar f = Scalar(0.5) * (lower[j] + upper[j]);
    num += f * w[j];
    den += f;
  }
  Scalar y = den > Scalar(0) ? num / den : Scalar(0);
  int used = 0;
  std::size_t previous_switch = n + 1;
  while (used < max_iterations) {
    ++used;
    std::size_t k = 0;  // number of sorted consequents <= y
    while (k < n && w[order[k]] <= y)
      ++k;
    if (k == previous_switch)
      break;
    previous_switch = k;
    y = weighted(k);
  }
  if (iterations)
    *iterations = used;
  return y;
}

/// Nie-Tan: y = sum (lower_j + upper_j) w_j / sum (lower_j + upper_j), the centroid of the
/// average firing; no sorting, no iteration.
template <typename Scalar>
Scalar nie_tan_output(const Scalar* lower, const Scalar* upper, const Scalar* w,
                      std::size_t n) noexcept {
  Scalar num(0), den(0);
  for (std::size_t j = 0; j < n; ++j) {
    const Scalar f = lower[j] + upper[j];
    num += f * w[j];
    den += f;
  }
  return den > Scalar(0) ? num / den : Scalar(0);
}

}  // namespace afc::runtime
