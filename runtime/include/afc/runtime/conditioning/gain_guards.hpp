// Guards that keep an estimated input gain invertible.
#pragma once

namespace afc::runtime {

/// Seed 001 (eq. (6), with the +-1 sign of specs A6): divide by g_hat + eps sgn(g_hat), whose
/// magnitude is >= eps for any g_hat (sgn(0) = +1 here, so the divisor is never 0).
template <typename Scalar>
Scalar epsilon_sign_guard(const Scalar& g_hat, double eps) noexcept {
  return g_hat >= Scalar(0) ? g_hat + Scalar(eps) : g_hat - Scalar(eps);
}

/// Seed 002 (eqs. (8)-(9), scalar case): g_hat + k_G mu with k_G = 1 when |g_hat| <= eps_G, else 0.
/// With eps_G < mu the divisor inside the band is >= mu - eps_G > 0; choosing mu >= 2 eps_G bounds
/// |1 / divisor| by 1 / eps_G everywhere (specs seed-002 3.2).
template <typename Scalar>
Scalar mu_switch_guard(const Scalar& g_hat, double mu, double eps_g) noexcept {
  using std::abs;
  return abs(g_hat) <= Scalar(eps_g) ? g_hat + Scalar(mu) : g_hat;
}

}  // namespace afc::runtime
