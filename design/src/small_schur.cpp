#include "small_schur.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace afc::design::detail {
namespace {

constexpr double kUlp = std::numeric_limits<double>::epsilon();  // LAPACK's dlamch('P')
constexpr double kSafeMin = std::numeric_limits<double>::min();  // dlamch('S')
constexpr double kSmallNumber = kSafeMin * (kSmallSchurMaxOrder / kUlp);
// Entries outside this range would need the scaling LAPACK does (squares of them overflow or
// vanish in the reflectors); such matrices go to LAPACK.
constexpr double kLargestEntry = 1e150, kSmallestNonzeroEntry = 1e-150;
// dlahqr's exceptional shifts: every 10th iteration without deflation.
constexpr int kExceptionalShiftEvery = 10;

// Column-major m x m array with leading dimension ld (>= m): a whole matrix, or a diagonal
// window of a larger one.
struct Square {
  double* data;
  int m;
  int ld;
  double& operator()(int i, int j) const { return data[i + static_cast<long>(j) * ld]; }
};

double sign_of(double x) {
  return std::copysign(1.0, x);
}

// Householder reflector H = I - tau v v^T (v[0] = 1) with H x = beta e_1, x of length n. On
// return x[0] = beta and x[1..n-1] = v[1..n-1]; tau = 0 (H = I) when x[1..n-1] is zero.
double make_reflector(int n, double* x) {
  double tail = 0.0;
  for (int i = 1; i < n; ++i)
    tail += x[i] * x[i];
  if (tail == 0.0)
    return 0.0;
  const double alpha = x[0];
  const double beta = -std::copysign(std::sqrt(alpha * alpha + tail), alpha);
  const double scale = 1.0 / (alpha - beta);
  for (int i = 1; i < n; ++i)
    x[i] *= scale;
  x[0] = beta;
  return (beta - alpha) / beta;
}

// Rows r..r+n-1, columns c0..c1 of `a` <- H times them (v[0] = 1).
void reflect_rows(Square a, int r, int n, const double* v, double tau, int c0, int c1) {
  for (int j = c0; j <= c1; ++j) {
    double* col = &a(r, j);
    double s = 0.0;
    for (int i = 0; i < n; ++i)
      s += v[i] * col[i];
    s *= tau;
    for (int i = 0; i < n; ++i)
      col[i] -= s * v[i];
  }
}

// Rows r0..r1, columns c..c+n-1 of `a` <- them times H.
void reflect_columns(Square a, int c, int n, const double* v, double tau, int r0, int r1) {
  for (int i = r0; i <= r1; ++i) {
    double s = 0.0;
    for (int j = 0; j < n; ++j)
      s += a(i, c + j) * v[j];
    s *= tau;
    for (int j = 0; j < n; ++j)
      a(i, c + j) -= s * v[j];
  }
}

// Rows p, p+1 (columns c0..c1) <- [cs sn; -sn cs] times them.
void rotate_rows(Square a, int p, double cs, double sn, int c0, int c1) {
  for (int j = c0; j <= c1; ++j) {
    const double x = a(p, j), y = a(p + 1, j);
    a(p, j) = cs * x + sn * y;
    a(p + 1, j) = cs * y - sn * x;
  }
}

// Columns p, p+1 (rows r0..r1) <- them times [cs -sn; sn cs].
void rotate_columns(Square a, int p, double cs, double sn, int r0, int r1) {
  for (int i = r0; i <= r1; ++i) {
    const double x = a(i, p), y = a(i, p + 1);
    a(i, p) = cs * x + sn * y;
    a(i, p + 1) = cs * y - sn * x;
  }
}

struct Rotation {
  double cs = 1.0, sn = 0.0;
};

// The standardisation of a 2 x 2 block [a b; c d] = R^T [a' b'; c' d'] R, R = [cs sn; -sn cs]
// (LAPACK's dlanv2): c' = 0 for real eigenvalues, else a' = d' and b' c' < 0.
Rotation standardise_2x2(double& a, double& b, double& c, double& d) {
  Rotation r;
  if (c == 0.0)
    return r;
  if (b == 0.0) {  // swap rows and columns
    r.cs = 0.0;
    r.sn = 1.0;
    std::swap(a, d);
    b = -c;
    c = 0.0;
    return r;
  }
  if (a - d == 0.0 && sign_of(b) != sign_of(c))
    return r;
  const double difference = a - d;
  double p = 0.5 * difference;
  const double bc_max = std::max(std::abs(b), std::abs(c));
  const double bc_min = std::min(std::abs(b), std::abs(c)) * sign_of(b) * sign_of(c);
  const double scale = std::max(std::abs(p), bc_max);
  double z = (p / scale) * p + (bc_max / scale) * bc_min;
  if (z >= 4.0 * kUlp) {  // real eigenvalues: the Schur factorisation of the block
    z = p + std::copysign(std::sqrt(scale) * std::sqrt(z), p);
    a = d + z;
    d -= (bc_max / z) * bc_min;
    const double tau = std::hypot(c, z);
    r.cs = z / tau;
    r.sn = c / tau;
    b -= c;
    c = 0.0;
    return r;
  }
  // Complex or nearly equal real eigenvalues: a rotation that equalises the diagonal.
  const double sigma = b + c;
  const double tau = std::hypot(sigma, difference);
  r.cs = std::sqrt(0.5 * (1.0 + std::abs(sigma) / tau));
  r.sn = -(p / (tau * r.cs)) * sign_of(sigma);
  const double aa = a * r.cs + b * r.sn, bb = -a * r.sn + b * r.cs;
  const double cc = c * r.cs + d * r.sn, dd = -c * r.sn + d * r.cs;
  a = aa * r.cs + cc * r.sn;
  b = bb * r.cs + dd * r.sn;
  c = -aa * r.sn + cc * r.cs;
  d = -bb * r.sn + dd * r.cs;
  const double mean = 0.5 * (a + d);
  a = d = mean;
  if (c != 0.0) {
    if (b != 0.0) {
      if (sign_of(b) == sign_of(c)) {  // real after all: split the block
        const double sab = std::sqrt(std::abs(b)), sac = std::sqrt(std::abs(c));
        p = std::copysign(sab * sac, c);
        const double t = 1.0 / std::sqrt(std::abs(b + c));
        a = mean + p;
        d = mean - p;
        b -= c;
        c = 0.0;
        const double cs1 = sab * t, sn1 = sac * t;
        const double cs = r.cs * cs1 - r.sn * sn1;
        r.sn = r.cs * sn1 + r.sn * cs1;
        r.cs = cs;
      }
    } else {
      b = -c;
      c = 0.0;
      const double cs = r.cs;
      r.cs = -r.sn;
      r.sn = cs;
    }
  }
  return r;
}

// Standardises the 2 x 2 diagonal block at (k, k) of T, applying its rotation to the rest of
// T's rows k, k+1 (columns up to c1) and columns k, k+1 (rows from r0) and to U's columns.
// False when the block has real eigenvalues (it split into two 1 x 1 blocks).
bool standardise_block(Square t, double* u, int k, int r0, int c1) {
  double a = t(k, k), b = t(k, k + 1), c = t(k + 1, k), d = t(k + 1, k + 1);
  const Rotation r = standardise_2x2(a, b, c, d);
  t(k, k) = a;
  t(k, k + 1) = b;
  t(k + 1, k) = c;
  t(k + 1, k + 1) = d;
  if (k + 2 <= c1)
    rotate_rows(t, k, r.cs, r.sn, k + 2, c1);
  if (r0 <= k - 1)
    rotate_columns(t, k, r.cs, r.sn, r0, k - 1);
  if (u != nullptr)
    rotate_columns(Square{u, t.m, t.m}, k, r.cs, r.sn, 0, t.m - 1);
  return c != 0.0;
}

// Householder reduction to upper Hessenberg form, accumulating the reflectors into U (when
// given; U starts as the identity).
void reduce_to_hessenberg(Square t, double* u) {
  const int m = t.m;
  double v[kSmallSchurMaxOrder];
  for (int k = 0; k + 2 < m; ++k) {
    const int length = m - k - 1;
    for (int i = 0; i < length; ++i)
      v[i] = t(k + 1 + i, k);
    const double tau = make_reflector(length, v);
    if (tau == 0.0)
      continue;
    t(k + 1, k) = v[0];
    for (int i = 1; i < length; ++i)
      t(k + 1 + i, k) = 0.0;
    v[0] = 1.0;
    reflect_rows(t, k + 1, length, v, tau, k + 1, m - 1);
    reflect_columns(t, k + 1, length, v, tau, 0, m - 1);
    if (u != nullptr)
      reflect_columns(Square{u, m, m}, k + 1, length, v, tau, 0, m - 1);
  }
}

// The row l of the lowest negligible subdiagonal entry t(l, l-1) in rows lo+1..hi (dlahqr's
// test, Ahues & Tisseur's refinement of |h(k,k-1)| <= ulp (|h(k-1,k-1)| + |h(k,k)|)); lo when
// there is none.
int deflation_row(Square t, int lo, int hi) {
  for (int k = hi; k > lo; --k) {
    const double sub = std::abs(t(k, k - 1));
    if (sub <= kSmallNumber)
      return k;
    double test = std::abs(t(k - 1, k - 1)) + std::abs(t(k, k));
    if (test == 0.0) {
      if (k - 2 >= lo)
        test += std::abs(t(k - 1, k - 2));
      if (k + 1 <= hi)
        test += std::abs(t(k + 1, k));
    }
    if (sub <= kUlp * test) {
      const double super = std::abs(t(k - 1, k));
      const double ab = std::max(sub, super), ba = std::min(sub, super);
      const double gap = std::abs(t(k - 1, k - 1) - t(k, k));
      const double aa = std::max(std::abs(t(k, k)), gap), bb = std::min(std::abs(t(k, k)), gap);
      const double s = aa + ab;
      if (ba * (ab / s) <= std::max(kSmallNumber, kUlp * (bb * (aa / s))))
        return k;
    }
  }
  return lo;
}

// One Francis double-shift QR sweep over the active window lo..hi (hi - lo >= 2) with the two
// shifts given by the eigenvalues of [h11 h12; h21 h22] (dlahqr's choice: a complex pair, or
// twice the real eigenvalue closer to h22). Rows r0.. and columns ..c1 of T are updated.
void francis_sweep(Square t, double* u, int lo, int hi, int r0, int c1, double h11, double h12,
                   double h21, double h22) {
  double rt1r = 0.0, rt1i = 0.0, rt2r = 0.0, rt2i = 0.0;
  const double s = std::abs(h11) + std::abs(h12) + std::abs(h21) + std::abs(h22);
  if (s != 0.0) {
    h11 /= s;
    h21 /= s;
    h12 /= s;
    h22 /= s;
    const double trace = 0.5 * (h11 + h22);
    const double det = (h11 - trace) * (h22 - trace) - h12 * h21;
    const double root = std::sqrt(std::abs(det));
    if (det >= 0.0) {
      rt1r = rt2r = trace * s;
      rt1i = root * s;
      rt2i = -rt1i;
    } else {
      const double first = trace + root, second = trace - root;
      rt1r = rt2r = (std::abs(first - h22) <= std::abs(second - h22) ? first : second) * s;
    }
  }
  // First column of (H - s1 I)(H - s2 I), scaled.
  double v[3];
  {
    const double scale = std::abs(t(lo, lo) - rt2r) + std::abs(rt2i) + std::abs(t(lo + 1, lo));
    const double h21s = t(lo + 1, lo) / scale;
    v[0] = h21s * t(lo, lo + 1) + (t(lo, lo) - rt1r) * ((t(lo, lo) - rt2r) / scale) -
           rt1i * (rt2i / scale);
    v[1] = h21s * (t(lo, lo) + t(lo + 1, lo + 1) - rt1r - rt2r);
    v[2] = h21s * t(lo + 2, lo + 1);
    const double norm = std::abs(v[0]) + std::abs(v[1]) + std::abs(v[2]);
    v[0] /= norm;
    v[1] /= norm;
    v[2] /= norm;
  }
  for (int k = lo; k < hi; ++k) {
    const int n = std::min(3, hi - k + 1);
    if (k > lo) {
      for (int i = 0; i < n; ++i)
        v[i] = t(k + i, k - 1);
    }
    const double tau = make_reflector(n, v);
    if (k > lo) {
      t(k, k - 1) = v[0];
      t(k + 1, k - 1) = 0.0;
      if (k < hi - 1)
        t(k + 2, k - 1) = 0.0;
    }
    if (tau == 0.0)
      continue;
    const double w[3] = {1.0, v[1], n == 3 ? v[2] : 0.0};
    reflect_rows(t, k, n, w, tau, k, c1);
    reflect_columns(t, k, n, w, tau, r0, std::min(k + 3, hi));
    if (u != nullptr)
      reflect_columns(Square{u, t.m, t.m}, k, n, w, tau, 0, t.m - 1);
  }
}

// Swaps the adjacent diagonal blocks of T at j (sizes n1 above, n2 below) by an orthogonal
// similarity, also applied to U's columns (dlaexc's method: the invariant subspace [-X; I] of
// the lower block from T11 X - X T22 = T12, then its QR factors). False when the swapped T is
// not block triangular to 10 ulp ||D|| (the blocks' eigenvalues are too close to separate).
bool swap_blocks(Square t, double* u, int j, int n1, int n2) {
  const int m = t.m, nd = n1 + n2;
  if (n1 == 1 && n2 == 1) {
    const double t11 = t(j, j), t22 = t(j + 1, j + 1);
    const double f = t(j, j + 1), g = t22 - t11;
    double cs = 1.0, sn = 0.0;
    if (g != 0.0) {
      const double r = std::hypot(f, g);
      cs = f / r;
      sn = g / r;
    }
    if (j + 2 <= m - 1)
      rotate_rows(t, j, cs, sn, j + 2, m - 1);
    rotate_columns(t, j, cs, sn, 0, j - 1);
    t(j, j) = t22;
    t(j + 1, j + 1) = t11;
    rotate_columns(Square{u, m, m}, j, cs, sn, 0, m - 1);
    return true;
  }
  double norm = 0.0;
  for (int c = j; c < j + nd; ++c)
    for (int r = j; r < j + nd; ++r)
      norm = std::max(norm, std::abs(t(r, c)));
  const double threshold = std::max(10.0 * kUlp * norm, kSmallNumber);

  // T11 X - X T22 = T12 (n1 x n2) as a Kronecker system of n1 n2 <= 4 unknowns, solved by
  // Gaussian elimination with complete pivoting; tiny pivots are raised to a floor as in
  // LAPACK's dlasy2 (the swap's accuracy test below catches what that cannot fix).
  const int k = n1 * n2;
  double system[4][5] = {};
  for (int jj = 0; jj < n2; ++jj)
    for (int ii = 0; ii < n1; ++ii) {
      const int row = ii + jj * n1;
      for (int kk = 0; kk < n1; ++kk)
        system[row][kk + jj * n1] += t(j + ii, j + kk);
      for (int kk = 0; kk < n2; ++kk)
        system[row][ii + kk * n1] -= t(j + n1 + kk, j + n1 + jj);
      system[row][k] = t(j + ii, j + n1 + jj);
    }
  double largest = 0.0;
  for (int r = 0; r < k; ++r)
    for (int c = 0; c < k; ++c)
      largest = std::max(largest, std::abs(system[r][c]));
  const double pivot_floor = std::max(kUlp * largest, kSmallNumber);
  int column_of[4] = {0, 1, 2, 3};
  for (int step = 0; step < k; ++step) {
    int pr = step, pc = step;
    for (int r = step; r < k; ++r)
      for (int c = step; c < k; ++c)
        if (std::abs(system[r][c]) > std::abs(system[pr][pc])) {
          pr = r;
          pc = c;
        }
    if (pr != step)
      for (int c = 0; c <= k; ++c)
        std::swap(system[step][c], system[pr][c]);
    if (pc != step) {
      for (int r = 0; r < k; ++r)
        std::swap(system[r][step], system[r][pc]);
      std::swap(column_of[step], column_of[pc]);
    }
    if (std::abs(system[step][step]) < pivot_floor)
      system[step][step] = pivot_floor;
    for (int r = step + 1; r < k; ++r) {
      const double factor = system[r][step] / system[step][step];
      for (int c = step; c <= k; ++c)
        system[r][c] -= factor * system[step][c];
    }
  }
  double solution[4];
  for (int r = k - 1; r >= 0; --r) {
    double s = system[r][k];
    for (int c = r + 1; c < k; ++c)
      s -= system[r][c] * solution[c];
    solution[r] = s / system[r][r];
  }
  double x[4];
  for (int r = 0; r < k; ++r)
    x[column_of[r]] = solution[r];

  // W = [-X; I] (nd x n2) spans the lower block's invariant subspace; its QR factors' Q moves
  // that subspace to the leading n2 coordinates.
  double w[4][2];
  for (int c = 0; c < n2; ++c) {
    for (int r = 0; r < n1; ++r)
      w[r][c] = -x[r + c * n1];
    for (int r = 0; r < n2; ++r)
      w[n1 + r][c] = r == c ? 1.0 : 0.0;
  }
  double v[2][4], tau[2];
  for (int c = 0; c < n2; ++c) {
    const int length = nd - c;
    for (int r = 0; r < length; ++r)
      v[c][r] = w[c + r][c];
    tau[c] = make_reflector(length, v[c]);
    v[c][0] = 1.0;
    for (int cc = c + 1; cc < n2; ++cc) {  // the reflector applied to W's later columns
      double s = 0.0;
      for (int r = 0; r < length; ++r)
        s += v[c][r] * w[c + r][cc];
      s *= tau[c];
      for (int r = 0; r < length; ++r)
        w[c + r][cc] -= s * v[c][r];
    }
  }
  for (int c = 0; c < n2; ++c) {
    if (tau[c] == 0.0)
      continue;
    reflect_rows(t, j + c, nd - c, v[c], tau[c], j, m - 1);
    reflect_columns(t, j + c, nd - c, v[c], tau[c], 0, j + nd - 1);
    reflect_columns(Square{u, m, m}, j + c, nd - c, v[c], tau[c], 0, m - 1);
  }
  for (int c = j; c < j + n2; ++c)
    for (int r = j + n2; r < j + nd; ++r) {
      if (!(std::abs(t(r, c)) <= threshold))
        return false;
      t(r, c) = 0.0;
    }
  // Re-standardise the moved blocks; a complex pair that splits is left to LAPACK.
  if (n2 == 2 && !standardise_block(t, u, j, 0, m - 1))
    return false;
  if (n1 == 2 && !standardise_block(t, u, j + n2, 0, m - 1))
    return false;
  return true;
}

bool is_pair_start(Square t, int i) {
  return i + 1 < t.m && t(i + 1, i) != 0.0;
}

// Moves the blocks with negative real part to the top, keeping the order within each group.
bool stable_blocks_first(Square t, double* u, int* stable_count) {
  int placed = 0;
  for (int i = 0; i < t.m;) {
    const int size = is_pair_start(t, i) ? 2 : 1;
    if (t(i, i) < 0.0) {
      for (int at = i; at > placed;) {
        const int above = at - 2 >= placed && t(at - 1, at - 2) != 0.0 ? 2 : 1;
        if (!swap_blocks(t, u, at - above, above, size))
          return false;
        at -= above;
      }
      placed += size;
    }
    i += size;
  }
  if (stable_count != nullptr)
    *stable_count = placed;
  return true;
}

}  // namespace

