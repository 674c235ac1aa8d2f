#include "schur_reorder.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

#include "blas.hpp"
#include "small_schur.hpp"

extern "C" void dtrexc_(const char* compq, const int* n, double* t, const int* ldt, double* q,
                        const int* ldq, int* ifst, int* ilst, double* work, int* info, std::size_t);

namespace afc::design::detail {
namespace {

// Window of at most 2 kGroupRows rows: each pass moves a group of at most kGroupRows stable rows
// up by at least kGroupRows positions. The swaps inside a 32 x 32 window (8 KiB) stay in L1
// cache; groups of 8 and 32 rows measured no better on random CAREs of order 40-200.
constexpr int kGroupRows = 16;
constexpr int kWindowRows = 2 * kGroupRows;
// Per window, the cheaper of two ways (instruction counts per CARE measured with callgrind, in
// docs/performance.md): LAPACK's dtrexc moving each stable block through the whole of T and Z
// (what dtrsen does), or the swaps inside the window plus its three products (about 4 w^2 m
// flops). dtrexc's exchange of two 1 x 1 blocks is one plane rotation, its exchanges involving
// a 2 x 2 block cost several times that per row; so the rows to exchange are counted with
// weight kPairSwapWeight where a 2 x 2 block takes part, and dtrexc is used when that count
// is below w^2 / kDirectSwapCost. Hamiltonians with real spectra (CAREX 3.2, 4.2) then go the
// direct way (as cheap as dtrsen), those with complex pairs the windowed way (about half
// dtrsen's instructions at order 200).
constexpr int kPairSwapWeight = 3;
constexpr int kDirectSwapCost = 3;

// Moves the stable blocks in rows lo..hi-1 of T to the top of that range with LAPACK's dtrexc,
// on the whole of T and Z; the number of their rows in `moved_rows`. False when a swap fails.
bool move_stable_blocks_up(int m, double* t, double* z, int lo, int hi, double* work,
                           int* moved_rows) {
  auto at = [&](int i, int j) { return t[i + static_cast<std::ptrdiff_t>(j) * m]; };
  int top = lo;
  for (int i = lo; i < hi;) {
    // Blocks at or below i have not moved yet: their structure is the original one.
    const int rows = i + 1 < m && at(i + 1, i) != 0.0 ? 2 : 1;
    if (at(i, i) < 0.0) {
      if (i > top) {
        int first = i + 1, last = top + 1, info = 0;  // 1-based
        dtrexc_("V", &m, t, &m, z, &m, &first, &last, work, &info, 1);
        if (info != 0)
          return false;
      }
      top += rows;
    }
    i += rows;
  }
  *moved_rows = top - lo;
  return true;
}

}  // namespace

bool reorder_stable_first(int m, double* t, double* z, int* stable_count) {
  auto at = [&](int i, int j) -> double& { return t[i + static_cast<std::ptrdiff_t>(j) * m]; };
  auto block_rows = [&](int i) { return i + 1 < m && at(i + 1, i) != 0.0 ? 2 : 1; };
  // The weighted count of row exchanges that ordering rows lo..hi-1 takes: for each stable
  // block, the unstable rows above it, with kPairSwapWeight where a 2 x 2 block takes part.
  auto weighted_exchanges = [&](int lo, int hi) {
    int exchanges = 0, real_above = 0, pair_rows_above = 0;
    for (int i = lo; i < hi;) {
      const int rows = block_rows(i);
      if (at(i, i) >= 0.0)
        (rows == 1 ? real_above : pair_rows_above) += rows;
      else if (rows == 1)
        exchanges += real_above + kPairSwapWeight * pair_rows_above;
      else
        exchanges += 2 * kPairSwapWeight * (real_above + pair_rows_above);
      i += rows;
    }
    return exchanges;
  };
  std::vector<double> q(static_cast<std::size_t>(kWindowRows) * kWindowRows);
  std::vector<double> product(static_cast<std::size_t>(kWindowRows) * m);
  std::vector<double> lapack_work(static_cast<std::size_t>(m));

  int placed = 0;  // rows 0..placed-1 hold stable blocks in their final order
  for (;;) {
    while (placed < m && at(placed, placed) < 0.0)
      placed += block_rows(placed);
    // The group: the next stable blocks below `placed`, at most kGroupRows rows of them; `hi` is
    // one past the last. Between `placed` and the group every block is unstable.
    int hi = -1, group_rows = 0;
    for (int i = placed; i < m;) {
      const int rows = block_rows(i);
      if (at(i, i) < 0.0) {
        if (group_rows + rows > kGroupRows)
          break;
        group_rows += rows;
        hi = i + rows;
      }
      i += rows;
    }
    if (hi < 0)
      break;
    // Slide a window up from the group's last block until it reaches `placed`: in each, the
    // stable blocks move to the window's top, and the next window ends just below them.
    for (;;) {
      int lo = std::max(placed, hi - kWindowRows);
      if (lo > placed && at(lo, lo - 1) != 0.0)
        ++lo;  // lo was the second row of a 2 x 2 block: start the window after it
      const int w = hi - lo;
      int moved_rows = 0;
      if (weighted_exchanges(lo, hi) * kDirectSwapCost < w * w) {
        if (!move_stable_blocks_up(m, t, z, lo, hi, lapack_work.data(), &moved_rows))
          return false;
        if (lo == placed) {
          placed += moved_rows;
          break;
        }
        hi = lo + moved_rows;
        continue;
      }
      std::fill(q.begin(), q.begin() + w * w, 0.0);
      for (int i = 0; i < w; ++i)
        q[static_cast<std::size_t>(i) * (w + 1)] = 1.0;
      if (!order_stable_first(w, &at(lo, lo), m, q.data(), &moved_rows))
        return false;
      // The window's orthogonal factor Q on the rest: T(lo:hi, hi:m) <- Q^T T(lo:hi, hi:m),
      // T(0:lo, lo:hi) <- T(0:lo, lo:hi) Q, Z(:, lo:hi) <- Z(:, lo:hi) Q.
      const int right = m - hi;
      if (right > 0) {
        gemm('T', 'N', w, right, w, 1.0, q.data(), w, &at(lo, hi), m, 0.0, product.data(), w);
        for (int j = 0; j < right; ++j)
          std::copy_n(product.data() + static_cast<std::ptrdiff_t>(j) * w, w, &at(lo, hi + j));
      }
      if (lo > 0) {
        gemm('N', 'N', lo, w, w, 1.0, &at(0, lo), m, q.data(), w, 0.0, product.data(), lo);
        for (int j = 0; j < w; ++j)
          std::copy_n(product.data() + static_cast<std::ptrdiff_t>(j) * lo, lo, &at(0, lo + j));
      }
      double* z_window = z + static_cast<std::ptrdiff_t>(lo) * m;
      gemm('N', 'N', m, w, w, 1.0, z_window, m, q.data(), w, 0.0, product.data(), m);
      std::copy_n(product.data(), static_cast<std::size_t>(m) * w, z_window);
      if (lo == placed) {
        placed += moved_rows;
        break;
      }
      hi = lo + moved_rows;
    }
  }
  *stable_count = placed;
  return true;
}

}  // namespace afc::design::detail
