// Regularised right inverse G^T (eps_0 I + G G^T)^{-1} of an input-gain matrix (seed 004).
#pragma once

#include <Eigen/Core>

namespace afc::runtime {

/// For a p x m gain matrix G (p outputs, m inputs) and eps_0 > 0, computes
/// u = G^T (eps_0 I + G G^T)^{-1} v: the minimum-norm solution of G u = v when G has full row
/// rank and eps_0 -> 0, and bounded for any G (the eigenvalues of eps_0 I + G G^T are >= eps_0).
/// Buffers are sized at construction; apply() performs an in-place Cholesky and no allocation.
template <typename Scalar>
class RegularisedRightInverse {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  RegularisedRightInverse(Eigen::Index outputs, double epsilon)
      : epsilon_(epsilon), gram_(outputs, outputs), y_(outputs) {}

  /// u = G^T (eps I + G G^T)^{-1} v. Returns false (and leaves u) if the factorisation failed,
  /// which for eps > 0 and finite G only happens on NaN input.
  template <typename G, typename V, typename U>
  bool apply(const Eigen::MatrixBase<G>& g, const Eigen::MatrixBase<V>& v,
             Eigen::MatrixBase<U>& u) noexcept {
    using std::sqrt;
    const Eigen::Index p = gram_.rows();
    gram_.noalias() = g * g.transpose();
    for (Eigen::Index i = 0; i < p; ++i)
      gram_(i, i) += Scalar(epsilon_);
    // Cholesky gram = L L^T in the lower triangle.
    for (Eigen::Index j = 0; j < p; ++j) {
      Scalar d = gram_(j, j);
      for (Eigen::Index k = 0; k < j; ++k)
        d -= gram_(j, k) * gram_(j, k);
      if (!(d > Scalar(0)))
        return false;
      gram_(j, j) = sqrt(d);
      for (Eigen::Index i = j + 1; i < p; ++i) {
        Scalar s = gram_(i, j);
        for (Eigen::Index k = 0; k < j; ++k)
          s -= gram_(i, k) * gram_(j, k);
        gram_(i, j) = s / gram_(j, j);
      }
    }
    // Solve L L^T y = v.
    for (Eigen::Index i = 0; i < p; ++i) {
      Scalar s = v[i];
      for (Eigen::Index k = 0; k < i; ++k)
        s -= gram_(i, k) * y_[k];
      y_[i] = s / gram_(i, i);
    }
    for (Eigen::Index i = p; i-- > 0;) {
      Scalar s = y_[i];
      for (Eigen::Index k = i + 1; k < p; ++k)
        s -= gram_(k, i) * y_[k];
      y_[i] = s / gram_(i, i);
    }
    u.noalias() = g.transpose() * y_;
    return true;
  }

  /// y = (eps_0 I + G G^T)^{-1} v of the last successful apply() (seed 004's u_0).
  const Vector& last_solution() const { return y_; }

 private:
  double epsilon_;
  Matrix gram_;
  Vector y_;
};

}  // namespace afc::runtime
