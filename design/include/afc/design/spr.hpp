// Strict positive realness of a transfer function N(s) / D(s) (seed 002's filtered error
// dynamics, eq. (24)-(25)): the condition its proof places on L(s) H(s).
#pragma once

#include <Eigen/Core>
#include <string>

namespace afc::design {

struct SprResult {
  bool strictly_positive_real = false;
  std::string reason;          ///< why not (or "" when SPR)
  double min_real_part = 0.0;  ///< min over the sampled frequencies of Re H(jw) (diagnostic)
};

/// H(s) = N(s) / D(s) with coefficients in ascending powers (n[0] + n[1] s + ...). SPR requires:
/// D Hurwitz, relative degree 0 or 1, Re H(jw) > 0 for every w >= 0, and for relative degree 1
/// lim w^2 Re H(jw) > 0. The frequency condition is decided exactly: Re[N(jw) D(-jw)] is a
/// polynomial q(w^2), which must be positive at 0 and have no root on [0, inf).
SprResult check_strictly_positive_real(const Eigen::VectorXd& numerator,
                                       const Eigen::VectorXd& denominator);

/// Coefficients (ascending) of the observer polynomial s^n + ko_1 s^{n-1} + ... + ko_n from
/// Ko = [ko_1 .. ko_n] (the convention of seeds 001 and 002: the first entry multiplies s^{n-1}).
Eigen::VectorXd observer_polynomial(const Eigen::VectorXd& ko);

}  // namespace afc::design
