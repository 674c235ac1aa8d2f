// The adaptive-gain robust term of seed 004 (Song et al. 2020, eqs. (30), (32)).
#pragma once

#include <Eigen/Core>

namespace afc::runtime {

/// u_r = delta W s / ||s||^2 with W = |s|^T (epsbar_f + epsbar_g |u_c|) + eps_0 |s^T u_0| >= 0,
/// and delta' = eta_0 W. W is O(||s||), so u_r is bounded, but it is undefined at s = 0: there it
/// is set to 0 (||s||^2 < guard), the choice of specs B.10 item 5.
struct DeltaRobustTerm {
  double guard = 1e-12;

  /// W for errors s, computed inputs u_c and u_0, bounds epsbar_f (p) and epsbar_g (p x m).
  template <typename S, typename Uc, typename U0, typename Ef, typename Eg>
  static typename S::Scalar weight(const Eigen::MatrixBase<S>& s, const Eigen::MatrixBase<Uc>& u_c,
                                   const Eigen::MatrixBase<U0>& u_0,
                                   const Eigen::MatrixBase<Ef>& epsbar_f,
                                   const Eigen::MatrixBase<Eg>& epsbar_g, double eps_0) noexcept {
    using Scalar = typename S::Scalar;
    using std::abs;
    Scalar w(0);
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      Scalar bound = Scalar(epsbar_f[i]);
      for (Eigen::Index j = 0; j < u_c.size(); ++j)
        bound += Scalar(epsbar_g(i, j)) * abs(u_c[j]);
      w += abs(s[i]) * bound;
    }
    return w + Scalar(eps_0) * abs(s.dot(u_0));
  }

  /// u_r = delta W s / ||s||^2 (0 inside the guard).
  template <typename S, typename Out>
  void apply(const Eigen::MatrixBase<S>& s, const typename S::Scalar& delta,
             const typename S::Scalar& w, Eigen::MatrixBase<Out>& u_r) const noexcept {
    using Scalar = typename S::Scalar;
    const Scalar norm_squared = s.squaredNorm();
    if (!(norm_squared >= Scalar(guard))) {
      u_r.setZero();
      return;
    }
    u_r = (delta * w / norm_squared) * s;
  }
};

}  // namespace afc::runtime
