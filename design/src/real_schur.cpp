#include "real_schur.hpp"

#include <algorithm>
#include <string>
#include <vector>

// LAPACK's real Schur factorisation (blocked, several times faster than Eigen::RealSchur for
// n >~ 20). LOGICAL is int with gfortran; a hidden length follows each CHARACTER argument.
extern "C" void dgees_(const char* jobvs, const char* sort,
                       int (*select)(const double*, const double*), const int* n, double* a,
                       const int* lda, int* sdim, double* wr, double* wi, double* vs,
                       const int* ldvs, double* work, const int* lwork, int* bwork, int* info,
                       std::size_t, std::size_t);

namespace afc::design::detail {

RealSchurForm real_schur(const Eigen::MatrixXd& a) {
  RealSchurForm f;
  const int n = static_cast<int>(a.rows());
  f.t = a;
  f.u.resize(a.rows(), a.rows());
  int sdim = 0, info = 0, lwork = -1;
  std::vector<double> wr(static_cast<std::size_t>(n)), wi(static_cast<std::size_t>(n));
  double query = 0.0;
  dgees_("V", "N", nullptr, &n, f.t.data(), &n, &sdim, wr.data(), wi.data(), f.u.data(), &n, &query,
         &lwork, nullptr, &info, 1, 1);
  lwork = std::max(1, static_cast<int>(query));
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgees_("V", "N", nullptr, &n, f.t.data(), &n, &sdim, wr.data(), wi.data(), f.u.data(), &n,
         work.data(), &lwork, nullptr, &info, 1, 1);
  if (info != 0)
    return f;
  // dgees returns the standardised form: 2x2 blocks with equal diagonal entries and a complex
  // pair, 1x1 blocks for real eigenvalues, and exact zeros below the blocks.
  for (Eigen::Index i = 0; i < a.rows();) {
    const bool pair = i + 1 < a.rows() && f.t(i + 1, i) != 0.0;
    f.blocks.push_back({i, pair ? 2 : 1});
    f.eigenvalues.emplace_back(wr[static_cast<std::size_t>(i)], wi[static_cast<std::size_t>(i)]);
    if (pair)
      f.eigenvalues.emplace_back(wr[static_cast<std::size_t>(i + 1)],
                                 wi[static_cast<std::size_t>(i + 1)]);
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
