#include "afc/design/hinf_norm.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "real_schur.hpp"

namespace afc::design {

double frequency_response_gain(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                               const Eigen::MatrixXd& c, const Eigen::MatrixXd& d, double omega) {
  using Complex = std::complex<double>;
  const Eigen::Index n = a.rows();
  Eigen::MatrixXcd resolvent = -a.cast<Complex>();
  resolvent.diagonal().array() += Complex(0.0, omega);
  const Eigen::MatrixXcd g =
      c.cast<Complex>() * resolvent.partialPivLu().solve(b.cast<Complex>()) + d.cast<Complex>();
  (void)n;
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(g).singularValues()(0);
}

HInfinityNormResult hinf_norm(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                              const Eigen::MatrixXd& c, const Eigen::MatrixXd& d,
                              double relative_tolerance) {
  HInfinityNormResult out;
  const Eigen::Index n = a.rows(), m = b.cols(), p = c.rows();
  if (n == 0 || a.cols() != n || b.rows() != n || c.cols() != n || d.rows() != p || d.cols() != m ||
      m == 0 || p == 0) {
    out.reason = "sizes must be A n x n, B n x m, C p x n, D p x m";
    return out;
  }
  if (!a.allFinite() || !b.allFinite() || !c.allFinite() || !d.allFinite()) {
    out.reason = "A, B, C, D must be finite";
    return out;
  }
  const std::vector<std::complex<double>> poles = detail::eigenvalues(a);
  double abscissa = -std::numeric_limits<double>::infinity();
  for (const auto& pole : poles)
    abscissa = std::isnan(pole.real()) ? pole.real() : std::max(abscissa, pole.real());
  if (std::isnan(abscissa)) {
    out.reason = "the eigenvalues of A could not be computed (QR iteration did not converge)";
    return out;
  }
  if (!(abscissa < 0.0)) {
    out.reason = "A is not Hurwitz: the H-infinity norm is infinite (or undefined)";
    return out;
  }

  // Initial lower bound: DC, infinity (sigma_max(D)) and the most resonant pole's frequency.
  double gamma = Eigen::JacobiSVD<Eigen::MatrixXd>(d).singularValues()(0);
  double peak = std::numeric_limits<double>::infinity();
  const double dc = frequency_response_gain(a, b, c, d, 0.0);
  if (dc >= gamma)
    gamma = dc, peak = 0.0;
  double resonance = 0.0, best_ratio = -1.0;
  for (const auto& pole : poles) {
    const double ratio = std::abs(pole.imag() / pole.real());
    if (ratio > best_ratio)
      best_ratio = ratio, resonance = std::abs(pole);
  }
  if (resonance > 0.0) {
    const double g = frequency_response_gain(a, b, c, d, resonance);
    if (g > gamma)
      gamma = g, peak = resonance;
  }
  if (!(gamma > 0.0)) {  // G = 0
    out.ok = true;
    return out;
  }

  for (int iteration = 1; iteration <= 100; ++iteration) {
    out.iterations = iteration;
    const double trial = (1.0 + 2.0 * relative_tolerance) * gamma;
    const Eigen::MatrixXd r = trial * trial * Eigen::MatrixXd::Identity(m, m) - d.transpose() * d;
    const Eigen::LLT<Eigen::MatrixXd> r_llt(r);
    const Eigen::MatrixXd r_inv_dt_c = r_llt.solve(d.transpose() * c);
    const Eigen::MatrixXd a_gamma = a + b * r_inv_dt_c;
    Eigen::MatrixXd h(2 * n, 2 * n);
    h << a_gamma, b * r_llt.solve(b.transpose()),
        -c.transpose() * (Eigen::MatrixXd::Identity(p, p) + d * r_llt.solve(d.transpose())) * c,
        -a_gamma.transpose();
    const double scale = std::max(1.0, h.norm());
    std::vector<double> omegas;
    for (const auto& lambda : detail::eigenvalues(h)) {
      if (std::isnan(lambda.real())) {  // not converged: no crossing test is possible
        out.reason = "the Hamiltonian's eigenvalues could not be computed at gamma = " +
                     std::to_string(trial);
        return out;
      }
      if (std::abs(lambda.real()) <= 1e-8 * scale && lambda.imag() >= 0.0)
        omegas.push_back(lambda.imag());
    }
    if (omegas.empty()) {
      out.ok = true;
      out.norm = gamma;
      out.upper_bound = trial;
      out.peak_frequency = std::isfinite(peak) ? peak : 0.0;
      return out;
    }
    std::sort(omegas.begin(), omegas.end());
    // Evaluate at the midpoints of consecutive crossing frequencies (and at a lone crossing).
    std::vector<double> points;
    if (omegas.size() == 1)
      points.push_back(omegas[0]);
    for (std::size_t i = 0; i + 1 < omegas.size(); ++i)
      points.push_back(0.5 * (omegas[i] + omegas[i + 1]));
    bool improved = false;
    for (double w : points) {
      const double g = frequency_response_gain(a, b, c, d, w);
      if (g > gamma)
        gamma = g, peak = w, improved = true;
    }
    if (!improved) {
      // The crossings were numerical noise around the current bound: it is the norm.
      out.ok = true;
      out.norm = gamma;
      out.upper_bound = trial;
      out.peak_frequency = std::isfinite(peak) ? peak : 0.0;
      return out;
    }
  }
  out.reason = "the iteration did not converge in 100 steps";
  return out;
}

}  // namespace afc::design
