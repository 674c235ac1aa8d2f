#include "schur_reorder.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

#include "blas.hpp"
#include "small_schur.hpp"

namespace afc::design::detail {
namespace {

// Window of at most 2 kGroupRows rows: each pass moves a group of at most kGroupRows stable rows
// up by at least kGroupRows positions. The swaps inside a 64 x 64 window (32 KiB) stay in L1/L2
// cache; smaller windows mean more passes of the level-3 updates, larger ones longer in-window
// rotations.
constexpr int kGroupRows = 16;
constexpr int kWindowRows = 2 * kGroupRows;
// A window's updates cost about 4 w^2 m flops at level-3 speed; its swaps done on the whole
// form about 12 m flops per exchanged row at level-1 speed, with T's rows strided. Direct swaps
// are chosen when they number fewer than w^2 / kDirectSwapCost.
constexpr int kDirectSwapCost = 9;

}  // namespace

bool reorder_stable_first(int m, double* t, double* z, int* stable_count) {
  auto at = [&](int i, int j) -> double& { return t[i + static_cast<std::ptrdiff_t>(j) * m]; };
  auto block_rows = [&](int i) { return i + 1 < m && at(i + 1, i) != 0.0 ? 2 : 1; };
  // Rows exchanged by ordering lo..hi-1: for each stable row, the unstable rows above it.
  auto row_swaps = [&](int lo, int hi) {
    int swaps = 0, unstable_above = 0;
    for (int i = lo; i < hi;) {
      const int rows = block_rows(i);
      if (at(i, i) < 0.0)
        swaps += rows * unstable_above;
      else
        unstable_above += rows;
      i += rows;
    }
    return swaps;
  };
  std::vector<double> q(static_cast<std::size_t>(kWindowRows) * kWindowRows);
  std::vector<double> product(static_cast<std::size_t>(kWindowRows) * m);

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
      if (row_swaps(lo, hi) * kDirectSwapCost < w * w) {
        // Few swaps for the window's size (a nearly ordered form): dtrsen's way, each swap on
        // the whole of T and Z, is cheaper than the window's three products.
        if (!order_stable_first(m, t, m, z, lo, hi, &moved_rows))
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
      if (!order_stable_first(w, &at(lo, lo), m, q.data(), 0, w, &moved_rows))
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
