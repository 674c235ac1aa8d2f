// Internal: the input checks of the matrix-equation solvers, in single passes without
// temporaries. At the orders where a solve takes tens of microseconds, Eigen's allFinite()
// (a scalar loop over x - x == x - x) and a formed M - M^T were a few percent of it.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace afc::design::detail {

/// True when no entry is NaN or infinite: x * 0 is NaN exactly for those, and the sum of the
/// products is a vectorised reduction.
inline bool all_finite(const Eigen::MatrixXd& m) {
  return !std::isnan((m.array() * 0.0).sum());
}

/// ||M - M^T||_F of a square M, from its strict upper triangle.
inline double asymmetry(const Eigen::MatrixXd& m) {
  double squared = 0.0;
  for (Eigen::Index j = 1; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < j; ++i) {
      const double d = m(i, j) - m(j, i);
      squared += d * d;
    }
  return std::sqrt(2.0 * squared);
}

}  // namespace afc::design::detail
