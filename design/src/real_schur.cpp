#include "real_schur.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <string>

namespace afc::design::detail {

RealSchurForm real_schur(const Eigen::MatrixXd& a) {
  RealSchurForm f;
  const Eigen::RealSchur<Eigen::MatrixXd> schur(a);
  if (schur.info() != Eigen::Success)
    return f;
  f.t = schur.matrixT();
  f.u = schur.matrixU();
  const Eigen::Index n = a.rows();
  for (Eigen::Index i = 0; i < n;) {
    const bool pair = i + 1 < n && f.t(i + 1, i) != 0.0;
    f.blocks.push_back({i, pair ? 2 : 1});
    if (pair) {
      const double p = f.t(i, i), q = f.t(i, i + 1), r = f.t(i + 1, i), s = f.t(i + 1, i + 1);
      const double half_trace = 0.5 * (p + s);
      const std::complex<double> root =
          std::sqrt(std::complex<double>(0.25 * (p - s) * (p - s) + q * r));
      f.eigenvalues.push_back(half_trace + root);
      f.eigenvalues.push_back(half_trace - root);
    } else {
      f.eigenvalues.emplace_back(f.t(i, i), 0.0);
    }
    i += pair ? 2 : 1;
  }
  f.ok = true;
  return f;
}

std::string check_lyapunov_inputs(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q) {
  const Eigen::Index n = a.rows();
  if (n == 0 || a.cols() != n) {
    return "A must be square and non-empty (got " + std::to_string(a.rows()) + "x" +
           std::to_string(a.cols()) + ")";
  }
  if (q.rows() != n || q.cols() != n) {
    return "Q must be " + std::to_string(n) + "x" + std::to_string(n) + " like A (got " +
           std::to_string(q.rows()) + "x" + std::to_string(q.cols()) + ")";
  }
  if (!a.allFinite() || !q.allFinite())
    return "A and Q must be finite (found NaN or Inf)";
  if ((q - q.transpose()).norm() > 1e-14 * std::max(1.0, q.norm()) * static_cast<double>(n)) {
    return "Q must be symmetric";
  }
  return {};
}

}  // namespace afc::design::detail
