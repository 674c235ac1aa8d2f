// Seed 002's guarded indirect law u_I = (G_hat + k_G mu I)^{-1} nu (Chien et al. 2012, eqs.
// (6)-(9)) for p x p gain matrices, with the fallback of specs seed-002 3.2.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <utility>

#include "afc/runtime/conditioning/regularised_inverse.hpp"

namespace afc::runtime {

/// How MuSwitchedSolver produced the last u_I.
enum class GainSwitch {
  kPlain,        ///< |det G_hat| > eps_G: u_I = G_hat^{-1} nu
  kShifted,      ///< k_G = 1: u_I = (G_hat + mu I)^{-1} nu
  kRegularised,  ///< G_hat + mu I was singular too: u_I = (G^T G + mu^2 I)^{-1} G^T nu
  kFailed,       ///< non-finite data
};

/// k_G = 1 when |det G_hat| <= eps_G (for p = 1, |g_hat| <= eps_G), the singularity test the spec
/// recommends instead of a matrix norm. For p > 1 the shifted matrix can still be singular (when
/// -mu is an eigenvalue of a non-symmetric G_hat); then the always-bounded regularised solve is
/// used. LU with partial pivoting on buffers sized at construction: solve() does not allocate.
template <typename Scalar>
class MuSwitchedSolver {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  MuSwitchedSolver(Eigen::Index size, double mu, double eps_g)
      : mu_(mu), eps_g_(eps_g), lu_(size, size), rhs_(size), fallback_(size, mu * mu) {}

  template <typename G, typename V, typename U>
  GainSwitch solve(const Eigen::MatrixBase<G>& g, const Eigen::MatrixBase<V>& nu,
                   Eigen::MatrixBase<U>& u) noexcept {
    using std::abs;
    lu_ = g;
    rhs_ = nu;
    Scalar det(1);
    if (factor_and_solve(det) && abs(det) > Scalar(eps_g_)) {
      u = rhs_;
      return GainSwitch::kPlain;
    }
    lu_ = g;
    for (Eigen::Index i = 0; i < lu_.rows(); ++i)
      lu_(i, i) += Scalar(mu_);
    rhs_ = nu;
    Scalar shifted_det(1);
    if (factor_and_solve(shifted_det) && abs(shifted_det) > Scalar(kSingular)) {
      u = rhs_;
      return GainSwitch::kShifted;
    }
    return fallback_.apply(g, nu, u) ? GainSwitch::kRegularised : GainSwitch::kFailed;
  }

 private:
  static constexpr double kSingular = 1e-300;

  /// Gaussian elimination with partial pivoting of lu_ x = rhs_, in place; det receives the
  /// determinant. False on a zero or non-finite pivot.
  bool factor_and_solve(Scalar& det) noexcept {
    using std::abs;
    const Eigen::Index n = lu_.rows();
    for (Eigen::Index k = 0; k < n; ++k) {
      Eigen::Index pivot = k;
      for (Eigen::Index i = k + 1; i < n; ++i) {
        if (abs(lu_(i, k)) > abs(lu_(pivot, k)))
          pivot = i;
      }
      if (!(abs(lu_(pivot, k)) > Scalar(0)))
        return false;
      if (pivot != k) {
        lu_.row(k).swap(lu_.row(pivot));
        std::swap(rhs_[k], rhs_[pivot]);
        det = -det;
      }
      det *= lu_(k, k);
      for (Eigen::Index i = k + 1; i < n; ++i) {
        const Scalar factor = lu_(i, k) / lu_(k, k);
        for (Eigen::Index j = k; j < n; ++j)
          lu_(i, j) -= factor * lu_(k, j);
        rhs_[i] -= factor * rhs_[k];
      }
    }
    for (Eigen::Index i = n; i-- > 0;) {
      Scalar s = rhs_[i];
      for (Eigen::Index j = i + 1; j < n; ++j)
        s -= lu_(i, j) * rhs_[j];
      rhs_[i] = s / lu_(i, i);
    }
    using std::isfinite;
    return isfinite(det);
  }

  double mu_, eps_g_;
  Matrix lu_;
  Vector rhs_;
  RegularisedRightInverse<Scalar> fallback_;
};

}  // namespace afc::runtime
