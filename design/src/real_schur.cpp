#include "real_schur.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "matrix_checks.hpp"
#include "small_schur.hpp"

// LAPACK's real Schur factorisation (blocked, several times faster than Eigen::RealSchur for
// n >~ 20). LOGICAL is int with gfortran; a hidden length follows each CHARACTER argument.
extern "C" void dgees_(const char* jobvs, const char* sort,
                       int (*select)(const double*, const double*), const int* n, double* a,
                       const int* lda, int* sdim, double* wr, double* wi, double* vs,
                       const int* ldvs, double* work, const int* lwork, int* bwork, int* info,
                       std::size_t, std::size_t);
extern "C" void dgeev_(const char* jobvl, const char* jobvr, const int* n, double* a,
                       const int* lda, double* wr, double* wi, double* vl, const int* ldvl,
                       double* vr, const int* ldvr, double* work, const int* lwork, int* info,
                       std::size_t, std::size_t);

namespace afc::design::detail {

namespace {

bool upper_triangular(const Eigen::MatrixXd& a) {
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = j + 1; i < a.rows(); ++i)
      if (a(i, j) != 0.0)
        return false;
  return true;
}

}  // namespace

RealSchurForm real_schur(const Eigen::MatrixXd& a) {
  RealSchurForm f;
  const int n = static_cast<int>(a.rows());
  if (upper_triangular(a)) {
    // Already a real Schur form with 1 x 1 blocks: dgees would spend its Hessenberg reduction,
    // orthogonal factor and QR sweeps to return it unchanged, and the callers their congruences
    // with U = I (skipping both cut the benchmark's triangular Lyapunov equation of order 50
    // from 1.03 to 0.54-0.58 of SLICOT's time, measured).
    f.t = a;
    f.u = Eigen::MatrixXd::Identity(n, n);
    f.identity_u = true;
    f.blocks.reserve(static_cast<std::size_t>(n));
    f.eigenvalues.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      f.blocks.push_back({i, 1});
      f.eigenvalues.emplace_back(a(i, i), 0.0);
    }
    f.ok = true;
    return f;
  }
  f.t = a;
  f.u.resize(a.rows(), a.rows());
  int sdim = 0, info = 0;
  // Up to order 32 the small-matrix routines (see small_schur.hpp); LAPACK when they decline.
  std::unique_ptr<double[]> buffer;  // not value-initialised: LAPACK writes before it reads
  double small_wr[kSmallSchurMaxOrder], small_wi[kSmallSchurMaxOrder];
  const bool small =
      n <= kSmallSchurMaxOrder &&
      small_real_schur(n, f.t.data(), f.u.data(), small_wr, small_wi, false, nullptr);
  const double* wr = small_wr;
  const double* wi = small_wi;
  if (!small) {
    if (n <= kSmallSchurMaxOrder)
      f.t = a;
    int lwork = workspace_without_query(n);
    if (n > kSkipWorkspaceQueryUpTo) {
      double query = 0.0, unused_wr = 0.0, unused_wi = 0.0;
      const int ask = -1;
      dgees_("V", "N", nullptr, &n, f.t.data(), &n, &sdim, &unused_wr, &unused_wi, f.u.data(), &n,
             &query, &ask, nullptr, &info, 1, 1);
      lwork = std::max(lwork, static_cast<int>(query));
    }
    // One allocation: real parts, imaginary parts, then the workspace.
    buffer.reset(new double[static_cast<std::size_t>(2 * n + lwork)]);
    double* lapack_wr = buffer.get();
    double* lapack_wi = lapack_wr + n;
    dgees_("V", "N", nullptr, &n, f.t.data(), &n, &sdim, lapack_wr, lapack_wi, f.u.data(), &n,
           lapack_wi + n, &lwork, nullptr, &info, 1, 1);
    if (info != 0)
      return f;
    wr = lapack_wr;
    wi = lapack_wi;
  }
  // Both return the standardised form: 2x2 blocks with equal diagonal entries and a complex
  // pair, 1x1 blocks for real eigenvalues, and exact zeros below the blocks.
  f.blocks.reserve(static_cast<std::size_t>(n));
  f.eigenvalues.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n;) {
    const bool pair = i + 1 < n && f.t(i + 1, i) != 0.0;
    f.blocks.push_back({i, pair ? 2 : 1});
    f.eigenvalues.emplace_back(wr[i], wi[i]);
    if (pair)
      f.eigenvalues.emplace_back(wr[i + 1], wi[i + 1]);
    i += pair ? 2 : 1;
  }
  f.ok = true;
  return f;
}

std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& m) {
  const int n = static_cast<int>(m.rows()), one = 1;
  std::vector<std::complex<double>> values;
  values.reserve(static_cast<std::size_t>(n));
  if (n <= kSmallSchurMaxOrder) {
    double copy[kSmallSchurMaxOrder * kSmallSchurMaxOrder];
    double wr[kSmallSchurMaxOrder], wi[kSmallSchurMaxOrder];
    std::copy(m.data(), m.data() + n * n, copy);
    if (small_real_schur(n, copy, nullptr, wr, wi, false, nullptr)) {
      for (int i = 0; i < n; ++i)
        values.emplace_back(wr[i], wi[i]);
      return values;
    }
  }
  // LAPACK dgeev without vectors.
  Eigen::MatrixXd a = m;
  std::vector<double> wr(static_cast<std::size_t>(n)), wi(static_cast<std::size_t>(n));
  double query = 0.0, unused = 0.0;
  int lwork = workspace_without_query(n), info = 0;
  if (n > kSkipWorkspaceQueryUpTo) {
    const int ask = -1;
    dgeev_("N", "N", &n, a.data(), &n, wr.data(), wi.data(), &unused, &one, &unused, &one, &query,
           &ask, &info, 1, 1);
    lwork = std::max(lwork, static_cast<int>(query));
  }
  std::vector<double> work(static_cast<std::size_t>(lwork));
  dgeev_("N", "N", &n, a.data(), &n, wr.data(), wi.data(), &unused, &one, &unused, &one,
         work.data(), &lwork, &info, 1, 1);
  if (info != 0) {  // not converged: NaN, which fails every stability test
    values.assign(static_cast<std::size_t>(n), {std::numeric_limits<double>::quiet_NaN(), 0.0});
    return values;
  }
  for (int i = 0; i < n; ++i)
    values.emplace_back(wr[static_cast<std::size_t>(i)], wi[static_cast<std::size_t>(i)]);
  return values;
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
  if (!all_finite(a) || !all_finite(q))
    return "A and Q must be finite (found NaN or Inf)";
  if (asymmetry(q) > 1e-14 * std::max(1.0, q.norm()) * static_cast<double>(n))
    return "Q must be symmetric";
  return {};
}

}  // namespace afc::design::detail
