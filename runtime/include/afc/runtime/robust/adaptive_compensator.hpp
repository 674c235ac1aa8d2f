// The adaptive compensator u_s of seed 001 (eqs. (34), (36), Remark 1), with the three readings of
// specs seed-001 A4.
#pragma once

namespace afc::runtime {

enum class CompensatorForm {
  /// -sgn(s) {E_f + E_g |u| + d + X / (s + eps)} + eps sgn(g_hat) u     (as printed)
  kLiteral,
  /// -sgn(s) (E_f + E_g |u| + d) - X / (s + eps sgn(s)) + eps sgn(g_hat) u  (closes the proof)
  kExact,
  /// -sgn(s) {E_f + E_g |u| + d + |X| / (|s| + eps)} + eps sgn(g_hat) u    (bounded)
  kRobust,
};

/// Bound estimates E_f, E_g, d of eq. (34): E_f' = gamma_Ef |s|, E_g' = gamma_Eg |s| |u|,
/// d' = gamma_d |s|, each stopped at its cap (Remark 2; an Euler step never passes it).
/// Non-decreasing.
template <typename Scalar>
struct CompensatorBounds {
  Scalar e_f = Scalar(0), e_g = Scalar(0), d = Scalar(0);

  void update(const Scalar& s, const Scalar& u_previous, double gamma_ef, double gamma_eg,
              double gamma_d, double cap, double dt) noexcept {
    using std::abs;
    const Scalar as = abs(s), top(cap);
    auto grow = [&](Scalar& v, const Scalar& increment) {
      if (v < top)
        v = v + increment < top ? v + increment : top;
    };
    grow(e_f, Scalar(dt * gamma_ef) * as);
    grow(e_g, Scalar(dt * gamma_eg) * as * abs(u_previous));
    grow(d, Scalar(dt * gamma_d) * as);
  }
};

/// u_s for s = e_tilde^T P_o B, X = e_hat^T P_c K_o e_tilde_1, the previous input u (the loop
/// u <-> u_s is broken with u_{k-1}, specs 4.4) and sgn(g_hat) as +-1 (0 when g is known: the
/// eps sgn(g_hat) u term belongs to the estimated-g law only). `smoothing` > 0 replaces the outer
/// sgn(s) by tanh(s / smoothing) (Remark 1; eq. (52) is smoothing = 1); 0 keeps sgn.
template <typename Scalar>
Scalar adaptive_compensator(const Scalar& s, const Scalar& x_term, const Scalar& u_previous,
                            const CompensatorBounds<Scalar>& b, double eps, double g_hat_sign,
                            CompensatorForm form, double smoothing = 0.0) noexcept {
  using std::abs;
  using std::tanh;
  const Scalar sgn = smoothing > 0.0
                         ? Scalar(tanh(s / Scalar(smoothing)))
                         : (s > Scalar(0) ? Scalar(1) : (s < Scalar(0) ? Scalar(-1) : Scalar(0)));
  const Scalar bounds = b.e_f + b.e_g * abs(u_previous) + b.d;
  const Scalar regulariser = Scalar(eps * g_hat_sign) * u_previous;
  switch (form) {
    case CompensatorForm::kLiteral:
      return -sgn * (bounds + x_term / (s + Scalar(eps))) + regulariser;
    case CompensatorForm::kExact: {
      const Scalar shifted = s + Scalar(eps) * (s >= Scalar(0) ? Scalar(1) : Scalar(-1));
      return -sgn * bounds - x_term / shifted + regulariser;
    }
    case CompensatorForm::kRobust:
      return -sgn * (bounds + abs(x_term) / (abs(s) + Scalar(eps))) + regulariser;
  }
  return Scalar(0);
}

}  // namespace afc::runtime
