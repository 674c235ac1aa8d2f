// afc's matrix-equation solvers against SLICOT (SB03MD for Lyapunov, SB02MD for CARE/DARE) in
// the same run, on a generated suite. Prints, per problem, both relative residuals (computed by the
// same formula) and the time ratio afc/SLICOT (CPU time per call, fastest of 5 alternating
// rounds), then a summary line. docs/performance.md keeps the table. Arguments, if any, select
// problems by name (substrings), e.g. `solvers_vs_slicot "CAREX 2.3" "DAREX 2.1"`.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "afc/design/lyapunov.hpp"
#include "afc/design/riccati.hpp"

extern "C" {
void sb03md_(const char* dico, const char* job, const char* fact, const char* trana, const int* n,
             double* a, const int* lda, double* u, const int* ldu, double* c, const int* ldc,
             double* scale, double* sep, double* ferr, double* wr, double* wi, int* iwork,
             double* dwork, const int* ldwork, int* info, std::size_t, std::size_t, std::size_t,
             std::size_t);
void sb02md_(const char* dico, const char* hinv, const char* uplo, const char* scal,
             const char* sort, const int* n, double* a, const int* lda, double* g, const int* ldg,
             double* q, const int* ldq, double* rcond, double* wr, double* wi, double* s,
             const int* lds, double* u, const int* ldu, int* iwork, double* dwork,
             const int* ldwork, int* bwork, int* info, std::size_t, std::size_t, std::size_t,
             std::size_t, std::size_t);
// The benchmark generators of the collections (Abels & Benner, CAREX / DAREX), as SLICOT ships
// them.
void bb01ad_(const char* def, int* nr, double* dpar, int* ipar, int* bpar, char* chpar, int* vec,
             int* n, int* m, int* p, double* a, const int* lda, double* b, const int* ldb,
             double* c, const int* ldc, double* g, const int* ldg, double* q, const int* ldq,
             double* x, const int* ldx, double* dwork, const int* ldwork, int* info, std::size_t,
             std::size_t);
void bb02ad_(const char* def, int* nr, double* dpar, int* ipar, int* bpar, char* chpar, int* vec,
             int* n, int* m, int* p, double* a, const int* lda, double* b, const int* ldb,
             double* c, const int* ldc, double* q, const int* ldq, double* r, const int* ldr,
             double* s, const int* lds, double* x, const int* ldx, double* dwork, const int* ldwork,
             int* info, std::size_t, std::size_t);
}

