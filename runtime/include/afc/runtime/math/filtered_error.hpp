// The filtered tracking error of seed 004 (Song et al. 2020, B.1): s = (d/dt + lambda)^{r-1} e.
#pragma once

namespace afc::runtime {

/// Binomial coefficient C(r-1, j-1) lambda^{r-j}: the weight of e^{(j-1)} in s (j = 1..r).
inline double filtered_error_weight(int r, int j, double lambda) {
  double binomial = 1.0;
  for (int k = 1; k <= j - 1; ++k)
    binomial = binomial * (r - k) / k;
  double power = 1.0;
  for (int k = 0; k < r - j; ++k)
    power *= lambda;
  return binomial * power;
}

/// s = sum_{j=1..r} C(r-1, j-1) lambda^{r-j} e^{(j-1)} for e = [e, e', ..., e^{(r-1)}].
template <typename Scalar>
Scalar filtered_error(const Scalar* e, int r, double lambda) noexcept {
  Scalar s(0);
  for (int j = 1; j <= r; ++j)
    s += Scalar(filtered_error_weight(r, j, lambda)) * e[j - 1];
  return s;
}

/// v = y_d^{(r)} + sum_{j=1..r-1} C(r-1, j-1) lambda^{r-j} e^{(j)}, so that s' = v - y^{(r)}.
template <typename Scalar>
Scalar filtered_error_feedforward(const Scalar* e, const Scalar& reference_rth_derivative, int r,
                                  double lambda) noexcept {
  Scalar v = reference_rth_derivative;
  for (int j = 1; j <= r - 1; ++j)
    v += Scalar(filtered_error_weight(r, j, lambda)) * e[j];
  return v;
}

}  // namespace afc::runtime
