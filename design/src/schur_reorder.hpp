// Internal: the stable-first reordering of a large real Schur form by windows (Kressner's block
// algorithm), for the Riccati solvers above the small-matrix order.
//
// Why: LAPACK's dtrsen moves one block at a time through the whole form, applying each swap's
// rotations to full rows and columns of T and Z: level-1 work with strided row access. On the
// CARE Hamiltonians it was 10 % of dgees' time at order 100 and 12-16 % at order 200 (measured
// with dgees' sort on and off). Here the swaps act on a diagonal window of T that stays in cache,
// their product is accumulated in a small orthogonal matrix, and the rest of T and Z is updated
// by three matrix products per window. Where a window needs few exchanges, or only exchanges of
// 1 x 1 blocks (single plane rotations), LAPACK's dtrexc moves the blocks instead, as dtrsen
// would: the products would cost more than the rotations there.
#pragma once

namespace afc::design::detail {

/// Reorders the standardised real Schur form A = Z T Z^T (T and Z m x m, column-major, leading
/// dimension m) so that the blocks with negative real part come first, keeping the order within
/// each group; T and Z are updated in place. `stable_count` receives the number of rows of the
/// stable blocks (counted before the swaps; as with dgees, rounding can move an eigenvalue within
/// a few ulp of the axis across it). False when a swap fails its accuracy test (dlaexc's: the
/// swapped form not block triangular to 10 ulp); T and Z then no longer hold a Schur form of A
/// and the caller starts again from A.
bool reorder_stable_first(int m, double* t, double* z, int* stable_count);

}  // namespace afc::design::detail