namespace {

using Eigen::MatrixXd;

// SB03MD with JOB = 'X': A^T X + X A = scale C (continuous) or A^T X A - X = scale C (discrete).
bool slicot_lyapunov(bool discrete, const MatrixXd& a, const MatrixXd& q, MatrixXd& x) {
  const int n = static_cast<int>(a.rows());
  MatrixXd aa = a, u(n, n);
  x = -q;
  double scale = 1.0, sep = 0.0, ferr = 0.0;
  std::vector<double> wr(n), wi(n), work(static_cast<std::size_t>(2 * n * n + 8 * n));
  std::vector<int> iwork(static_cast<std::size_t>(n * n + 1));
  const int ldwork = static_cast<int>(work.size());
  int info = 0;
  sb03md_(discrete ? "D" : "C", "X", "N", "N", &n, aa.data(), &n, u.data(), &n, x.data(), &n,
          &scale, &sep, &ferr, wr.data(), wi.data(), iwork.data(), work.data(), &ldwork, &info, 1,
          1, 1, 1);
  if (info != 0 && info != n + 1)
    return false;
  x /= scale;
  return x.allFinite();
}

// SB02MD (Laub's Schur method, with scaling): X overwrites Q.
bool slicot_riccati(bool discrete, const MatrixXd& a, const MatrixXd& g, const MatrixXd& q,
                    MatrixXd& x) {
  const int n = static_cast<int>(a.rows()), m = 2 * n;
  MatrixXd aa = a, gg = g, s(m, m), u(m, m);
  x = q;
  double rcond = 0.0;
  std::vector<double> wr(m), wi(m), work(static_cast<std::size_t>(16 * n + 16));
  std::vector<int> iwork(m), bwork(m);
  const int ldwork = static_cast<int>(work.size());
  int info = 0;
  sb02md_(discrete ? "D" : "C", "D", "U", "G", "S", &n, aa.data(), &n, gg.data(), &n, x.data(), &n,
          &rcond, wr.data(), wi.data(), s.data(), &m, u.data(), &m, iwork.data(), work.data(),
          &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1);
  if (info != 0)
    return false;
  x = 0.5 * (x + x.transpose());
  return x.allFinite();
}

// CPU time of this thread: with OPENBLAS_NUM_THREADS=1 all the work of a solve runs here, and
// time the scheduler gives to other processes on a loaded machine is not counted.
double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Mean time of one call over at least `window` seconds of calls.
double seconds_per_call(const std::function<void()>& f, double window) {
  int calls = 0;
  const double start = thread_seconds();
  double elapsed = 0.0;
  do {
    f();
    ++calls;
    elapsed = thread_seconds() - start;
  } while (elapsed < window && calls < 100000);
  return elapsed / calls;
}

// afc's and SLICOT's time per call, measured in alternating rounds (so that a slow phase of the
// machine hits both) and taking each one's fastest round.
constexpr int kRounds = 5;
constexpr double kRoundSeconds = 0.01;
std::pair<double, double> seconds_per_call(const std::function<void()>& ours,
                                           const std::function<void()>& theirs) {
  double best_ours = INFINITY, best_theirs = INFINITY;
  for (int round = 0; round < kRounds; ++round) {
    best_ours = std::min(best_ours, seconds_per_call(ours, kRoundSeconds));
    best_theirs = std::min(best_theirs, seconds_per_call(theirs, kRoundSeconds));
  }
  return {best_ours, best_theirs};
}

MatrixXd random_matrix(int rows, int cols, std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> normal;
  MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      m(i, j) = scale * normal(rng);
  return m;
}

MatrixXd shifted_stable(int n, std::mt19937& rng, double margin) {
  MatrixXd a = random_matrix(n, n, rng, 1.0 / std::sqrt(n));
  const double abscissa = Eigen::EigenSolver<MatrixXd>(a, false).eigenvalues().real().maxCoeff();
  return a - (abscissa + margin) * MatrixXd::Identity(n, n);
}

struct Row {
  std::string name;
  bool afc_ok, slicot_ok;
  double afc_residual, slicot_residual, ratio;
};

std::vector<Row> rows;

// Problems named on the command line (substrings); empty runs the whole suite. The random
// problems are generated either way, so a selected problem is the same as in a full run.
std::vector<std::string> selected;

bool wanted(const std::string& name) {
  if (selected.empty())
    return true;
  return std::any_of(selected.begin(), selected.end(),
                     [&](const std::string& s) { return name.find(s) != std::string::npos; });
}

void record(const std::string& name, bool afc_ok, double afc_res, bool sl_ok, double sl_res,
            double t_afc, double t_sl) {
  rows.push_back({name, afc_ok, sl_ok, afc_res, sl_res, t_afc / t_sl});
  char ours[32] = "error", theirs[32] = "error";
  if (afc_ok)
    std::snprintf(ours, sizeof ours, "%.2e", afc_res);
  if (sl_ok)
    std::snprintf(theirs, sizeof theirs, "%.2e", sl_res);
  std::printf("%-34s %12s %12s %9.2f\n", name.c_str(), ours, theirs, t_afc / t_sl);
}

void lyapunov_case(const std::string& name, bool discrete, const MatrixXd& a, const MatrixXd& q) {
  if (!wanted(name))
    return;
  afc::design::LyapunovResult ours;
  MatrixXd theirs;
  bool sl_ok = false;
  const auto [t_afc, t_sl] = seconds_per_call(
      [&] {
        ours = discrete ? afc::design::solve_discrete_lyapunov(a, q)
                        : afc::design::solve_continuous_lyapunov(a, q);
      },
      [&] { sl_ok = slicot_lyapunov(discrete, a, q, theirs); });
  auto residual = [&](const MatrixXd& x) {
    return discrete ? afc::design::discrete_lyapunov_residual(a, q, x)
                    : afc::design::continuous_lyapunov_residual(a, q, x);
  };
  record(name, ours.ok(), ours.ok() ? residual(ours.x) : 0.0, sl_ok, sl_ok ? residual(theirs) : 0.0,
         t_afc, t_sl);
}

// The stabilising solution is asked for: say so when SLICOT's X leaves A - G X unstable (its
// residual may still be small; the row then compares times to a wrong answer).
void report_unstabilised(const MatrixXd& a, const MatrixXd& g, const MatrixXd& x) {
  const double abscissa =
      Eigen::EigenSolver<MatrixXd>(a - g * x, false).eigenvalues().real().maxCoeff();
  if (!(abscissa < 0.0))
    std::printf("    SLICOT's X does not stabilise A - G X (max Re lambda = %.3g)\n", abscissa);
}

void care_case(const std::string& name, const MatrixXd& a, const MatrixXd& b, const MatrixXd& q) {
  if (!wanted(name))
    return;
  const MatrixXd r = MatrixXd::Identity(b.cols(), b.cols());
  const MatrixXd g = b * b.transpose();
  afc::design::RiccatiResult ours;
  MatrixXd theirs;
  bool sl_ok = false;
  const auto [t_afc, t_sl] =
      seconds_per_call([&] { ours = afc::design::solve_care(a, b, q, r); },
                       [&] { sl_ok = slicot_riccati(false, a, g, q, theirs); });
  record(name, ours.ok(), ours.ok() ? afc::design::care_residual(a, g, q, ours.x) : 0.0, sl_ok,
         sl_ok ? afc::design::care_residual(a, g, q, theirs) : 0.0, t_afc, t_sl);
  if (sl_ok)
    report_unstabilised(a, g, theirs);
}

void dare_case(const std::string& name, const MatrixXd& a, const MatrixXd& b, const MatrixXd& q) {
  if (!wanted(name))
    return;
  const MatrixXd r = MatrixXd::Identity(b.cols(), b.cols());
  afc::design::RiccatiResult ours;
  MatrixXd theirs;
  bool sl_ok = false;
  const MatrixXd g = b * b.transpose();
  const auto [t_afc, t_sl] =
      seconds_per_call([&] { ours = afc::design::solve_dare(a, b, q, r); },
                       [&] { sl_ok = slicot_riccati(true, a, g, q, theirs); });
  record(name, ours.ok(), ours.ok() ? afc::design::dare_residual(a, b, q, r, ours.x) : 0.0, sl_ok,
         sl_ok ? afc::design::dare_residual(a, b, q, r, theirs) : 0.0, t_afc, t_sl);
}

// Storage large enough for every example of both collections at its default size.
constexpr int kMaxOrder = 1000;

struct Generated {
  bool ok = false;
  std::string note;
  MatrixXd a, b, g, q, r, s, x;
  bool exact = false;
};

// The leading height x width block of a Fortran array with leading dimension kMaxOrder.
MatrixXd column_major(const std::vector<double>& v, int height, int width) {
  return MatrixXd(Eigen::Map<const MatrixXd, 0, Eigen::OuterStride<>>(
      v.data(), height, width, Eigen::OuterStride<>(kMaxOrder)));
}

std::string trimmed(const char* text, std::size_t length) {
  std::string s(text, length);
  const auto end = s.find_last_not_of(' ');
  return end == std::string::npos ? "" : s.substr(0, end + 1);
}

// CAREX example group.index with its default parameters: G and Q in full storage.
Generated carex(int group, int index) {
  Generated e;
  int nr[2] = {group, index}, ipar[3] = {0, 0, 0}, bpar[6] = {1, 1, 1, 1, 1, 1}, vec[9] = {};
  double dpar[7] = {};
  char chpar[255];
  std::fill(chpar, chpar + 255, ' ');
  int n = 0, m = 0, p = 0, info = 0;
  const int ld = kMaxOrder, ldwork = kMaxOrder * kMaxOrder * 4;
  std::vector<double> a(ld * ld), b(ld * ld), c(ld * ld), g(ld * ld), q(ld * ld), x(ld * ld),
      work(static_cast<std::size_t>(ldwork));
  bb01ad_("D", nr, dpar, ipar, bpar, chpar, vec, &n, &m, &p, a.data(), &ld, b.data(), &ld, c.data(),
          &ld, g.data(), &ld, q.data(), &ld, x.data(), &ld, work.data(), &ldwork, &info, 1, 255);
  e.note = trimmed(chpar, 60);
  if (info != 0 || n <= 0)
    return e;

  e.a = column_major(a, n, n);
  e.g = column_major(g, n, n);
  e.q = column_major(q, n, n);
  e.exact = vec[8] != 0;
  if (e.exact)
    e.x = column_major(x, n, n);
  e.ok = true;
  return e;
}

// DAREX example group.index: A, B, R, Q and S (full storage). Cross terms S are folded into
// A - B R^-1 S^T and Q - S R^-1 S^T when R is invertible.
Generated darex(int group, int index) {
  Generated e;
  int nr[2] = {group, index}, ipar[3] = {0, 0, 0}, bpar[7] = {1, 1, 1, 0, 1, 1, 1}, vec[10] = {};
  double dpar[4] = {};
  char chpar[255];
  std::fill(chpar, chpar + 255, ' ');
  int n = 0, m = 0, p = 0, info = 0;
  const int ld = kMaxOrder, ldwork = kMaxOrder * kMaxOrder;
  std::vector<double> a(ld * ld), b(ld * ld), c(ld * ld), q(ld * ld), r(ld * ld), s(ld * ld),
      x(ld * ld), work(static_cast<std::size_t>(ldwork));
  bb02ad_("D", nr, dpar, ipar, bpar, chpar, vec, &n, &m, &p, a.data(), &ld, b.data(), &ld, c.data(),
          &ld, q.data(), &ld, r.data(), &ld, s.data(), &ld, x.data(), &ld, work.data(), &ldwork,
          &info, 1, 255);
  e.note = trimmed(chpar, 60);
  if (info != 0 || n <= 0)
    return e;

  e.a = column_major(a, n, n);
  e.b = column_major(b, n, m);
  e.q = column_major(q, n, n);
  e.r = column_major(r, m, m);
  e.s = column_major(s, n, m);
  e.exact = vec[9] != 0;
  if (e.exact)
    e.x = column_major(x, n, n);
  e.ok = true;
  return e;
}

void carex_case(int group, int index) {
  const Generated e = carex(group, index);
  char name[64];
  std::snprintf(name, sizeof name, "CAREX %d.%d (n=%d)", group, index,
                e.ok ? static_cast<int>(e.a.rows()) : 0);
  if (!wanted(name))
    return;
  if (!e.ok) {
    std::printf("%-34s (not generated: needs a data file)\n", name);
    return;
  }
  afc::design::RiccatiResult ours;
  MatrixXd theirs;
  bool sl_ok = false;
  const auto [t_afc, t_sl] =
      seconds_per_call([&] { ours = afc::design::solve_care_with_g(e.a, e.g, e.q); },
                       [&] { sl_ok = slicot_riccati(false, e.a, e.g, e.q, theirs); });
  record(name, ours.ok(), ours.ok() ? afc::design::care_residual(e.a, e.g, e.q, ours.x) : 0.0,
         sl_ok, sl_ok ? afc::design::care_residual(e.a, e.g, e.q, theirs) : 0.0, t_afc, t_sl);
  if (!ours.ok())
    std::printf("    afc: %s\n", ours.reason.c_str());
  if (sl_ok)
    report_unstabilised(e.a, e.g, theirs);
  if (e.exact) {
    const double scale = std::max(e.x.norm(), 1e-300);
    std::printf("    exact X known: afc error %.2e, SLICOT error %.2e (relative, Frobenius)\n",
                ours.ok() ? (ours.x - e.x).norm() / scale : NAN,
                sl_ok ? (theirs - e.x).norm() / scale : NAN);
  }
}

void darex_case(int group, int index) {
  Generated e = darex(group, index);
  char name[64];
  std::snprintf(name, sizeof name, "DAREX %d.%d (n=%d)", group, index,
                e.ok ? static_cast<int>(e.a.rows()) : 0);
  if (!wanted(name))
    return;
  if (!e.ok) {
    std::printf("%-34s (not generated: needs a data file)\n", name);
    return;
  }
  const Eigen::LDLT<MatrixXd> r_factor(e.r);
  const bool r_invertible = r_factor.info() == Eigen::Success && r_factor.isPositive() &&
                            r_factor.vectorD().minCoeff() > 1e-14 * std::max(1.0, e.r.norm());
  if (!r_invertible) {
    std::printf("%-34s (R singular: outside afc's DARE form, which needs R > 0)\n", name);
    return;
  }
  if (e.s.norm() > 0.0) {
    e.a -= e.b * r_factor.solve(e.s.transpose());
    e.q -= e.s * r_factor.solve(e.s.transpose());
  }
  const MatrixXd g = e.b * r_factor.solve(e.b.transpose());
  afc::design::RiccatiResult ours;
  MatrixXd theirs;
  bool sl_ok = false;
  const auto [t_afc, t_sl] =
      seconds_per_call([&] { ours = afc::design::solve_dare(e.a, e.b, e.q, e.r); },
                       [&] { sl_ok = slicot_riccati(true, e.a, g, e.q, theirs); });
  record(name, ours.ok(), ours.ok() ? afc::design::dare_residual(e.a, e.b, e.q, e.r, ours.x) : 0.0,
         sl_ok, sl_ok ? afc::design::dare_residual(e.a, e.b, e.q, e.r, theirs) : 0.0, t_afc, t_sl);
  if (!ours.ok())
    std::printf("    afc: %s\n", ours.reason.c_str());
  if (e.exact) {
    const double scale = std::max(e.x.norm(), 1e-300);
    std::printf("    exact X known: afc error %.2e, SLICOT error %.2e (relative, Frobenius)\n",
                ours.ok() ? (ours.x - e.x).norm() / scale : NAN,
                sl_ok ? (theirs - e.x).norm() / scale : NAN);
  }
}

}  // namespace

