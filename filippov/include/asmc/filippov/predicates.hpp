// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// \file
/// Predicates (STYLE A.6): discrete answers about a point of a surface. They classify;
/// the numbers (weights, equivalent controls, sliding fields) are in constructions.hpp.
#include <string>

namespace asmc::filippov {

/// What the two one-sided fields do at a point of Sigma = {h = 0} (2.28)-(2.29), with
/// sigma_minus = grad h . f_1 (the h < 0 side) and sigma_plus = grad h . f_2 (h > 0).
enum class SurfaceRegion {
  CrossingToPlus,     ///< sigma_minus > 0 and sigma_plus > 0: trajectories cross into h > 0
  CrossingToMinus,    ///< both < 0: trajectories cross into h < 0
  AttractingSliding,  ///< (2.29): sigma_minus > 0 > sigma_plus
  RepellingSliding,   ///< sigma_minus < 0 < sigma_plus: a sliding solution exists, unstable
  Tangent             ///< one of them is 0 (within tol): grazing, fold, or a sliding boundary
};

/// Classifies by (2.29). `tol` >= 0: |sigma| <= tol counts as 0 (Tangent).
constexpr SurfaceRegion classify_surface_point(double sigma_minus, double sigma_plus,
                                               double tol = 0.0) {
  if (sigma_minus <= tol && sigma_minus >= -tol) return SurfaceRegion::Tangent;
  if (sigma_plus <= tol && sigma_plus >= -tol) return SurfaceRegion::Tangent;
  if (sigma_minus > 0 && sigma_plus > 0) return SurfaceRegion::CrossingToPlus;
  if (sigma_minus < 0 && sigma_plus < 0) return SurfaceRegion::CrossingToMinus;
  if (sigma_minus > 0) return SurfaceRegion::AttractingSliding;
  return SurfaceRegion::RepellingSliding;
}

/// (2.29): attracting sliding at the point.
constexpr bool is_attracting_sliding(double sigma_minus, double sigma_plus) {
  return sigma_minus > 0 && sigma_plus < 0;
}

/// True when a weight (2.31)/(2.36) lies in the closed box [0,1] (within tol).
constexpr bool is_in_hull(double lambda, double tol = 0.0) {
  return lambda >= -tol && lambda <= 1.0 + tol;
}

/// What an interior minimum of a witness (a surface's signed h_j, or a sliding weight lambda_j or
/// 1 - lambda_j) inside one step means, the witness being positive at both step ends.
enum class WitnessMinimum {
  Clear,          ///< above the threshold, or a departure: nothing to report
  Touch,          ///< reached 0 (within the threshold) and returned: touch-and-return
  HiddenCrossing  ///< went below minus the threshold: a zero inside the step, an event
};

/// The touch rule, one for both constructions (docs/filippov.md, "Touch-and-return"):
/// g_start is the witness at the step start, g_min its interior minimum. A minimum within the
/// threshold of 0 is a touch only if the witness started above the threshold: a witness that
/// starts on its zero (the step begins at an event on that surface or weight, for instance the
/// tangential departure after a sliding exit) is departing, and whether rounding puts its first
/// values at +1e-17 or -1e-17 must not decide the event list.
constexpr WitnessMinimum classify_witness_minimum(double g_start, double g_min, double threshold) {
  if (g_min > threshold) return WitnessMinimum::Clear;
  if (g_min < -threshold) return WitnessMinimum::HiddenCrossing;
  if (g_start <= threshold) return WitnessMinimum::Clear;
  return WitnessMinimum::Touch;
}

std::string to_string(SurfaceRegion r);

}  // namespace asmc::filippov
