// Internal: the real Schur form of small matrices (order up to 32) on plain loops, with the
// stable eigenvalues optionally ordered first.
//
// Why: the CAREs, DAREs and Lyapunov equations of the papers have orders 2-4, so their
// Hamiltonians are 4 x 4 to 8 x 8. There LAPACK's dgees spends most of its time outside the
// arithmetic (dlamch and lsame queries in dlahqr and dlanv2, workspace and balancing set-up,
// dtrsen's checks): about 56k instructions for a 4 x 4 matrix whose QR iteration needs a few
// thousand. The same algorithms written for a fixed small capacity (Householder Hessenberg
// reduction; Francis double-shift QR with the deflation test, exceptional shifts and 2 x 2
// standardisation of LAPACK's dlahqr / dlanv2; swaps of adjacent diagonal blocks with the
// accuracy test of dlaexc) cost a fraction of that: measured against SLICOT (which calls dgees)
// 0.6 of its time at order 4, 0.8 at order 10, 0.95 at 20 and parity at about 40, where the
// arithmetic dominates both; hence the capacity of 32. Every failure (no convergence, a swap that
// fails its test, entries too large or too small to handle without scaling) returns false, and
// the callers then use LAPACK on the original matrix.
#pragma once

namespace afc::design::detail {

/// Largest order the small-matrix Schur routines take.
constexpr int kSmallSchurMaxOrder = 32;

/// The real Schur form A = U T U^T of the m x m column-major array `t` (leading dimension m,
/// 1 <= m <= kSmallSchurMaxOrder), computed in place: on return `t` holds T in LAPACK's
/// standardised form (1 x 1 blocks for real eigenvalues; 2 x 2 blocks with equal diagonal
/// entries and off-diagonal entries of opposite sign for complex pairs; exact zeros below the
/// blocks) and `u` (m x m, leading dimension m) the orthogonal Schur vectors. `u` may be null
/// when only the eigenvalues are wanted (T is then only partly reduced). wr / wi receive the
/// eigenvalues in diagonal order. With `stable_first` (requires `u`) the blocks are reordered
/// so that the eigenvalues with negative real part come first, and `stable_count` (may be null)
/// receives their number. As with LAPACK's dgees, the swaps' rounding can move an eigenvalue
/// within a few ulp of the imaginary axis across it: the count is of those selected before the
/// swaps, and wr / wi are the reordered form's (callers check the split and the axis distance).
/// False when the iteration did not converge, a reordering swap failed its accuracy test, or the
/// entries are not finite or span a range that needs scaling; the contents of t, u, wr and wi are
/// then unspecified.
bool small_real_schur(int m, double* t, double* u, double* wr, double* wi, bool stable_first,
                      int* stable_count);

/// The eigenvalues of a standardised real Schur form T (m x m, leading dimension ldt) in
/// diagonal order, as dgees returns them: a 2 x 2 block [a b; c a] holds a +- i sqrt(|b| |c|).
void standardised_eigenvalues(int m, const double* t, int ldt, double* wr, double* wi);

/// Moves the diagonal blocks with negative real part of a standardised real Schur form T to the
/// top, keeping the order within each group, by swaps of adjacent blocks (dlaexc's method); each
/// swap's orthogonal factors are applied to the columns of U. T is m x m with leading dimension
/// ldt (a diagonal window of a larger form may be passed: only the window is updated), U is
/// m x m with leading dimension m. `stable_count` (may be null) receives the number of rows of
/// the stable blocks. False when a swap fails its accuracy test; T and U are then unspecified.
bool order_stable_first(int m, double* t, int ldt, double* u, int* stable_count);

}  // namespace afc::design::detail