void standardised_eigenvalues(int m, const double* t, int ldt, double* wr, double* wi) {
  auto at = [&](int i, int j) { return t[i + static_cast<long>(j) * ldt]; };
  for (int i = 0; i < m;) {
    if (i + 1 < m && at(i + 1, i) != 0.0) {
      wr[i] = wr[i + 1] = at(i, i);
      wi[i] = std::sqrt(std::abs(at(i, i + 1))) * std::sqrt(std::abs(at(i + 1, i)));
      wi[i + 1] = -wi[i];
      i += 2;
    } else {
      wr[i] = at(i, i);
      wi[i] = 0.0;
      ++i;
    }
  }
}

bool order_stable_first(int m, double* t, int ldt, double* u, int* stable_count) {
  return stable_blocks_first(Square{t, m, ldt}, u, stable_count);
}

bool small_real_schur(int m, double* data, double* u, double* wr, double* wi, bool stable_first,
                      int* stable_count) {
  if (m < 1 || m > kSmallSchurMaxOrder || (stable_first && u == nullptr))
    return false;
  double largest = 0.0, smallest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m * m; ++i) {
    const double a = std::abs(data[i]);
    if (!(a <= kLargestEntry))  // also NaN
      return false;
    largest = std::max(largest, a);
    if (a != 0.0)
      smallest = std::min(smallest, a);
  }
  if (largest > 0.0 && smallest < kSmallestNonzeroEntry)
    return false;
  const Square t{data, m, m};
  if (u != nullptr) {
    std::fill(u, u + m * m, 0.0);
    for (int i = 0; i < m; ++i)
      u[i + i * m] = 1.0;
  }
  reduce_to_hessenberg(t, u);

  // Francis double-shift QR on the Hessenberg form, deflating from the bottom (dlahqr's
  // structure). With U the whole of T is updated (its Schur form is wanted); without, only
  // the active window.
  const bool whole = u != nullptr;
  const int iteration_limit = 30 * std::max(10, m);
  int since_deflation = 0;
  for (int hi = m - 1; hi >= 0;) {
    int lo = 0;
    bool converged = false;
    for (int iteration = 0; iteration <= iteration_limit; ++iteration) {
      lo = deflation_row(t, lo, hi);
      if (lo > 0)
        t(lo, lo - 1) = 0.0;
      if (lo >= hi - 1) {
        converged = true;
        break;
      }
      ++since_deflation;
      double h11 = t(hi - 1, hi - 1), h12 = t(hi - 1, hi), h21 = t(hi, hi - 1), h22 = t(hi, hi);
      if (since_deflation % (2 * kExceptionalShiftEvery) == 0) {
        const double s = std::abs(t(hi, hi - 1)) + std::abs(t(hi - 1, hi - 2));
        h11 = h22 = 0.75 * s + t(hi, hi);
        h12 = -0.4375 * s;
        h21 = s;
      } else if (since_deflation % kExceptionalShiftEvery == 0) {
        const double s = std::abs(t(lo + 1, lo)) + std::abs(t(lo + 2, lo + 1));
        h11 = h22 = 0.75 * s + t(lo, lo);
        h12 = -0.4375 * s;
        h21 = s;
      }
      francis_sweep(t, u, lo, hi, whole ? 0 : lo, whole ? m - 1 : hi, h11, h12, h21, h22);
    }
    if (!converged)
      return false;
    if (lo == hi - 1)
      standardise_block(t, u, lo, whole ? 0 : lo, whole ? m - 1 : hi);
    since_deflation = 0;
    hi = lo - 1;
  }
  if (stable_first && !stable_blocks_first(t, u, stable_count))
    return false;
  standardised_eigenvalues(m, data, m, wr, wi);
  return true;
}

}  // namespace afc::design::detail
