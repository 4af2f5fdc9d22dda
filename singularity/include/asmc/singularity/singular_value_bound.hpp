// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Sound enclosures of the smallest singular value over an interval matrix, and over a
/// box of hexapod poses for the line matrix W and the input matrix G of (4.9) (SPEC 5, 6).
///
/// For an n x n interval matrix A with midpoint A_c and entrywise radius R (every real
/// A in A has |A - A_c| <= R), Weyl's perturbation bound for singular values gives
///   |sigma_min(A) - sigma_min(A_c)| <= ||A - A_c||_2 <= || R ||_2,
/// and ||R||_2 is bounded above by the least of sqrt(||R||_1 ||R||_inf), ||R||_F and the
/// Collatz-Wielandt bound sqrt(max_i (R^T R x)_i / x_i) for a positive x (a power-iteration
/// estimate of R's Perron vector; the bound holds for any x > 0).
/// sigma_min(A_c) itself is enclosed rigorously: from the double SVD's estimate s, the
/// lower end is the largest of (1 - 2^-20) s, s / 2, s / 8 for which the interval
/// Cholesky factorization of A_c^T A_c - t^2 I succeeds with certainly positive pivots
/// (then every symmetric matrix in that interval matrix is positive definite, so
/// lambda_min(A_c^T A_c) > t^2), and 0 when none does; the upper end is ||A_c v||_2 / ||v||_2
/// (an upper bound for any v, here the double right singular vector), both with outward
/// rounding. So for every A in A:  lower <= sigma_min(A) <= upper.
///
/// Over a box of poses the entries are enclosed by the natural extension intersected with
/// the mean-value form A(c) + sum_k dA/dq_k(box) (q_k - c_k) (AutoDiff over intervals),
/// which removes most of the dependency overestimation of the natural form. For G = M^-1 L^T
/// of (4.9) the bound is also the product bound sigma_min(G) >= sigma_min(L) / sigma_max(M)
/// (sigma_min(AB) >= sigma_min(A) sigma_min(B)), with M = diag(m I, E^T J E): the leg
/// Jacobian L is far better scaled than G, whose rows differ by the ratio of m to J.
///
/// The regularized SMC (2.23)-(2.26) needs lambda_min(g g^T) = sigma_min(g)^2 bounded
/// below over a box (m(eps) of (2.25)); the conventional SMC (2.4) needs g invertible.
#include <vector>
#include "asmc/model/hexapod.hpp"

#include "asmc/scalar/interval.hpp"

namespace asmc::singularity {

/// [lower, upper] containing sigma_min(A) for every real matrix A in the square interval
/// matrix `A` (lower may be 0). Throws std::invalid_argument for a non-square matrix.
Interval enclose_smallest_singular_value(const MatN<Interval>& A);

/// [lower, upper] containing sigma_min(A) for every A = A_c' + sum_k S_k d_k with A_c' in
/// `at_centre`, S_k in `slopes[k]`, d_k in `offsets(k)` (a mean-value form: A(q) over a box,
/// S_k = dA/dq_k over the box, d_k = q_k - c_k): Weyl's bound on those entries, and the
/// preconditioned bound (B = U^T A V near diagonal, interval Cholesky of B^T B - t^2 I),
/// whichever lower end is larger. Throws std::invalid_argument on mismatched sizes.
Interval enclose_smallest_singular_value(const MatN<Interval>& at_centre,
                                         const std::vector<MatN<Interval>>& slopes,
                                         const IntervalVector& offsets);

/// How the entries of a matrix over a pose box are enclosed before the Weyl step.
enum class PoseEnclosure {
  Natural,    ///< natural interval extension (the only form before; kept to compare)
  MeanValue,  ///< mean-value form only
  Best,       ///< both, intersected (and, for G, the product bound as well)
};

/// sigma_min of the unit-consistent line matrix [n_i, (A_i x n_i) / L] over a pose box
/// (6 intervals: X, Y, Z, phi1, phi2, phi3). Undecided evaluations (a leg of possibly zero
/// length) give [0, inf].
Interval enclose_line_matrix_sigma_min(const Hexapod& h, const IntervalVector& pose, double L,
                                       PoseEnclosure form = PoseEnclosure::Best);

/// sigma_min of G(q) = M^-1 L^T of (4.9) over a pose box (same conventions). `Best`: the
/// larger lower bound of the direct enclosure of G and of sigma_min(L) / sigma_max(M).
Interval enclose_input_matrix_sigma_min(const Hexapod& h, const IntervalVector& pose,
                                        PoseEnclosure form = PoseEnclosure::Best);

}  // namespace asmc::singularity
