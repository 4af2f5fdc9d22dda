// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// The two extreme eigenvalues of a symmetric 6x6 matrix without the rest of its spectrum:
/// the map kernel's sigma_min and sigma_max from W^T W (docs/singularity.md, "The fast
/// kernel").
#include "asmc/singularity/plucker.hpp"

namespace asmc::singularity {

/// lambda_min and lambda_max of G; `certified` when Sturm counts prove each within `margin`
/// of an eigenvalue of G's tridiagonal form with none beyond it. Otherwise (a near-multiple
/// extreme eigenvalue can stall the iteration) the values are unusable and the caller
/// needs a full solver.
struct ExtremeEigenvalues {
  double min = 0, max = 0, margin = 0;
  bool certified = false;
};

/// Householder tridiagonalization (Eigen), Laguerre's bound beyond each Gershgorin end,
/// Halley's iteration on the characteristic polynomial from there (the steps of Boost.Math's
/// halley_iterate, towards lambda_min and lambda_max side by side), four Sturm counts.
/// margin = 64 eps max(|Gershgorin ends|).
ExtremeEigenvalues extreme_eigenvalues(const Mat6<double>& G);

/// The same with each extreme by Boost.Math's halley_iterate itself, one after the other:
/// extreme_eigenvalues gives these doubles bit for bit (tests).
ExtremeEigenvalues extreme_eigenvalues_by_boost(const Mat6<double>& G);

}  // namespace asmc::singularity
