#include "afc/design/spr.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "real_schur.hpp"

namespace afc::design {
namespace {

// Trims trailing (highest-power) zeros.
Eigen::VectorXd trimmed(const Eigen::VectorXd& p) {
  Eigen::Index n = p.size();
  while (n > 1 && p[n - 1] == 0.0)
    --n;
  return p.head(n);
}

// Roots of sum_k p_k x^k (p non-constant, leading coefficient non-zero) via the companion
// matrix: its eigenvalues from the solvers' shared routine, all NaN if the iteration fails.
std::vector<std::complex<double>> roots(const Eigen::VectorXd& p) {
  const Eigen::Index degree = p.size() - 1;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(degree, degree);
  for (Eigen::Index i = 1; i < degree; ++i)
    companion(i, i - 1) = 1.0;
  for (Eigen::Index i = 0; i < degree; ++i)
    companion(i, degree - 1) = -p[i] / p[degree];
  return detail::eigenvalues(companion);
}

std::complex<double> evaluate(const Eigen::VectorXd& p, std::complex<double> s) {
  std::complex<double> v = 0.0;
  for (Eigen::Index k = p.size(); k-- > 0;)
    v = v * s + p[k];
  return v;
}

}  // namespace

Eigen::VectorXd observer_polynomial(const Eigen::VectorXd& ko) {
  const Eigen::Index n = ko.size();
  Eigen::VectorXd p(n + 1);
  p[n] = 1.0;
  for (Eigen::Index k = 1; k <= n; ++k)
    p[n - k] = ko[k - 1];
  return p;
}

SprResult check_strictly_positive_real(const Eigen::VectorXd& numerator,
                                       const Eigen::VectorXd& denominator) {
  SprResult out;
  const Eigen::VectorXd n = trimmed(numerator), d = trimmed(denominator);
  if (!n.allFinite() || !d.allFinite() || d.size() < 1 || d[d.size() - 1] == 0.0) {
    out.reason = "the coefficients must be finite and the denominator non-zero";
    return out;
  }
  const Eigen::Index relative_degree = (d.size() - 1) - (n.size() - 1);
  if (relative_degree != 0 && relative_degree != 1) {
    out.reason = "relative degree " + std::to_string(relative_degree) + " (SPR needs 0 or 1)";
    return out;
  }
  double abscissa = -std::numeric_limits<double>::infinity();
  if (d.size() > 1) {
    for (const auto& root : roots(d))
      abscissa = std::max(abscissa, root.real());
  }
  // Written so that a NaN (a failed root computation) counts as not Hurwitz.
  if (d.size() > 1 && !(abscissa < 0.0)) {
    out.reason = "the denominator is not Hurwitz";
    return out;
  }
  // q(w) = Re[N(jw) D(-jw)] = sum_{k,l} n_k d_l (-1)^l Re(j^(k+l)) w^(k+l): only even powers
  // remain.
  Eigen::VectorXd q = Eigen::VectorXd::Zero((n.size() + d.size()) / 2 + 1);
  for (Eigen::Index k = 0; k < n.size(); ++k) {
    for (Eigen::Index l = 0; l < d.size(); ++l) {
      const Eigen::Index power = k + l;
      if (power % 2 != 0)
        continue;
      const double sign = ((power / 2) % 2 == 0 ? 1.0 : -1.0) * (l % 2 == 0 ? 1.0 : -1.0);
      q[power / 2] += sign * n[k] * d[l];
    }
  }
  q = trimmed(q);
  out.min_real_part = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 400; ++i) {
    const double w = std::pow(10.0, -4.0 + 10.0 * i / 400.0);
    out.min_real_part =
        std::min(out.min_real_part, (evaluate(n, {0.0, w}) / evaluate(d, {0.0, w})).real());
  }
  if (!(q[0] > 0.0)) {
    out.reason = "Re H(j0) <= 0";
    return out;
  }
  if (q.size() > 1) {
    for (const auto& root : roots(q)) {
      if (std::isnan(root.real())) {
        out.reason = "the roots of Re H(jw) could not be computed";
        return out;
      }
      if (std::abs(root.imag()) <= 1e-9 * std::max(1.0, std::abs(root)) && root.real() >= 0.0) {
        out.reason = "Re H(jw) vanishes at w = " + std::to_string(std::sqrt(root.real()));
        return out;
      }
    }
    if (!(q[q.size() - 1] > 0.0)) {
      out.reason = "Re H(jw) is negative at high frequency";
      return out;
    }
  }
  if (relative_degree == 1 && q.size() - 1 != d.size() - 2) {
    // The w^2 Re H(jw) limit is the leading coefficient of q, which must be of degree deg D - 1.
    out.reason = "lim w^2 Re H(jw) is not positive";
    return out;
  }
  out.strictly_positive_real = true;
  return out;
}

}  // namespace afc::design
