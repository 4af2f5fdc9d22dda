// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Sound enclosures of the smallest singular value over an interval matrix, and over a
/// box of hexapod poses for the line matrix W and the input matrix G of (4.9) (SPEC 5, 6).
///
/// For an n x n interval matrix A with midpoint A_c and entrywise radius R (every real
/// A in A has |A - A_c| <= R), Weyl's perturbation bound for singular values gives
///   |sigma_min(A) - sigma_min(A_c)| <= ||A - A_c||_2 <= || R ||_2 <= sqrt(||R||_1 ||R||_inf).
/// sigma_min(A_c) itself is enclosed rigorously: from the double SVD's estimate s, the
/// lower end is the largest of (1 - 2^-20) s, s / 2, s / 8 for which the interval
/// Cholesky factorization of A_c^T A_c - t^2 I succeeds with certainly positive pivots
/// (then every symmetric matrix in that interval matrix is positive definite, so
/// lambda_min(A_c^T A_c) > t^2), and 0 when none does; the upper end is ||A_c v||_2 / ||v||_2
/// (an upper bound for any v, here the double right singular vector), both with outward
/// rounding. So for every A in A:  lower <= sigma_min(A) <= upper.
///
/// The regularized SMC (2.23)-(2.26) needs lambda_min(g g^T) = sigma_min(g)^2 bounded
/// below over a box (m(eps) of (2.25)); the conventional SMC (2.4) needs g invertible.
#include "asmc/model/hexapod.hpp"
#include "asmc/scalar/interval.hpp"

namespace asmc::singularity {

/// [lower, upper] containing sigma_min(A) for every real matrix A in the square interval
/// matrix `A` (lower may be 0). Throws std::invalid_argument for a non-square matrix.
Interval enclose_smallest_singular_value(const MatN<Interval>& A);

/// sigma_min of the unit-consistent line matrix [n_i, (A_i x n_i) / L] over a pose box
/// (6 intervals: X, Y, Z, phi1, phi2, phi3). Undecided evaluations (a leg of possibly zero
/// length) give [0, inf].
Interval enclose_line_matrix_sigma_min(const Hexapod& h, const IntervalVector& pose, double L);

/// sigma_min of G(q) = M^-1 L^T of (4.9) over a pose box (same conventions).
Interval enclose_input_matrix_sigma_min(const Hexapod& h, const IntervalVector& pose);

}  // namespace asmc::singularity