int main(int argc, char** argv) {
  selected.assign(argv + 1, argv + argc);
  const char* threads = std::getenv("OPENBLAS_NUM_THREADS");
  if (threads == nullptr || std::string(threads) != "1")
    std::printf(
        "note: set OPENBLAS_NUM_THREADS=1; the times are CPU times of the calling thread\n");
  std::printf("%-34s %12s %12s %9s\n", "problem", "afc resid", "SLICOT resid", "t afc/SL");
  std::mt19937 rng(2026);
  for (int n : {2, 5, 10, 20, 50, 100, 200}) {
    const MatrixXd q = MatrixXd::Identity(n, n);
    lyapunov_case("lyap random n=" + std::to_string(n), false, shifted_stable(n, rng, 0.5), q);
  }
  for (int n : {10, 50}) {
    // Ill-conditioned: eigenvalues clustered near the axis, strongly non-normal.
    MatrixXd a = -0.05 * MatrixXd::Identity(n, n) +
                 MatrixXd(random_matrix(n, n, rng, 0.2).triangularView<Eigen::StrictlyUpper>());
    lyapunov_case("lyap non-normal n=" + std::to_string(n), false, a, MatrixXd::Identity(n, n));
    // Badly scaled: D A D^{-1} with D spanning 8 decades.
    Eigen::VectorXd d(n);
    for (int i = 0; i < n; ++i)
      d[i] = std::pow(10.0, 8.0 * i / (n - 1));
    const MatrixXd scaled =
        d.asDiagonal() * shifted_stable(n, rng, 0.5) * d.cwiseInverse().asDiagonal();
    lyapunov_case("lyap badly scaled n=" + std::to_string(n), false, scaled,
                  MatrixXd::Identity(n, n));
  }
  for (int n : {2, 10, 50, 100}) {
    MatrixXd a = random_matrix(n, n, rng, 1.0 / std::sqrt(n));
    const double radius =
        Eigen::EigenSolver<MatrixXd>(a, false).eigenvalues().cwiseAbs().maxCoeff();
    lyapunov_case("dlyap random n=" + std::to_string(n), true, a * (0.95 / radius),
                  MatrixXd::Identity(n, n));
  }
  for (int n : {2, 10, 50, 100}) {
    const MatrixXd c = random_matrix(n, n, rng, 1.0 / std::sqrt(n));
    care_case("care random n=" + std::to_string(n), random_matrix(n, n, rng, 1.0 / std::sqrt(n)),
              random_matrix(n, 3, rng), c.transpose() * c);
  }
  // Laub 1979 example 1: X = [2 1; 1 2].
  care_case("care double integrator", (MatrixXd(2, 2) << 0, 1, 0, 0).finished(),
            (MatrixXd(2, 1) << 0, 1).finished(), (MatrixXd(2, 2) << 1, 0, 0, 2).finished());
  // Nearly unstabilisable: the unstable mode is reached through eps only.
  for (double eps : {1e-2, 1e-4, 1e-6}) {
    char name[64];
    std::snprintf(name, sizeof name, "care nearly unstabilisable %.0e", eps);
    care_case(name, (MatrixXd(2, 2) << 1, 0, 0, -1).finished(),
              (MatrixXd(2, 1) << eps, 1).finished(), MatrixXd::Identity(2, 2));
  }
  // Nearly undetectable and unstabilisable at n = 40: a mode -1e-5 +- 2i that no input reaches
  // and Q does not weight leaves Hamiltonian eigenvalues 1e-5 from the axis, where the sign
  // function stalls and afc falls back to the Schur method (its worst case).
  {
    const int n = 40;
    std::mt19937 damped_rng(40);  // its own stream: the problems after it stay as they were
    MatrixXd a = random_matrix(n, n, damped_rng, 1.0 / std::sqrt(n));
    a.topRows(2).setZero();
    a.leftCols(2).setZero();
    a(0, 0) = a(1, 1) = -1e-5;
    a(0, 1) = 2.0;
    a(1, 0) = -2.0;
    MatrixXd b = random_matrix(n, 2, damped_rng);
    b.topRows(2).setZero();
    MatrixXd q = MatrixXd::Identity(n, n);
    q(0, 0) = q(1, 1) = 0.0;
    care_case("care lightly damped n=40", a, b, q);
  }
  // A stabilisable CARE at the largest order of the suite: stable A plus 0.4 I (some unstable
  // modes), n / 4 inputs, Q = C^T C + 1e-3 I. Its own random stream.
  {
    const int n = 200;
    std::mt19937 large_rng(200);
    const MatrixXd a = shifted_stable(n, large_rng, 0.2) + 0.4 * MatrixXd::Identity(n, n);
    const MatrixXd b = random_matrix(n, n / 4, large_rng);
    const MatrixXd c = random_matrix(n, n, large_rng, 1.0 / std::sqrt(n));
    care_case("care random n=200", a, b, c.transpose() * c + 1e-3 * MatrixXd::Identity(n, n));
  }
  for (int n : {2, 10, 50}) {
    dare_case("dare random n=" + std::to_string(n), random_matrix(n, n, rng, 1.0 / std::sqrt(n)),
              random_matrix(n, 2, rng), MatrixXd::Identity(n, n));
  }
  // The benchmark collections at their default parameters: CAREX groups of 6, 9, 2 and 4
  // examples, DAREX groups of 13, 5, 0 and 1.
  const int carex_sizes[4] = {6, 9, 2, 4}, darex_sizes[4] = {13, 5, 0, 1};
  for (int group = 1; group <= 4; ++group)
    for (int index = 1; index <= carex_sizes[group - 1]; ++index)
      carex_case(group, index);
  for (int group = 1; group <= 4; ++group)
    for (int index = 1; index <= darex_sizes[group - 1]; ++index)
      darex_case(group, index);

  int compared = 0, within = 0, clean = 0, afc_only = 0;
  std::vector<double> ratios;
  for (const Row& r : rows) {
    if (r.slicot_ok) {
      ++compared;
      if (r.afc_ok && r.afc_residual <= 10.0 * std::max(r.slicot_residual, 1e-16))
        ++within;
    }
    if (r.afc_ok || !r.slicot_ok)
      ++clean;
    if (r.afc_ok && !r.slicot_ok)
      ++afc_only;
    // Time is compared only where both solved: an early failure is not a fast solve.
    if (r.afc_ok && r.slicot_ok)
      ratios.push_back(r.ratio);
  }
  if (ratios.empty())
    return 0;
  std::sort(ratios.begin(), ratios.end());
  std::printf(
      "summary: afc residual within 10x of SLICOT on %d of %d problems SLICOT solved; afc solved "
      "%d that SLICOT did not; %d of %d problems solved or cleanly refused by afc; median time "
      "ratio afc/SLICOT %.2f over the %zu both solved\n",
      within, compared, afc_only, clean, static_cast<int>(rows.size()), ratios[ratios.size() / 2],
      ratios.size());
  return 0;
}
